// hcs::ValidateNodeClassification against a closed-form geometry (no OpenCASCADE): a periodic
// circle, a segment, a square plate with a round hole, a sphere. Every expected answer follows
// from the formulas, so the policy logic, the tolerances and the untrimmed Newton projection are
// tested independently of any CAD kernel.
#include "hcsGeometryModel.h"
#include "hcsNodeClassification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{

constexpr double Pi = 3.14159265358979323846;

// Vertex 1 (1,0,0); curve 1 unit circle in z=0 (t in [0,2pi], periodic); curve 2 segment
// (0,0,0)-(2,0,0) (t in [0,1]); surface 1 plane z=0 over [0,1]^2 minus the disk of radius 0.2 at
// (0.5,0.5); surface 2 sphere of radius 2 centered at (0,0,5), u periodic, v in [-pi/2, pi/2].
class AnalyticModel : public hcs::GeometryModel
{
public:
  int NumberOfEntities(int dim) const override
  {
    const int counts[4] = { 1, 2, 2, 0 };
    return dim >= 0 && dim <= 3 ? counts[dim] : 0;
  }
  double ModelSize() const override { return 10.0; }
  void VertexPoint(int, double p[3]) const override
  {
    p[0] = 1;
    p[1] = p[2] = 0;
  }
  hcs::ParameterRange CurveRange(int tag) const override
  {
    return tag == 1 ? hcs::ParameterRange{ 0, 2 * Pi, true } : hcs::ParameterRange{ 0, 1, false };
  }
  void CurveD2(int tag, double t, double p[3], double d1[3], double d2[3]) const override
  {
    if (tag == 1)
    {
      Set(p, std::cos(t), std::sin(t), 0);
      Set(d1, -std::sin(t), std::cos(t), 0);
      Set(d2, -std::cos(t), -std::sin(t), 0);
    }
    else
    {
      Set(p, 2 * t, 0, 0);
      Set(d1, 2, 0, 0);
      Set(d2, 0, 0, 0);
    }
  }
  hcs::ParameterRange SurfaceURange(int tag) const override
  {
    return tag == 1 ? hcs::ParameterRange{ 0, 1, false } : hcs::ParameterRange{ 0, 2 * Pi, true };
  }
  hcs::ParameterRange SurfaceVRange(int tag) const override
  {
    return tag == 1 ? hcs::ParameterRange{ 0, 1, false }
                    : hcs::ParameterRange{ -Pi / 2, Pi / 2, false };
  }
  void SurfaceD2(int tag,
    double u,
    double v,
    double p[3],
    double du[3],
    double dv[3],
    double duu[3],
    double duv[3],
    double dvv[3]) const override
  {
    if (tag == 1)
    {
      Set(p, u, v, 0);
      Set(du, 1, 0, 0);
      Set(dv, 0, 1, 0);
      Set(duu, 0, 0, 0);
      Set(duv, 0, 0, 0);
      Set(dvv, 0, 0, 0);
      return;
    }
    const double cu = std::cos(u), su = std::sin(u), cv = std::cos(v), sv = std::sin(v);
    Set(p, 2 * cv * cu, 2 * cv * su, 5 + 2 * sv);
    Set(du, -2 * cv * su, 2 * cv * cu, 0);
    Set(dv, -2 * sv * cu, -2 * sv * su, 2 * cv);
    Set(duu, -2 * cv * cu, -2 * cv * su, 0);
    Set(duv, 2 * sv * su, -2 * sv * cu, 0);
    Set(dvv, -2 * cv * cu, -2 * cv * su, -2 * sv);
  }
  bool SurfaceContains(int tag, double u, double v) const override
  {
    if (tag == 2)
    {
      return v >= -Pi / 2 && v <= Pi / 2;
    }
    return u >= 0 && u <= 1 && v >= 0 && v <= 1 && std::hypot(u - 0.5, v - 0.5) >= 0.2;
  }
  bool ProjectOnCurve(int tag, const double p[3], double& t, double& distance) const override
  {
    if (tag == 1)
    {
      t = std::atan2(p[1], p[0]);
      if (t < 0)
        t += 2 * Pi;
    }
    else
    {
      t = std::min(1.0, std::max(0.0, p[0] / 2));
    }
    double q[3];
    this->CurveD2(tag, t, q, nullptr, nullptr);
    distance = std::sqrt(Sq(p[0] - q[0]) + Sq(p[1] - q[1]) + Sq(p[2] - q[2]));
    return true;
  }
  bool ProjectOnSurface(int tag,
    const double p[3],
    double& u,
    double& v,
    double& distance) const override
  {
    if (tag == 2)
    {
      u = std::atan2(p[1], p[0]);
      if (u < 0)
        u += 2 * Pi;
      v = std::atan2(p[2] - 5, std::hypot(p[0], p[1]));
    }
    else
    {
      // Nearest point of the holed square: clamp to the square, then push out of the hole.
      u = std::min(1.0, std::max(0.0, p[0]));
      v = std::min(1.0, std::max(0.0, p[1]));
      const double r = std::hypot(u - 0.5, v - 0.5);
      if (r < 0.2)
      {
        const double s = r > 0 ? 0.2 / r : 0.0;
        u = r > 0 ? 0.5 + (u - 0.5) * s : 0.7;
        v = r > 0 ? 0.5 + (v - 0.5) * s : 0.5;
      }
    }
    double q[3];
    this->SurfaceD2(tag, u, v, q, nullptr, nullptr, nullptr, nullptr, nullptr);
    distance = std::sqrt(Sq(p[0] - q[0]) + Sq(p[1] - q[1]) + Sq(p[2] - q[2]));
    return true;
  }

private:
  static double Sq(double x) { return x * x; }
  static void Set(double* a, double x, double y, double z)
  {
    if (a)
    {
      a[0] = x;
      a[1] = y;
      a[2] = z;
    }
  }
};

