// hcs::ValidateNodeClassification on real meshes: every node of every Data mesh against its STEP
// file, gmsh meshes of the generated models (poles, seams, holes), and deliberately corrupted
// classifications that must be caught with a message naming the node.
#include "hcsCADTestMeshes.h"
#include "hcsCADTestModels.h"
#include "hcsNodeClassification.h"
#include "hcsOCCTModel.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

using hcs::InvalidParameterPolicy;
using hcs::NodeClassificationReport;
using hcs::OCCTModel;
using hcs::ValidateNodeClassification;
using hcs_test::ClassifiedNodes;

namespace
{

NodeClassificationReport Validate(const OCCTModel& model,
  ClassifiedNodes& nodes,
  InvalidParameterPolicy policy,
  bool missing = false)
{
  return ValidateNodeClassification(model,
    nodes.Points.data(),
    nodes.Size(),
    nodes.Dimension.data(),
    nodes.Tag.data(),
    nodes.Parameters.data(),
    missing,
    policy);
}

std::unique_ptr<OCCTModel> LoadOrFail(const std::string& path)
{
  std::string error;
  auto model = OCCTModel::Load(path, error);
  EXPECT_TRUE(model) << path << ": " << error;
  return model;
}

long long FirstNodeOf(const ClassifiedNodes& nodes, int dim)
{
  for (long long i = 0; i < nodes.Size(); ++i)
  {
    if (nodes.Dimension[i] == dim)
    {
      return i;
    }
  }
  return -1;
}

// Distance between the points two parameter sets give on the node's entity.
double ParameterPointDistance(const OCCTModel& model,
  int dim,
  int tag,
  const double* a,
  const double* b)
{
  double p[3], q[3];
  if (dim == 1)
  {
    model.CurveD2(tag, a[0], p, nullptr, nullptr);
    model.CurveD2(tag, b[0], q, nullptr, nullptr);
  }
  else
  {
    model.SurfaceD2(tag, a[0], a[1], p, nullptr, nullptr, nullptr, nullptr, nullptr);
    model.SurfaceD2(tag, b[0], b[1], q, nullptr, nullptr, nullptr, nullptr, nullptr);
  }
  return hcs_test::Distance(p, q);
}

class NodeClassification : public ::testing::Test
{
protected:
  static void SetUpTestSuite() { hcs_test::InitializeGmsh(); }
};

} // namespace

TEST_F(NodeClassification, EveryDataMeshValidates)
{
  const auto pairs = hcs_test::DataMeshCADPairs();
  if (pairs.empty())
  {
    GTEST_SKIP() << "no Data/*.msh with a matching .step";
  }
  for (const auto& pair : pairs)
  {
    auto model = LoadOrFail(pair.second);
    ASSERT_TRUE(model);
    ClassifiedNodes nodes = hcs_test::ReadMeshNodes(pair.first);
    ASSERT_GT(nodes.Size(), 0) << pair.first;
    const auto start = std::chrono::steady_clock::now();
    const NodeClassificationReport report = Validate(*model, nodes, InvalidParameterPolicy::Fail);
    const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    long long perDim[4] = { 0, 0, 0, 0 };
    for (int d : nodes.Dimension)
    {
      perDim[std::min(std::max(d, 0), 3)]++;
    }
    std::printf("%-28s %7lld nodes (V %lld, C %lld, S %lld, I %lld): max distance %.3g "
                "(%.3g of model size %.4g), %lld outside their face, %.3f s\n",
      pair.first.substr(pair.first.find_last_of('/') + 1).c_str(),
      nodes.Size(),
      perDim[0],
      perDim[1],
      perDim[2],
      perDim[3],
      report.MaximumDistance,
      report.MaximumDistance / model->ModelSize(),
      model->ModelSize(),
      report.WarningCount,
      seconds);
    EXPECT_TRUE(report.Valid) << pair.first << ": " << report.Summary();
    EXPECT_EQ(report.Reprojected, 0);
    EXPECT_LE(report.MaximumDistance, 1e-6 * model->ModelSize());
    EXPECT_NE(report.Summary().find("valid"), std::string::npos);
  }
}

