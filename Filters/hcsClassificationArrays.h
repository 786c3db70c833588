// Which point arrays the smoother reads as the CAD classification (input arrays 0, 1, 2 of the
// filter: entity dimension, entity tag, parametric coordinates), with the same rules in the VTK
// filter, pvpython, the ParaView GUI and hcsmooth:
//  - a selection that names no array ("" or a bare digit, what ParaView leaves when the filter
//    was created before its input ran) means the conventional name of the role;
//  - a named array must be a point array of the input: otherwise it is an error naming it;
//  - an array is never taken for another role: ParaView's array domain falls back to the first
//    array it finds when the conventional one is missing (the tags as dimensions, the dimensions
//    as parameters). For the dimension and the tag that is an error; for the parameters it means
//    "no parameters", which are then computed by projection, as when the array is missing.
#pragma once

#include <string>
#include <vector>

class vtkAlgorithm;
class vtkDataArray;
class vtkDataSet;

namespace hcs
{

struct ClassificationArrays
{
  vtkDataArray* Dimension = nullptr;
  vtkDataArray* Tag = nullptr;
  vtkDataArray* Parameters = nullptr; ///< null: project the parameters
  std::string Error;                  ///< not empty: the request must fail with it
  std::string Warning;                ///< not empty: a selection that was ignored
};

/// The conventional point array names, in input-array order.
extern const char* const ClassificationArrayNames[3];

/// Resolves input arrays 0..2 of `algorithm` on the point data of `input` (rules above).
ClassificationArrays SelectClassificationArrays(vtkAlgorithm* algorithm, vtkDataSet* input);

/// Copies a one-component classification array (dimension or tag) into ints. A value that is
/// not an integer (2.5 in a float array) is a corrupt classification, not something to round:
/// false, with `error` naming the point and the value.
bool ClassificationToIntegers(vtkDataArray* array, std::vector<int>& out, std::string& error);

} // namespace hcs