struct Nodes
{
  std::vector<double> Points, Parameters;
  std::vector<int> Dimension, Tag;
  void Add(double x, double y, double z, int dim, int tag, double a = 0, double b = 0)
  {
    this->Points.insert(this->Points.end(), { x, y, z });
    this->Dimension.push_back(dim);
    this->Tag.push_back(tag);
    this->Parameters.insert(this->Parameters.end(), { a, b });
  }
  hcs::NodeClassificationReport Validate(const hcs::GeometryModel& m,
    hcs::InvalidParameterPolicy policy,
    bool missing = false)
  {
    return hcs::ValidateNodeClassification(m,
      this->Points.data(),
      static_cast<long long>(this->Tag.size()),
      this->Dimension.data(),
      this->Tag.data(),
      this->Parameters.data(),
      missing,
      policy);
  }
};

} // namespace

TEST(NodeClassificationAnalytic, ConsistentNodesAreValid)
{
  AnalyticModel model;
  Nodes nodes;
  nodes.Add(1, 0, 0, 0, 1);
  nodes.Add(std::cos(1.0), std::sin(1.0), 0, 1, 1, 1.0);
  nodes.Add(std::cos(1.0), std::sin(1.0), 0, 1, 1, 1.0 + 2 * Pi); // periodic wrap allowed
  nodes.Add(std::cos(1.0), std::sin(1.0), 0, 1, 1, 1.0 - 4 * Pi);
  nodes.Add(1.0, 0, 0, 1, 2, 0.5);
  nodes.Add(2.0, 0, 0, 1, 2, 1.0 + 1e-12); // end parameter with round-off
  nodes.Add(0.1, 0.9, 0, 2, 1, 0.1, 0.9);
  const double u = 1.0, v = 0.3;
  nodes.Add(2 * std::cos(v) * std::cos(u),
    2 * std::cos(v) * std::sin(u),
    5 + 2 * std::sin(v),
    2,
    2,
    u + 2 * Pi,
    v);
  nodes.Add(0, 0, 7, 2, 2, 0.4, Pi / 2); // pole, any u
  nodes.Add(0.3, 0.3, 0.3, 3, 17);       // no solids: interior tags are not checked
  const auto report = nodes.Validate(model, hcs::InvalidParameterPolicy::Fail);
  EXPECT_TRUE(report.Valid) << report.Summary();
  EXPECT_EQ(report.IssueCount, 0);
  EXPECT_EQ(report.WarningCount, 0);
  EXPECT_EQ(report.Reprojected, 0);
  EXPECT_LT(report.MaximumDistance, 3e-12); // the node at t = 1 + 1e-12 is 2e-12 off
  EXPECT_DOUBLE_EQ(report.Tolerance, 1e-5);
  EXPECT_NE(report.Summary().find("is valid"), std::string::npos);
}