TEST_F(NodeClassification, GeneratedModelMeshesValidate)
{
  // gmsh meshes the generated STEP files in memory: sphere poles, cone apex, periodic seams of the
  // cylinder/torus, a B-spline patch and a face with a hole.
  for (const std::string& name : hcs_test::ModelNames())
  {
    const std::string path = hcs_test::ModelFile(name, "step");
    auto model = LoadOrFail(path);
    ASSERT_TRUE(model);
    gmsh::clear();
    gmsh::open(path);
    gmsh::option::setNumber("Mesh.MeshSizeMax", 0.08 * model->ModelSize());
    gmsh::model::mesh::generate(2);
    ClassifiedNodes nodes = hcs_test::NodesOfCurrentMesh();
    gmsh::clear();
    const NodeClassificationReport report = Validate(*model, nodes, InvalidParameterPolicy::Fail);
    std::printf("%-12s %6lld nodes: max distance %.3g (relative %.3g)\n",
      name.c_str(),
      nodes.Size(),
      report.MaximumDistance,
      report.MaximumDistance / model->ModelSize());
    EXPECT_TRUE(report.Valid) << name << ": " << report.Summary();
    EXPECT_GT(nodes.Size(), 50);
  }
}

TEST_F(NodeClassification, WrongTagIsCaughtAndNamed)
{
  auto model = LoadOrFail(hcs_test::ModelFile("box", "step"));
  ASSERT_TRUE(model);
  gmsh::clear();
  gmsh::open(hcs_test::ModelFile("box", "step"));
  gmsh::option::setNumber("Mesh.MeshSizeMax", 0.5);
  gmsh::model::mesh::generate(2);
  ClassifiedNodes good = hcs_test::NodesOfCurrentMesh();
  gmsh::clear();
  ASSERT_TRUE(Validate(*model, good, InvalidParameterPolicy::Fail).Valid);

  const long long surfaceNode = FirstNodeOf(good, 2);
  const long long curveNode = FirstNodeOf(good, 1);
  const long long vertexNode = FirstNodeOf(good, 0);
  ASSERT_GE(surfaceNode, 0);
  ASSERT_GE(curveNode, 0);
  ASSERT_GE(vertexNode, 0);

  // Tag of another face: the parameters evaluate on the wrong plane.
  for (InvalidParameterPolicy policy :
    { InvalidParameterPolicy::Fail, InvalidParameterPolicy::Reproject })
  {
    ClassifiedNodes nodes = good;
    nodes.Tag[surfaceNode] = nodes.Tag[surfaceNode] % 6 + 1;
    const NodeClassificationReport report = Validate(*model, nodes, policy);
    EXPECT_FALSE(report.Valid);
    ASSERT_EQ(report.IssueCount, 1) << report.Summary();
    EXPECT_EQ(report.Issues[0].Node, surfaceNode);
    EXPECT_EQ(report.Issues[0].Dimension, 2);
    EXPECT_NE(
      report.Issues[0].Message.find("node " + std::to_string(surfaceNode)), std::string::npos)
      << report.Issues[0].Message;
    EXPECT_NE(report.Summary().find("node " + std::to_string(surfaceNode)), std::string::npos);
    EXPECT_GT(report.Issues[0].Distance, 1e-3);
  }
  // Tags beyond the model, a wrong vertex, a bad dimension.
  ClassifiedNodes nodes = good;
  nodes.Tag[curveNode] = 13; // the box has 12 edges
  nodes.Tag[vertexNode] = nodes.Tag[vertexNode] % 8 + 1;
  nodes.Dimension[0] = 7;
  const NodeClassificationReport report =
    Validate(*model, nodes, InvalidParameterPolicy::Reproject);
  EXPECT_FALSE(report.Valid);
  EXPECT_EQ(report.IssueCount, vertexNode == 0 ? 2 : 3) << report.Summary();
  bool sawTag = false, sawVertex = false, sawDim = false;
  for (const auto& issue : report.Issues)
  {
    sawTag |= issue.Node == curveNode && issue.Message.find("not in 1..12") != std::string::npos;
    sawVertex |= issue.Node == vertexNode && issue.Message.find("CAD vertex") != std::string::npos;
    sawDim |= issue.Node == 0 && issue.Message.find("dimension 7") != std::string::npos;
  }
  EXPECT_TRUE(sawTag) << report.Summary();
  EXPECT_TRUE(sawVertex || vertexNode == 0) << report.Summary();
  EXPECT_TRUE(sawDim) << report.Summary();
  std::printf("summary of a corrupted mesh: %s\n", report.Summary().c_str());
}

