#include "hcsClassificationArrays.h"

#include <vtkAlgorithm.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDataSet.h>
#include <vtkInformation.h>
#include <vtkPointData.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace hcs
{

const char* const ClassificationArrayNames[3] = { "CADEntityDimension",
  "CADEntityTag",
  "CADParametricCoordinates" };

namespace
{
const char* const Roles[3] = { "CAD entity dimension",
  "CAD entity tag",
  "CAD parametric coordinates" };

/// The name input array `index` selects, or the conventional name when it selects nothing.
std::string SelectedName(vtkAlgorithm* algorithm, int index, bool& named)
{
  vtkInformation* info = algorithm->GetInputArrayInformation(index);
  const char* field = info && info->Has(vtkDataObject::FIELD_NAME())
                        ? info->Get(vtkDataObject::FIELD_NAME())
                        : nullptr;
  const std::string name = field ? field : "";
  named = !name.empty() &&
          !std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; });
  return named ? name : ClassificationArrayNames[index];
}

/// The role whose conventional array `name` is, other than `role`; -1 if none.
int OtherRoleOf(const std::string& name, int role)
{
  for (int r = 0; r < 3; ++r)
  {
    if (r != role && name == ClassificationArrayNames[r])
    {
      return r;
    }
  }
  return -1;
}
} // namespace

ClassificationArrays SelectClassificationArrays(vtkAlgorithm* algorithm, vtkDataSet* input)
{
  ClassificationArrays result;
  vtkDataArray** slots[3] = { &result.Dimension, &result.Tag, &result.Parameters };
  std::string names[3];
  for (int role = 0; role < 3; ++role)
  {
    bool named = false;
    names[role] = SelectedName(algorithm, role, named);
    vtkDataArray* array = input->GetPointData()->GetArray(names[role].c_str());
    std::ostringstream message;
    // The conventional name (ParaView's and the constructor's default) may be absent: that is
    // a missing array. Any other name must be there.
    if (!array && named && names[role] != ClassificationArrayNames[role])
    {
      message << "The point array '" << names[role] << "' selected as the " << Roles[role]
              << " (input array " << role << ") is not in the input.";
      result.Error = message.str();
      return result;
    }
    const int other = array ? OtherRoleOf(names[role], role) : -1;
    const bool twice =
      role > 0 && array && std::find(names, names + role, names[role]) != names + role;
    if (other >= 0 || twice)
    {
      message << "The point array '" << names[role] << "' is selected as the " << Roles[role]
              << " (input array " << role << ") but holds "
              << (other >= 0 ? Roles[other] : "another role's values") << ".";
      if (role < 2)
      {
        message << " Select the " << Roles[role] << " array ('" << ClassificationArrayNames[role]
                << "' by convention).";
        result.Error = message.str();
        return result;
      }
      message << " It is ignored: the parameters are computed by projection.";
      result.Warning = message.str();
      array = nullptr;
    }
    *slots[role] = array;
  }
  return result;
}

//------------------------------------------------------------------------------------------------
bool ClassificationToIntegers(vtkDataArray* array, std::vector<int>& out, std::string& error)
{
  const vtkIdType n = array->GetNumberOfTuples();
  out.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double value = array->GetComponent(i, 0);
    if (!(std::floor(value) == value) || std::abs(value) > std::numeric_limits<int>::max())
    {
      std::ostringstream message;
      message << "point " << i << " has " << array->GetName() << " = " << value
              << ", which is not an integer";
      error = message.str();
      return false;
    }
    out[static_cast<std::size_t>(i)] = static_cast<int>(value);
  }
  return true;
}

} // namespace hcs