TEST(NodeClassificationAnalytic, ToleranceIsRelativeToTheModelSize)
{
  AnalyticModel model; // size 10, default relative tolerance 1e-6: 1e-5 absolute
  for (double offset : { 0.5e-5, 2e-5 })
  {
    Nodes nodes;
    nodes.Add(1.0, offset, 0, 1, 2, 0.5); // segment point (1,0,0) lifted by `offset`
    nodes.Add(1.0, offset, 0, 0, 1);      // vertex (1,0,0)
    nodes.Add(0.2, 0.2, offset, 2, 1, 0.2, 0.2);
    const auto report = nodes.Validate(model, hcs::InvalidParameterPolicy::Reproject);
    EXPECT_EQ(report.Valid, offset < 1e-5) << report.Summary();
    EXPECT_EQ(report.IssueCount, offset < 1e-5 ? 0 : 3) << report.Summary();
    EXPECT_NEAR(report.MaximumDistance, offset, 1e-15);
  }
}

TEST(NodeClassificationAnalytic, PoliciesOnBadParameters)
{
  AnalyticModel model;
  Nodes nodes;
  nodes.Add(0, 1, 0, 1, 1, 0.3);               // circle at pi/2, stale parameter 0.3
  nodes.Add(1.5, 0, 0, 1, 2, 3.0);             // segment, parameter outside [0,1]
  nodes.Add(0.8, 0.1, 0, 2, 1, 0.1, 0.8);      // plate, swapped (u,v)
  nodes.Add(0, 2, 5, 2, 2, std::nan(""), 0.0); // sphere, NaN parameter
  nodes.Add(0.5, 0.5, 1.0, 2, 1, 0.5, 0.5);    // above the hole: off the face
  const std::vector<double> before = nodes.Parameters;

  Nodes failing = nodes;
  auto report = failing.Validate(model, hcs::InvalidParameterPolicy::Fail);
  EXPECT_FALSE(report.Valid);
  EXPECT_EQ(report.IssueCount, 5) << report.Summary();
  EXPECT_EQ(failing.Parameters.size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i)
  {
    if (!std::isnan(before[i]))
    {
      EXPECT_EQ(failing.Parameters[i], before[i]);
    }
  }
  ASSERT_EQ(report.Issues.size(), 5u);
  EXPECT_NE(report.Issues[0].Message.find("node 0 (curve 1)"), std::string::npos)
    << report.Issues[0].Message;
  EXPECT_NEAR(report.Issues[0].Distance, std::hypot(std::cos(0.3), 1 - std::sin(0.3)), 1e-12);
  EXPECT_NE(report.Issues[1].Message.find("outside the edge range"), std::string::npos);
  EXPECT_NE(report.Issues[3].Message.find("not finite"), std::string::npos);

  auto repaired = nodes;
  report = repaired.Validate(model, hcs::InvalidParameterPolicy::Reproject);
  EXPECT_EQ(report.Reprojected, 5);
  ASSERT_EQ(report.IssueCount, 1) << report.Summary(); // the node above the hole
  EXPECT_EQ(report.Issues[0].Node, 4);
  // Trimmed foot on the hole circle would be sqrt(1 + 0.04) away; Newton on the untrimmed plane
  // finds (0.5, 0.5), 1.0 away: the smaller distance is reported.
  EXPECT_NEAR(report.Issues[0].Distance, 1.0, 1e-9);
  EXPECT_NEAR(repaired.Parameters[0], Pi / 2, 1e-12);
  EXPECT_NEAR(repaired.Parameters[2], 0.75, 1e-12);
  EXPECT_NEAR(repaired.Parameters[4], 0.8, 1e-12);
  EXPECT_NEAR(repaired.Parameters[5], 0.1, 1e-12);
  EXPECT_NEAR(repaired.Parameters[6], Pi / 2, 1e-12);
  EXPECT_NEAR(repaired.Parameters[7], 0.0, 1e-12);
}