TEST_F(NodeClassification, WrongParametersAreCaughtOrReprojected)
{
  for (const char* name : { "sphere", "torus", "plate_hole", "bspline" })
  {
    const std::string path = hcs_test::ModelFile(name, "step");
    auto model = LoadOrFail(path);
    ASSERT_TRUE(model);
    gmsh::clear();
    gmsh::open(path);
    gmsh::option::setNumber("Mesh.MeshSizeMax", 0.1 * model->ModelSize());
    gmsh::model::mesh::generate(2);
    ClassifiedNodes good = hcs_test::NodesOfCurrentMesh();
    gmsh::clear();
    // A curve node and a surface node, somewhere in the middle of the list.
    long long curveNode = -1, surfaceNode = -1;
    for (long long i = good.Size() / 2; i < good.Size() && (curveNode < 0 || surfaceNode < 0); ++i)
    {
      if (good.Dimension[i] == 2 && surfaceNode < 0)
        surfaceNode = i;
    }
    for (long long i = 0; i < good.Size() && curveNode < 0; ++i)
    {
      if (good.Dimension[i] == 1 && !model->IsDegeneratedCurve(good.Tag[i]))
        curveNode = i;
    }
    ASSERT_GE(curveNode, 0) << name;
    ASSERT_GE(surfaceNode, 0) << name;

    ClassifiedNodes bad = good;
    const hcs::ParameterRange r = model->CurveRange(bad.Tag[curveNode]);
    bad.Parameters[2 * curveNode] += 0.2 * (r.Max - r.Min);
    if (!r.Periodic && bad.Parameters[2 * curveNode] > r.Max)
      bad.Parameters[2 * curveNode] -= 0.4 * (r.Max - r.Min);
    const hcs::ParameterRange rv = model->SurfaceVRange(bad.Tag[surfaceNode]);
    const double shift = 0.15 * (rv.Max - rv.Min);
    bad.Parameters[2 * surfaceNode + 1] +=
      bad.Parameters[2 * surfaceNode + 1] + shift <= rv.Max ? shift : -shift;

    ClassifiedNodes failing = bad;
    const NodeClassificationReport fail = Validate(*model, failing, InvalidParameterPolicy::Fail);
    EXPECT_FALSE(fail.Valid) << name;
    EXPECT_EQ(fail.IssueCount, 2) << name << ": " << fail.Summary();
    EXPECT_EQ(failing.Parameters, bad.Parameters) << "Fail must not modify the parameters";
    for (const auto& issue : fail.Issues)
    {
      EXPECT_TRUE(issue.Node == curveNode || issue.Node == surfaceNode) << issue.Message;
      EXPECT_NE(issue.Message.find("node " + std::to_string(issue.Node)), std::string::npos);
    }

    ClassifiedNodes repaired = bad;
    const NodeClassificationReport fix =
      Validate(*model, repaired, InvalidParameterPolicy::Reproject);
    EXPECT_TRUE(fix.Valid) << name << ": " << fix.Summary();
    EXPECT_EQ(fix.Reprojected, 2) << name;
    EXPECT_LE(fix.MaximumDistance, 1e-6 * model->ModelSize());
    for (long long node : { curveNode, surfaceNode })
    {
      EXPECT_LE(ParameterPointDistance(*model,
                  good.Dimension[node],
                  good.Tag[node],
                  &good.Parameters[2 * node],
                  &repaired.Parameters[2 * node]),
        1e-7 * model->ModelSize())
        << name << " node " << node;
    }
    // Only the two bad nodes were touched.
    for (long long i = 0; i < good.Size(); ++i)
    {
      if (i != curveNode && i != surfaceNode)
      {
        ASSERT_EQ(repaired.Parameters[2 * i], good.Parameters[2 * i]) << name << " node " << i;
        ASSERT_EQ(repaired.Parameters[2 * i + 1], good.Parameters[2 * i + 1]);
      }
    }
  }
}

