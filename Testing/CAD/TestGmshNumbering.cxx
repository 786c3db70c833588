// Does gmsh's entity numbering after gmsh::open(step) equal the TopExp::MapShapes indexing of
// hcs::OCCTModel? The meshes of Data/ carry gmsh's tags, the smoother looks entities up by the
// MapShapes index, so every tag must denote the same entity in both.
//
// Compared per dimension: the entity counts; vertices by position; edges and faces by evaluating
// both at the same parameters (mid-range and two more) and by their parameter ranges; solids by
// bounding box.
#include "hcsCADTestMeshes.h"
#include "hcsCADTestModels.h"
#include "hcsOCCTModel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using hcs::OCCTModel;

namespace
{

std::vector<std::string> StepFiles()
{
  std::vector<std::string> files;
  for (const std::string& file : hcs_test::DataFiles(".step"))
  {
    files.push_back(std::string(HCS_DATA_DIR) + "/" + file);
  }
  for (const std::string& name : hcs_test::ModelNames())
  {
    files.push_back(hcs_test::ModelFile(name, "step"));
  }
  return files;
}

} // namespace

TEST(GmshNumbering, MatchesMapShapesOnEveryStepFile)
{
  hcs_test::InitializeGmsh();
  for (const std::string& path : StepFiles())
  {
    std::string error;
    auto model = OCCTModel::Load(path, error);
    ASSERT_TRUE(model) << path << ": " << error;
    const double size = model->ModelSize();
    gmsh::clear();
    gmsh::open(path);
    int compared[4] = { 0, 0, 0, 0 };
    int mismatched = 0;
    for (int dim = 0; dim <= 3; ++dim)
    {
      gmsh::vectorpair entities;
      gmsh::model::getEntities(entities, dim);
      ASSERT_EQ(static_cast<int>(entities.size()), model->NumberOfEntities(dim))
        << path << ": entity count of dimension " << dim;
      for (const auto& entity : entities)
      {
        const int tag = entity.second;
        ASSERT_GE(tag, 1);
        ASSERT_LE(tag, model->NumberOfEntities(dim));
        bool same = true;
        if (dim == 0)
        {
          std::vector<double> coord;
          gmsh::model::getValue(0, tag, {}, coord);
          double p[3];
          model->VertexPoint(tag, p);
          same = coord.size() == 3 && hcs_test::Distance(p, coord.data()) <= 1e-9 * size;
        }
        else if (dim == 1 || dim == 2)
        {
          std::vector<double> lo, hi;
          gmsh::model::getParametrizationBounds(dim, tag, lo, hi);
          const hcs::ParameterRange r0 =
            dim == 1 ? model->CurveRange(tag) : model->SurfaceURange(tag);
          const hcs::ParameterRange r1 = dim == 2 ? model->SurfaceVRange(tag) : r0;
          if (dim == 1 && model->IsDegeneratedCurve(tag))
          {
            ++compared[dim];
            continue; // gmsh and OCCT agree it is a point; its ranges are conventions
          }
          // The parameter ranges: gmsh takes them from the same OCCT edge/face.
          same = lo.size() == static_cast<std::size_t>(dim) &&
                 std::abs(lo[0] - r0.Min) <= 1e-9 * (1 + std::abs(r0.Min)) &&
                 std::abs(hi[0] - r0.Max) <= 1e-9 * (1 + std::abs(r0.Max));
          if (dim == 2 && same)
          {
            same = std::abs(lo[1] - r1.Min) <= 1e-9 * (1 + std::abs(r1.Min)) &&
                   std::abs(hi[1] - r1.Max) <= 1e-9 * (1 + std::abs(r1.Max));
          }
          for (double s : { 0.5, 0.2, 0.77 })
          {
            std::vector<double> params, coord;
            double p[3];
            if (dim == 1)
            {
              params.push_back(r0.Min + s * (r0.Max - r0.Min));
              model->CurveD2(tag, params[0], p, nullptr, nullptr);
            }
            else
            {
              params.push_back(r0.Min + s * (r0.Max - r0.Min));
              params.push_back(r1.Min + (1 - s) * (r1.Max - r1.Min));
              model->SurfaceD2(
                tag, params[0], params[1], p, nullptr, nullptr, nullptr, nullptr, nullptr);
            }
            gmsh::model::getValue(dim, tag, params, coord);
            same = same && coord.size() == 3 && hcs_test::Distance(p, coord.data()) <= 1e-9 * size;
          }
        }
        else
        {
          double lo[3], hi[3];
          model->EntityBounds(3, tag, lo, hi);
          double x0, y0, z0, x1, y1, z1;
          gmsh::model::getBoundingBox(3, tag, x0, y0, z0, x1, y1, z1);
          // gmsh's boxes (BRepBndLib::Add) enclose the control polygons of B-splines and the
          // shape tolerances: ours (optimal) must lie inside, and gmsh's may not be much larger
          // (the control net of the loft's B-spline sides overshoots its surface by 10%).
          const double g0[3] = { x0, y0, z0 }, g1[3] = { x1, y1, z1 };
          for (int k = 0; k < 3; ++k)
          {
            same = same && lo[k] >= g0[k] - 1e-7 * size && hi[k] <= g1[k] + 1e-7 * size &&
                   lo[k] - g0[k] <= 0.2 * size && g1[k] - hi[k] <= 0.2 * size;
          }
        }
        EXPECT_TRUE(same) << path << ": gmsh entity (" << dim << ", " << tag
                          << ") is not MapShapes entity " << tag;
        mismatched += !same;
        ++compared[dim];
      }
    }
    gmsh::clear();
    std::printf("%-40s gmsh == MapShapes: %s (compared V %d, E %d, F %d, S %d)\n",
      path.substr(path.find_last_of('/') + 1).c_str(),
      mismatched == 0 ? "yes" : "NO",
      compared[0],
      compared[1],
      compared[2],
      compared[3]);
  }
}

TEST(GmshNumbering, TagsOfDataMeshesExistInTheirModel)
{
  // The mesh files only refer to entities that exist: every (dim, tag) in a Data mesh is within
  // the model's counts (the node-level check is TestNodeClassification).
  hcs_test::InitializeGmsh();
  const auto pairs = hcs_test::DataMeshCADPairs();
  if (pairs.empty())
  {
    GTEST_SKIP() << "no Data meshes";
  }
  for (const auto& pair : pairs)
  {
    std::string error;
    auto model = OCCTModel::Load(pair.second, error);
    ASSERT_TRUE(model) << error;
    gmsh::clear();
    gmsh::open(pair.first);
    gmsh::vectorpair entities;
    gmsh::model::getEntities(entities);
    for (const auto& entity : entities)
    {
      EXPECT_LE(entity.second, model->NumberOfEntities(entity.first))
        << pair.first << " entity (" << entity.first << ", " << entity.second << ")";
    }
    gmsh::clear();
  }
}