TEST(NodeClassificationAnalytic, OutsideTheTrimmedFaceIsAWarning)
{
  AnalyticModel model;
  Nodes nodes;
  nodes.Add(0.55, 0.5, 0, 2, 1, 0.55, 0.5); // in the hole, on the plane
  nodes.Add(1.25, 0.5, 0, 2, 1, 1.25, 0.5); // beyond the square, on the plane
  nodes.Add(0.55, 0.45, 0, 2, 1, 0.9, 0.9); // in the hole, wrong parameters
  auto report = nodes.Validate(model, hcs::InvalidParameterPolicy::Reproject);
  EXPECT_TRUE(report.Valid) << report.Summary();
  EXPECT_EQ(report.WarningCount, 3);
  EXPECT_EQ(report.Reprojected, 1);
  EXPECT_NEAR(nodes.Parameters[4], 0.55, 1e-10);
  EXPECT_NEAR(nodes.Parameters[5], 0.45, 1e-10);
  EXPECT_NE(report.Summary().find("outside their trimmed face"), std::string::npos);

  // Missing parameters for the same nodes: recovered by Newton beyond the trimmed foot.
  for (double& p : nodes.Parameters)
    p = 0.0;
  report = nodes.Validate(model, hcs::InvalidParameterPolicy::Fail, true);
  EXPECT_TRUE(report.Valid) << report.Summary();
  EXPECT_EQ(report.Reprojected, 3);
  EXPECT_NEAR(nodes.Parameters[0], 0.55, 1e-10);
  EXPECT_NEAR(nodes.Parameters[2], 1.25, 1e-10);
}

TEST(NodeClassificationAnalytic, BadTagsAndDimensionsAndTruncation)
{
  AnalyticModel model;
  Nodes nodes;
  for (int i = 0; i < 50; ++i)
  {
    nodes.Add(0, 0, 0, 2, 3 + i); // surfaces beyond the model's 2
  }
  nodes.Add(0, 0, 0, -1, 1);
  nodes.Add(0, 0, 0, 4, 1);
  nodes.Add(0, 0, 0, 1, 0);
  const auto report = nodes.Validate(model, hcs::InvalidParameterPolicy::Reproject);
  EXPECT_FALSE(report.Valid);
  EXPECT_EQ(report.IssueCount, 53);
  EXPECT_EQ(report.Issues.size(), hcs::NodeClassificationReport::MaximumKeptIssues);
  EXPECT_EQ(report.Reprojected, 0);
  EXPECT_NE(report.Issues[0].Message.find("tag 3 is not in 1..2"), std::string::npos)
    << report.Issues[0].Message;
  EXPECT_NE(report.Summary().find("and 48 more"), std::string::npos) << report.Summary();
}

TEST(NodeClassificationAnalytic, UntrimmedNewtonProjection)
{
  AnalyticModel model;
  // Sphere: from a poor start, the foot of (3, 4, 5 + 12) is along the ray from the center.
  const double p[3] = { 3, 4, 17 };
  double u = 0.1, v = 0.1, distance = 0;
  ASSERT_TRUE(hcs::ProjectOnUntrimmedSurface(model, 2, p, u, v, distance));
  EXPECT_NEAR(distance, 13.0 - 2.0, 1e-10);
  EXPECT_NEAR(u, std::atan2(4.0, 3.0), 1e-9);
  EXPECT_NEAR(v, std::atan2(12.0, 5.0), 1e-9);
  // Periodic wrap of the result.
  const double q[3] = { 1, -1e-3, 5 };
  u = 6.0;
  v = 0.0;
  ASSERT_TRUE(hcs::ProjectOnUntrimmedSurface(model, 2, q, u, v, distance));
  EXPECT_GE(u, 0.0);
  EXPECT_LE(u, 2 * Pi);
  EXPECT_NEAR(u, 2 * Pi + std::atan2(-1e-3, 1.0), 1e-9);
}

TEST(NodeClassificationAnalytic, WrapAndRange)
{
  const hcs::ParameterRange periodic{ -1.0, 1.0, true }, plain{ -1.0, 1.0, false };
  EXPECT_DOUBLE_EQ(hcs::WrapParameter(periodic, 1.5), -0.5);
  EXPECT_DOUBLE_EQ(hcs::WrapParameter(periodic, -3.5), 0.5);
  EXPECT_DOUBLE_EQ(hcs::WrapParameter(periodic, 0.25), 0.25);
  EXPECT_DOUBLE_EQ(hcs::WrapParameter(plain, 1.5), 1.5);
  EXPECT_TRUE(hcs::ParameterInRange(periodic, 7.3, 0.0));
  EXPECT_FALSE(hcs::ParameterInRange(plain, 1.5, 0.1));
  EXPECT_TRUE(hcs::ParameterInRange(plain, 1.05, 0.1));
  EXPECT_FALSE(hcs::ParameterInRange(plain, std::nan(""), 1.0));
}