TEST_F(NodeClassification, NodesOutsideTheTrimmedFaceAreWarnings)
{
  // Parameters of the hole's center: inside the UV bounds and on the plane, but not on the face.
  // A tangled mesh has such nodes (Data/fig1_face, toy_block), so they are warnings, not issues;
  // a node off the surface is still an issue.
  const std::string path = hcs_test::ModelFile("plate_hole", "step");
  auto model = LoadOrFail(path);
  ASSERT_TRUE(model);
  const hcs::ParameterRange ru = model->SurfaceURange(1), rv = model->SurfaceVRange(1);
  ClassifiedNodes nodes;
  double uv[2] = { 0.5 * (ru.Min + ru.Max), 0.5 * (rv.Min + rv.Max) };
  double p[3];
  model->SurfaceD2(1, uv[0], uv[1], p, nullptr, nullptr, nullptr, nullptr, nullptr);
  nodes.Points = { p[0], p[1], p[2], p[0], p[1], p[2] + 0.5 };
  nodes.Dimension = { 2, 2 };
  nodes.Tag = { 1, 1 };
  nodes.Parameters = { uv[0], uv[1], uv[0], uv[1] };
  NodeClassificationReport report = Validate(*model, nodes, InvalidParameterPolicy::Fail);
  EXPECT_FALSE(report.Valid);
  ASSERT_EQ(report.IssueCount, 1) << report.Summary();
  EXPECT_EQ(report.Issues[0].Node, 1);
  EXPECT_NEAR(report.Issues[0].Distance, 0.5, 1e-9);
  ASSERT_EQ(report.WarningCount, 1) << report.Summary();
  EXPECT_EQ(report.Warnings[0].Node, 0);
  EXPECT_NE(report.Warnings[0].Message.find("outside the trimmed face"), std::string::npos)
    << report.Warnings[0].Message;
  EXPECT_NE(report.Summary().find("outside their trimmed face"), std::string::npos);

  // Reprojection of the lifted node: the trimmed foot is on the hole's circle (2 away), Newton on
  // the plane finds the hole center, 0.5 away: still an issue, with the smaller distance.
  report = Validate(*model, nodes, InvalidParameterPolicy::Reproject);
  ASSERT_EQ(report.IssueCount, 1) << report.Summary();
  EXPECT_NEAR(report.Issues[0].Distance, 0.5, 1e-9);
  EXPECT_NE(report.Issues[0].Message.find("even after projection"), std::string::npos);

  // Missing parameters: the node in the hole is recovered on the plane, as a warning.
  nodes.Points.resize(3);
  nodes.Dimension.resize(1);
  nodes.Tag.resize(1);
  nodes.Parameters = { 0.0, 0.0 };
  report = Validate(*model, nodes, InvalidParameterPolicy::Fail, true);
  EXPECT_TRUE(report.Valid) << report.Summary();
  EXPECT_EQ(report.WarningCount, 1);
  double q[3];
  model->SurfaceD2(
    1, nodes.Parameters[0], nodes.Parameters[1], q, nullptr, nullptr, nullptr, nullptr, nullptr);
  EXPECT_LE(hcs_test::Distance(p, q), 1e-9);

  // Outside the UV bounds, on the plane: also a warning.
  nodes.Parameters = { ru.Max + 1.0, uv[1] };
  model->SurfaceD2(
    1, nodes.Parameters[0], nodes.Parameters[1], q, nullptr, nullptr, nullptr, nullptr, nullptr);
  nodes.Points = { q[0], q[1], q[2] };
  report = Validate(*model, nodes, InvalidParameterPolicy::Fail);
  EXPECT_TRUE(report.Valid);
  EXPECT_EQ(report.WarningCount, 1);

  // A curve parameter outside the edge range is an issue (edges carry no "outside").
  auto box = LoadOrFail(hcs_test::ModelFile("box", "step"));
  ASSERT_TRUE(box);
  const hcs::ParameterRange r = box->CurveRange(1);
  box->CurveD2(1, r.Min, q, nullptr, nullptr);
  nodes.Points = { q[0], q[1], q[2] };
  nodes.Dimension = { 1 };
  nodes.Parameters = { r.Max + 0.5 * (r.Max - r.Min), 0.0 };
  report = Validate(*box, nodes, InvalidParameterPolicy::Fail);
  ASSERT_EQ(report.IssueCount, 1);
  EXPECT_NE(report.Issues[0].Message.find("outside the edge range"), std::string::npos)
    << report.Issues[0].Message;
  report = Validate(*box, nodes, InvalidParameterPolicy::Reproject);
  EXPECT_TRUE(report.Valid) << report.Summary();
  EXPECT_NEAR(nodes.Parameters[0], r.Min, 1e-9);
}

TEST_F(NodeClassification, MissingParametersAreRecoveredByProjection)
{
  std::vector<std::pair<std::string, std::string>> pairs = hcs_test::DataMeshCADPairs();
  for (const char* name : { "sphere", "cone", "torus", "cylinder", "plate_hole" })
  {
    pairs.push_back({ std::string("generated:") + name, hcs_test::ModelFile(name, "step") });
  }
  for (const auto& pair : pairs)
  {
    auto model = LoadOrFail(pair.second);
    ASSERT_TRUE(model);
    ClassifiedNodes original;
    if (pair.first.rfind("generated:", 0) == 0)
    {
      gmsh::clear();
      gmsh::open(pair.second);
      gmsh::option::setNumber("Mesh.MeshSizeMax", 0.08 * model->ModelSize());
      gmsh::model::mesh::generate(2);
      original = hcs_test::NodesOfCurrentMesh();
      gmsh::clear();
    }
    else
    {
      original = hcs_test::ReadMeshNodes(pair.first);
    }
    ClassifiedNodes baseline = original;
    const long long outside = Validate(*model, baseline, InvalidParameterPolicy::Fail).WarningCount;
    ClassifiedNodes nodes = original;
    long long onCurvesOrSurfaces = 0;
    for (long long i = 0; i < nodes.Size(); ++i)
    {
      nodes.Parameters[2 * i] = nodes.Parameters[2 * i + 1] = 0.0;
      onCurvesOrSurfaces += nodes.Dimension[i] == 1 || nodes.Dimension[i] == 2;
    }
    const auto start = std::chrono::steady_clock::now();
    const NodeClassificationReport report =
      Validate(*model, nodes, InvalidParameterPolicy::Fail, true);
    const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::string label = pair.first.substr(pair.first.find_last_of("/:") + 1);
    EXPECT_TRUE(report.Valid) << label << ": " << report.Summary();
    EXPECT_EQ(report.Reprojected, onCurvesOrSurfaces) << label;
    EXPECT_EQ(report.WarningCount, outside) << label << ": " << report.Summary();
    EXPECT_LE(report.MaximumDistance, 1e-6 * model->ModelSize()) << label;
    // The recovered parameters evaluate to the same points as the original ones.
    double worst = 0.0;
    for (long long i = 0; i < nodes.Size(); ++i)
    {
      const int d = nodes.Dimension[i];
      if (d == 1 || d == 2)
      {
        worst = std::max(worst,
          ParameterPointDistance(
            *model, d, nodes.Tag[i], &original.Parameters[2 * i], &nodes.Parameters[2 * i]));
      }
    }
    EXPECT_LE(worst, 1e-6 * model->ModelSize()) << label;
    std::printf("%-26s recovered %lld parameters in %.3f s: max node distance %.3g, max "
                "|S(recovered) - S(original)| %.3g\n",
      label.c_str(),
      report.Reprojected,
      seconds,
      report.MaximumDistance,
      worst);
  }
}

TEST_F(NodeClassification, MeshTagsExceedingTheModelAreReported)
{
  // The box mesh (6 faces, 12 edges) against the single-face fig1 model, or, when the Data files
  // are absent, against the generated single-face plate.
  std::string cad = std::string(HCS_DATA_DIR) + "/fig1_face.step";
  std::string error;
  auto model = OCCTModel::Load(cad, error);
  if (!model)
  {
    model = LoadOrFail(hcs_test::ModelFile("plate_hole", "step"));
  }
  ASSERT_TRUE(model);
  gmsh::clear();
  gmsh::open(hcs_test::ModelFile("box", "step"));
  gmsh::option::setNumber("Mesh.MeshSizeMax", 0.5);
  gmsh::model::mesh::generate(3);
  ClassifiedNodes nodes = hcs_test::NodesOfCurrentMesh();
  gmsh::clear();
  const NodeClassificationReport report =
    Validate(*model, nodes, InvalidParameterPolicy::Reproject);
  EXPECT_FALSE(report.Valid);
  long long tooLarge = 0;
  for (long long i = 0; i < nodes.Size(); ++i)
  {
    const int d = nodes.Dimension[i];
    tooLarge +=
      (d < 3 || model->NumberOfEntities(3) > 0) && nodes.Tag[i] > model->NumberOfEntities(d);
  }
  EXPECT_GT(tooLarge, 0);
  EXPECT_GE(report.IssueCount, tooLarge);
  EXPECT_LE(report.Issues.size(), NodeClassificationReport::MaximumKeptIssues);
  EXPECT_NE(report.Summary().find("is not in 1.."), std::string::npos) << report.Summary();
  EXPECT_NE(report.Summary().find("more"), std::string::npos) << report.Summary();
  std::printf("%s\n", report.Summary().c_str());
}

TEST_F(NodeClassification, VolumeTagsAreCheckedOnlyWhenTheModelHasSolids)
{
  auto box = LoadOrFail(hcs_test::ModelFile("box", "step"));
  auto plate = LoadOrFail(hcs_test::ModelFile("plate_hole", "step"));
  ASSERT_TRUE(box && plate);
  ClassifiedNodes nodes;
  nodes.Points = { 0.5, 0.5, 0.5 };
  nodes.Dimension = { 3 };
  nodes.Tag = { 2 };
  nodes.Parameters = { 0, 0 };
  EXPECT_FALSE(Validate(*box, nodes, InvalidParameterPolicy::Fail).Valid);  // 1 solid
  EXPECT_TRUE(Validate(*plate, nodes, InvalidParameterPolicy::Fail).Valid); // no solids
  nodes.Tag = { 1 };
  EXPECT_TRUE(Validate(*box, nodes, InvalidParameterPolicy::Fail).Valid);
}
