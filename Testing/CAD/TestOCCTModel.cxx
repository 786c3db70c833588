// hcs::OCCTModel against independent references: central finite differences of its own point
// evaluation, closed-form bounding boxes, an analytic point-in-plate-with-hole classifier, the
// exact BRepClass_FaceClassifier, and gmsh's evaluation of the same file.
#include "hcsCADTestModels.h"
#include "hcsOCCTModel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <fstream>
#include <random>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

using hcs::OCCTModel;
using hcs_test::Distance;
using hcs_test::ModelFile;
using hcs_test::ModelNames;
using hcs_test::Norm;

namespace
{

struct Loaded
{
  std::string Label;
  std::unique_ptr<OCCTModel> Model;
};

// Every generated model in every format, plus the Data/*.step files that exist.
std::vector<Loaded> AllModels()
{
  std::vector<Loaded> models;
  for (const std::string& name : ModelNames())
  {
    for (const char* ext : { "brep", "step", "igs" })
    {
      std::string error;
      const std::string path = ModelFile(name, ext);
      auto model = OCCTModel::Load(path, error);
      EXPECT_TRUE(model) << path << ": " << error;
      if (model)
      {
        models.push_back({ name + "." + ext, std::move(model) });
      }
    }
  }
  if (DIR* dir = opendir(HCS_DATA_DIR))
  {
    std::vector<std::string> files;
    while (dirent* entry = readdir(dir))
    {
      const std::string file = entry->d_name;
      if (file.size() > 5 && file.substr(file.size() - 5) == ".step")
      {
        files.push_back(file);
      }
    }
    closedir(dir);
    std::sort(files.begin(), files.end());
    for (const std::string& file : files)
    {
      std::string error;
      auto model = OCCTModel::Load(std::string(HCS_DATA_DIR) + "/" + file, error);
      EXPECT_TRUE(model) << file << ": " << error;
      if (model)
      {
        models.push_back({ "Data/" + file, std::move(model) });
      }
    }
  }
  return models;
}

bool Finite(const double a[3])
{
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

// |a - b| <= tol, reporting the vectors.
::testing::AssertionResult Near(const double a[3], const double b[3], double tol)
{
  const double d = Distance(a, b);
  if (d <= tol)
  {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << "(" << a[0] << ", " << a[1] << ", " << a[2] << ") vs (" << b[0] << ", " << b[1] << ", "
         << b[2] << "): |diff| " << d << " > " << tol;
}

// Finite-difference stencils of second order. Central where t +- h stays inside the entity's
// range; one-sided at the range ends, because a closed B-spline edge may join its two ends with
// only approximately equal tangents, and a central difference across that seam measures the
// average of two one-sided derivatives.
struct Stencil
{
  std::vector<int> Offsets;
  std::vector<double> Weights; // divided by h (first) or h^2 (second) by the caller
};

int Side(double t, double h, double min, double max)
{
  if (t - h < min)
  {
    return +1; // forward
  }
  if (t + h > max)
  {
    return -1; // backward
  }
  return 0;
}

Stencil FirstDerivative(int side)
{
  if (side == 0)
  {
    return { { -1, 1 }, { -0.5, 0.5 } };
  }
  return { { 0, side, 2 * side }, { -1.5 * side, 2.0 * side, -0.5 * side } };
}

Stencil SecondDerivative(int side)
{
  if (side == 0)
  {
    return { { -1, 0, 1 }, { 1, -2, 1 } };
  }
  return { { 0, side, 2 * side, 3 * side }, { 2, -5, 4, -1 } };
}

} // namespace

TEST(OCCTModel, LoadsEveryFormatWithExpectedSize)
{
  for (const std::string& name : ModelNames())
  {
    int faces = -1;
    for (const char* ext : { "brep", "step", "igs" })
    {
      std::string error;
      const std::string path = ModelFile(name, ext);
      auto model = OCCTModel::Load(path, error);
      ASSERT_TRUE(model) << path << ": " << error;
      EXPECT_TRUE(error.empty());
      EXPECT_EQ(model->FileName(), path);
      EXPECT_EQ(model->Format(),
        std::string(ext) == "igs"    ? "IGES"
        : ext == std::string("step") ? "STEP"
                                     : "BREP");
      EXPECT_GT(model->NumberOfEntities(2), 0) << path;
      EXPECT_EQ(model->EntityCount(1), model->NumberOfEntities(1));
      EXPECT_EQ(model->NumberOfEntities(4), 0);
      EXPECT_EQ(model->NumberOfEntities(-1), 0);
      if (faces < 0)
      {
        faces = model->NumberOfEntities(2);
      }
      EXPECT_EQ(model->NumberOfEntities(2), faces)
        << path << ": face count differs between formats";
      const double expected = hcs_test::ExpectedModelSize(name);
      if (expected > 0)
      {
        EXPECT_NEAR(model->ModelSize(), expected, 1e-5 * expected) << path;
      }
      double lo[3], hi[3];
      model->Bounds(lo, hi);
      EXPECT_NEAR(Distance(lo, hi), model->ModelSize(), 1e-12 * model->ModelSize());
      std::printf("%-22s V=%d E=%d F=%d S=%d size=%.9g\n",
        (name + "." + ext).c_str(),
        model->NumberOfEntities(0),
        model->NumberOfEntities(1),
        model->NumberOfEntities(2),
        model->NumberOfEntities(3),
        model->ModelSize());
    }
  }
  // Closed-form counts of the BREP primitives (gmsh's OCC kernel = BRepPrimAPI).
  std::string error;
  auto box = OCCTModel::Load(ModelFile("box", "brep"), error);
  ASSERT_TRUE(box);
  EXPECT_EQ(box->NumberOfEntities(0), 8);
  EXPECT_EQ(box->NumberOfEntities(1), 12);
  EXPECT_EQ(box->NumberOfEntities(2), 6);
  EXPECT_EQ(box->NumberOfEntities(3), 1);
  auto plate = OCCTModel::Load(ModelFile("plate_hole", "brep"), error);
  ASSERT_TRUE(plate);
  EXPECT_EQ(plate->NumberOfEntities(2), 1);
  EXPECT_EQ(plate->NumberOfEntities(3), 0);
}

TEST(OCCTModel, VerticesAreCurveEndPoints)
{
  // An independent consistency check of the vertex and edge caches: every non-degenerated edge
  // starts and ends at some model vertex.
  for (const Loaded& m : AllModels())
  {
    const OCCTModel& model = *m.Model;
    const double tol = 1e-6 * model.ModelSize();
    for (int e = 1; e <= model.NumberOfEntities(1); ++e)
    {
      if (model.IsDegeneratedCurve(e))
      {
        continue;
      }
      const hcs::ParameterRange r = model.CurveRange(e);
      for (double t : { r.Min, r.Max })
      {
        double p[3];
        model.CurveD2(e, t, p, nullptr, nullptr);
        double best = 1e300;
        for (int v = 1; v <= model.NumberOfEntities(0); ++v)
        {
          double q[3];
          model.VertexPoint(v, q);
          best = std::min(best, Distance(p, q));
        }
        EXPECT_LE(best, tol) << m.Label << " edge " << e << " end t=" << t;
      }
    }
  }
}

TEST(OCCTModel, CurveDerivativesMatchFiniteDifferences)
{
  int checked = 0;
  for (const Loaded& m : AllModels())
  {
    const OCCTModel& model = *m.Model;
    for (int e = 1; e <= model.NumberOfEntities(1); ++e)
    {
      const hcs::ParameterRange r = model.CurveRange(e);
      const double width = r.Max - r.Min;
      ASSERT_GT(width, 0.0) << m.Label << " edge " << e;
      if (model.IsDegeneratedCurve(e))
      {
        // Pole "edge": a point with zero (finite) derivatives.
        double p[3], d1[3], d2[3];
        model.CurveD2(e, r.Min + 0.3 * width, p, d1, d2);
        EXPECT_TRUE(Finite(p) && Finite(d1) && Finite(d2));
        EXPECT_EQ(Norm(d1), 0.0);
        continue;
      }
      // FD step relative to the parameter range; errors O(h^2) for both differences.
      const double h = 1e-4 * width;
      for (double s : { 0.0, 1e-3, 0.17, 0.5, 0.71, 0.999, 1.0 })
      {
        const double t = r.Min + s * width;
        double p[3], d1[3], d2[3];
        model.CurveD2(e, t, p, d1, d2);
        ASSERT_TRUE(Finite(p) && Finite(d1) && Finite(d2)) << m.Label << " edge " << e;
        const int side = Side(t, h, r.Min, r.Max);
        double fd1[3] = { 0, 0, 0 }, fd2[3] = { 0, 0, 0 };
        for (int order = 1; order <= 2; ++order)
        {
          const Stencil st = order == 1 ? FirstDerivative(side) : SecondDerivative(side);
          double* out = order == 1 ? fd1 : fd2;
          for (std::size_t i = 0; i < st.Offsets.size(); ++i)
          {
            double q[3];
            model.CurveD2(e, t + st.Offsets[i] * h, q, nullptr, nullptr);
            for (int k = 0; k < 3; ++k)
            {
              out[k] += st.Weights[i] * q[k] / (order == 1 ? h : h * h);
            }
          }
        }
        // Scales: |C'| ~ size / width, |C''| ~ size / width^2.
        const double scale1 = model.ModelSize() / width;
        const double scale2 = scale1 / width;
        EXPECT_TRUE(Near(d1, fd1, 1e-5 * (Norm(d1) + scale1)))
          << m.Label << " edge " << e << " t=" << t << " (d1)";
        EXPECT_TRUE(Near(d2, fd2, 1e-4 * (Norm(d2) + scale2)))
          << m.Label << " edge " << e << " t=" << t << " (d2)";
        ++checked;
      }
    }
  }
  std::printf("curve derivative checks: %d\n", checked);
  EXPECT_GT(checked, 100);
}

TEST(OCCTModel, SurfaceDerivativesMatchFiniteDifferences)
{
  int checked = 0, singular = 0;
  for (const Loaded& m : AllModels())
  {
    const OCCTModel& model = *m.Model;
    for (int f = 1; f <= model.NumberOfEntities(2); ++f)
    {
      const hcs::ParameterRange ru = model.SurfaceURange(f), rv = model.SurfaceVRange(f);
      const double wu = ru.Max - ru.Min, wv = rv.Max - rv.Min;
      ASSERT_GT(wu, 0.0) << m.Label << " face " << f;
      ASSERT_GT(wv, 0.0) << m.Label << " face " << f;
      const double hu = 1e-4 * wu, hv = 1e-4 * wv;
      // Includes the UV bounds themselves: the sphere's poles and the cone's apex are there.
      for (double su : { 0.0, 0.23, 0.5, 0.81, 1.0 })
      {
        for (double sv : { 0.0, 1e-6, 0.37, 0.5, 0.93, 1.0 - 1e-6, 1.0 })
        {
          const double u = ru.Min + su * wu, v = rv.Min + sv * wv;
          double p[3], du[3], dv[3], duu[3], duv[3], dvv[3];
          model.SurfaceD2(f, u, v, p, du, dv, duu, duv, dvv);
          ASSERT_TRUE(
            Finite(p) && Finite(du) && Finite(dv) && Finite(duu) && Finite(duv) && Finite(dvv))
            << m.Label << " face " << f << " (u,v)=(" << u << ", " << v << ")";
          const int sideU = Side(u, hu, ru.Min, ru.Max), sideV = Side(v, hv, rv.Min, rv.Max);
          auto at = [&](double du_, double dv_, double out[3]) {
            model.SurfaceD2(f, u + du_, v + dv_, out, nullptr, nullptr, nullptr, nullptr, nullptr);
          };
          double fdu[3] = { 0, 0, 0 }, fdv[3] = { 0, 0, 0 }, fduu[3] = { 0, 0, 0 },
                 fdvv[3] = { 0, 0, 0 }, fduv[3] = { 0, 0, 0 };
          const Stencil u1 = FirstDerivative(sideU), v1 = FirstDerivative(sideV);
          const Stencil u2 = SecondDerivative(sideU), v2 = SecondDerivative(sideV);
          double q[3];
          for (std::size_t i = 0; i < u1.Offsets.size(); ++i)
          {
            at(u1.Offsets[i] * hu, 0, q);
            for (int k = 0; k < 3; ++k)
              fdu[k] += u1.Weights[i] * q[k] / hu;
            // Mixed derivative: tensor product of the two first-derivative stencils.
            for (std::size_t j = 0; j < v1.Offsets.size(); ++j)
            {
              at(u1.Offsets[i] * hu, v1.Offsets[j] * hv, q);
              for (int k = 0; k < 3; ++k)
                fduv[k] += u1.Weights[i] * v1.Weights[j] * q[k] / (hu * hv);
            }
          }
          for (std::size_t j = 0; j < v1.Offsets.size(); ++j)
          {
            at(0, v1.Offsets[j] * hv, q);
            for (int k = 0; k < 3; ++k)
              fdv[k] += v1.Weights[j] * q[k] / hv;
          }
          for (std::size_t i = 0; i < u2.Offsets.size(); ++i)
          {
            at(u2.Offsets[i] * hu, 0, q);
            for (int k = 0; k < 3; ++k)
              fduu[k] += u2.Weights[i] * q[k] / (hu * hu);
          }
          for (std::size_t j = 0; j < v2.Offsets.size(); ++j)
          {
            at(0, v2.Offsets[j] * hv, q);
            for (int k = 0; k < 3; ++k)
              fdvv[k] += v2.Weights[j] * q[k] / (hv * hv);
          }
          const double size = model.ModelSize();
          const std::string where = m.Label + " face " + std::to_string(f) + " (u,v)=(" +
                                    std::to_string(u) + ", " + std::to_string(v) + ")";
          EXPECT_TRUE(Near(du, fdu, 1e-5 * (Norm(du) + size / wu))) << where << " du";
          EXPECT_TRUE(Near(dv, fdv, 1e-5 * (Norm(dv) + size / wv))) << where << " dv";
          EXPECT_TRUE(Near(duu, fduu, 1e-4 * (Norm(duu) + size / (wu * wu)))) << where << " duu";
          EXPECT_TRUE(Near(dvv, fdvv, 1e-4 * (Norm(dvv) + size / (wv * wv)))) << where << " dvv";
          EXPECT_TRUE(Near(duv, fduv, 1e-4 * (Norm(duv) + size / (wu * wv)))) << where << " duv";
          if (Norm(du) < 1e-12 * size || Norm(dv) < 1e-12 * size)
          {
            ++singular; // a pole or apex: zero, finite tangent
          }
          ++checked;
        }
      }
    }
  }
  std::printf("surface derivative checks: %d (at degenerate points: %d)\n", checked, singular);
  EXPECT_GT(checked, 500);
  EXPECT_GT(singular, 0) << "no pole/apex was sampled";
}

TEST(OCCTModel, SphereAndConeSingularitiesAreFinite)
{
  // The sphere's poles and the cone's apex, located by their closed-form positions rather than by
  // guessing which UV bound is singular: project the singular point, evaluate there and nearby.
  struct Case
  {
    const char* Name;
    double Point[3];
  };
  const Case cases[] = {
    { "sphere", { 0, 0, 1 } }, { "sphere", { 0, 0, -1 } }, { "cone", { 0, 0, 2 } }
  };
  for (const Case& c : cases)
  {
    for (const char* ext : { "brep", "step", "igs" })
    {
      std::string error;
      auto model = OCCTModel::Load(ModelFile(c.Name, ext), error);
      ASSERT_TRUE(model) << error;
      bool found = false;
      for (int f = 1; f <= model->NumberOfEntities(2); ++f)
      {
        double u = 0, v = 0, distance = 0;
        if (!model->ProjectOnSurface(f, c.Point, u, v, distance) || distance > 1e-7)
        {
          continue;
        }
        found = true;
        for (double dv : { 0.0, 1e-9, -1e-9, 1e-5, -1e-5 })
        {
          double p[3], du[3], dvv3[3], duu[3], duv[3], dvv[3];
          model->SurfaceD2(f, u, v + dv, p, du, dvv3, duu, duv, dvv);
          EXPECT_TRUE(
            Finite(p) && Finite(du) && Finite(dvv3) && Finite(duu) && Finite(duv) && Finite(dvv))
            << c.Name << "." << ext << " face " << f;
          if (dv == 0.0)
          {
            EXPECT_TRUE(Near(p, c.Point, 1e-7));
          }
        }
      }
      EXPECT_TRUE(found) << c.Name << "." << ext << ": singular point not on any face";
    }
  }
}

TEST(OCCTModel, SurfaceContainsRespectsTheHole)
{
  // plate [0,10]^2 in z = 0 minus the disk |(x,y) - (5,5)| < 2. The analytic classifier works in
  // 3D, so it is independent of how the plane is parameterized.
  for (const char* ext : { "brep", "step", "igs" })
  {
    std::string error;
    auto model = OCCTModel::Load(ModelFile("plate_hole", ext), error);
    ASSERT_TRUE(model) << error;
    ASSERT_EQ(model->NumberOfEntities(2), 1);
    const hcs::ParameterRange ru = model->SurfaceURange(1), rv = model->SurfaceVRange(1);
    // The UV bounds of the face are those of the outer loop: the hole is inside them.
    {
      const double uc = 0.5 * (ru.Min + ru.Max), vc = 0.5 * (rv.Min + rv.Max);
      double p[3];
      model->SurfaceD2(1, uc, vc, p, nullptr, nullptr, nullptr, nullptr, nullptr);
      const double center[3] = { 5, 5, 0 };
      EXPECT_TRUE(Near(p, center, 1e-9)) << "UV center is not the hole center";
      EXPECT_FALSE(model->SurfaceContains(1, uc, vc)) << ext << ": hole center inside the face";
      EXPECT_FALSE(model->SurfaceContainsExact(1, uc, vc));
    }
    int inside = 0, inHole = 0, outside = 0, mismatches = 0;
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> unit(-0.1, 1.1);
    for (int i = 0; i < 4000; ++i)
    {
      const double u = ru.Min + unit(rng) * (ru.Max - ru.Min);
      const double v = rv.Min + unit(rng) * (rv.Max - rv.Min);
      double p[3];
      model->SurfaceD2(1, u, v, p, nullptr, nullptr, nullptr, nullptr, nullptr);
      const double r = std::hypot(p[0] - 5, p[1] - 5);
      const double edgeDistance = std::min({ std::abs(r - 2),
        std::abs(p[0]),
        std::abs(p[0] - 10),
        std::abs(p[1]),
        std::abs(p[1] - 10) });
      if (edgeDistance < 1e-3)
      {
        continue; // too close to a boundary to be a fair test of either classifier
      }
      const bool inRect = p[0] > 0 && p[0] < 10 && p[1] > 0 && p[1] < 10;
      const bool expected = inRect && r > 2;
      inside += expected;
      inHole += inRect && r < 2;
      outside += !inRect;
      const bool fast = model->SurfaceContains(1, u, v);
      const bool exact = model->SurfaceContainsExact(1, u, v);
      mismatches += (fast != expected) + (exact != expected);
      EXPECT_EQ(fast, expected) << ext << " point (" << p[0] << ", " << p[1] << ")";
    }
    EXPECT_EQ(mismatches, 0);
    EXPECT_GT(inside, 100);
    EXPECT_GT(inHole, 50);
    EXPECT_GT(outside, 50);
  }
}

TEST(OCCTModel, FastContainmentAgreesWithTheExactClassifier)
{
  // On every face of every model: SurfaceContains (box test on faces that are their whole UV box,
  // cached FClass2d otherwise) against BRepClass_FaceClassifier, on random (u,v) in the UV box
  // widened by 10%. Points within 1e-6 of the box sides are skipped for natural faces.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-0.1, 1.1);
  int natural = 0, faces = 0;
  long long compared = 0, mismatched = 0;
  for (const Loaded& m : AllModels())
  {
    const OCCTModel& model = *m.Model;
    for (int f = 1; f <= model.NumberOfEntities(2); ++f)
    {
      ++faces;
      natural += model.HasNaturalBounds(f);
      const hcs::ParameterRange ru = model.SurfaceURange(f), rv = model.SurfaceVRange(f);
      int local = 0;
      for (int i = 0; i < 200; ++i)
      {
        const double su = unit(rng), sv = unit(rng);
        if (std::min({ std::abs(su), std::abs(su - 1), std::abs(sv), std::abs(sv - 1) }) < 1e-6)
        {
          continue;
        }
        const double u = ru.Min + su * (ru.Max - ru.Min), v = rv.Min + sv * (rv.Max - rv.Min);
        const bool fast = model.SurfaceContains(f, u, v);
        const bool exact = model.SurfaceContainsExact(f, u, v);
        local += fast != exact;
        ++compared;
      }
      mismatched += local;
      // Random points essentially never fall within a classifier tolerance of a trimming curve.
      EXPECT_LE(local, 2) << m.Label << " face " << f
                          << (model.HasNaturalBounds(f) ? " (natural)" : " (trimmed)");
    }
  }
  std::printf("containment: %lld queries on %d faces (%d natural UV boxes), %lld disagreements\n",
    compared,
    faces,
    natural,
    mismatched);
  EXPECT_GT(natural, 0);
  EXPECT_LT(natural, faces);
  // The plate with a hole must not be taken for a UV box.
  std::string error;
  auto plate = OCCTModel::Load(ModelFile("plate_hole", "step"), error);
  ASSERT_TRUE(plate);
  EXPECT_FALSE(plate->HasNaturalBounds(1));
  auto sphere = OCCTModel::Load(ModelFile("sphere", "step"), error);
  ASSERT_TRUE(sphere);
  EXPECT_TRUE(sphere->HasNaturalBounds(1));
}

TEST(OCCTModel, FastClassifierAgreesOnRandomPointsOfEveryModel)
{
  // The fast classifier (box test or BRepTopAdaptor_FClass2d, built once) against
  // BRepClass_FaceClassifier (built per query): same answers away from the boundary, and the time
  // per query.
  std::vector<std::string> files;
  for (const char* name : { "plate_hole", "bspline", "torus", "bspline_hole", "loft" })
  {
    files.push_back(ModelFile(name, "step"));
  }
  for (const char* data :
    { "propeller.step", "gear_half.step", "fig1_face.step", "toy_block.step" })
  {
    const std::string path = std::string(HCS_DATA_DIR) + "/" + data;
    if (std::ifstream(path).good())
    {
      files.push_back(path);
    }
  }
  for (const std::string& file : files)
  {
    const std::string name = file.substr(file.find_last_of('/') + 1);
    std::string error;
    auto model = OCCTModel::Load(file, error);
    ASSERT_TRUE(model) << error;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<std::pair<int, std::array<double, 2>>> queries;
    for (int i = 0; i < 5000; ++i)
    {
      const int f = 1 + static_cast<int>(i % model->NumberOfEntities(2));
      const hcs::ParameterRange ru = model->SurfaceURange(f), rv = model->SurfaceVRange(f);
      queries.push_back(
        { f, { ru.Min + unit(rng) * (ru.Max - ru.Min), rv.Min + unit(rng) * (rv.Max - rv.Min) } });
    }
    using Clock = std::chrono::steady_clock;
    int fastIn = 0, exactIn = 0;
    const auto t0 = Clock::now();
    for (const auto& q : queries)
    {
      fastIn += model->SurfaceContains(q.first, q.second[0], q.second[1]);
    }
    const auto t1 = Clock::now();
    for (const auto& q : queries)
    {
      exactIn += model->SurfaceContainsExact(q.first, q.second[0], q.second[1]);
    }
    const auto t2 = Clock::now();
    const double fast = std::chrono::duration<double, std::micro>(t1 - t0).count() / queries.size();
    const double exact =
      std::chrono::duration<double, std::micro>(t2 - t1).count() / queries.size();
    int natural = 0;
    for (int f = 1; f <= model->NumberOfEntities(2); ++f)
    {
      natural += model->HasNaturalBounds(f);
    }
    std::printf("classifier %-26s (%d/%d faces natural) fast %.3f us/query, "
                "BRepClass_FaceClassifier %.3f us/query (inside: %d vs %d of %zu)\n",
      name.c_str(),
      natural,
      model->NumberOfEntities(2),
      fast,
      exact,
      fastIn,
      exactIn,
      queries.size());
    // Random points hit the boundary band with probability ~0; allow a handful.
    EXPECT_LE(std::abs(fastIn - exactIn), 5) << name;
  }
}

// Step files whose trimmed faces the boundary tests walk: the generated models with trimming
// loops that are not their UV box, and every Data/*.step.
std::vector<std::string> TrimmedModelFiles()
{
  std::vector<std::string> files;
  for (const char* name : { "plate_hole", "bspline_hole", "loft", "cone", "cylinder" })
  {
    files.push_back(ModelFile(name, "step"));
  }
  if (DIR* dir = opendir(HCS_DATA_DIR))
  {
    std::vector<std::string> data;
    while (dirent* entry = readdir(dir))
    {
      const std::string file = entry->d_name;
      if (file.size() > 5 && file.substr(file.size() - 5) == ".step")
      {
        data.push_back(std::string(HCS_DATA_DIR) + "/" + file);
      }
    }
    closedir(dir);
    std::sort(data.begin(), data.end());
    files.insert(files.end(), data.begin(), data.end());
  }
  return files;
}

TEST(OCCTModel, ContainmentIsExactNextToTheTrimmingLoops)
{
  // Where the smoother presses a node against the boundary of its face, SurfaceContains must still
  // tell the sides apart. Boundary points come from gmsh (its own reparametrization of each
  // boundary edge on the face), the inward normal from the edge's UV tangent, and which side is
  // the face from BRepClass_FaceClassifier at 1e-3 and 1e-4 of the UV size (where it is
  // unambiguous). Then SurfaceContains must say inside at 1e-5 .. 1e-8 of the UV size on that
  // side, outside on the other, and inside on the boundary point itself. Corners are avoided
  // (the middle 90% of every edge).
  long long checked = 0, wrong = 0, exactOnOutside = 0, outsideProbes = 0;
  for (const std::string& file : TrimmedModelFiles())
  {
    std::string error;
    auto model = OCCTModel::Load(file, error);
    ASSERT_TRUE(model) << error;
    hcs_test::InitializeGmsh();
    gmsh::clear();
    gmsh::open(file);
    const double size = model->ModelSize();
    for (int f = 1; f <= model->NumberOfEntities(2); ++f)
    {
      if (model->HasNaturalBounds(f))
      {
        continue;
      }
      const hcs::ParameterRange ru = model->SurfaceURange(f), rv = model->SurfaceVRange(f);
      const double scale = std::hypot(ru.Max - ru.Min, rv.Max - rv.Min);
      gmsh::vectorpair edges;
      gmsh::model::getBoundary({ { 2, f } }, edges, false, false, false);
      for (const auto& edge : edges)
      {
        const int e = std::abs(edge.second);
        if (model->IsDegeneratedCurve(e) || model->IsSeamCurve(e))
        {
          continue;
        }
        std::vector<double> lo, hi;
        gmsh::model::getParametrizationBounds(1, e, lo, hi);
        for (int k = 0; k < 12; ++k)
        {
          const double span = hi[0] - lo[0];
          const double t = lo[0] + span * (0.05 + 0.9 * (k + 0.5) / 12);
          const double h = 1e-6 * span;
          std::vector<double> uv, before, after, xyz;
          gmsh::model::reparametrizeOnSurface(1, e, { t }, f, uv);
          gmsh::model::reparametrizeOnSurface(1, e, { t - h }, f, before);
          gmsh::model::reparametrizeOnSurface(1, e, { t + h }, f, after);
          gmsh::model::getValue(1, e, { t }, xyz);
          double p[3];
          model->SurfaceD2(f, uv[0], uv[1], p, nullptr, nullptr, nullptr, nullptr, nullptr);
          const double du = after[0] - before[0], dv = after[1] - before[1];
          const double length = std::hypot(du, dv);
          if (!(length > 0.0) || Distance(p, xyz.data()) > 1e-9 * size)
          {
            continue; // gmsh's reparametrization is not this face's pcurve here
          }
          const double nu = -dv / length, nv = du / length;
          auto exact = [&](double s) {
            return model->SurfaceContainsExact(f, uv[0] + s * scale * nu, uv[1] + s * scale * nv);
          };
          double inward = 0.0;
          if (exact(1e-3) && exact(1e-4) && !exact(-1e-3) && !exact(-1e-4))
          {
            inward = 1.0;
          }
          else if (!exact(1e-3) && !exact(1e-4) && exact(-1e-3) && exact(-1e-4))
          {
            inward = -1.0;
          }
          else
          {
            continue; // a thin part or a nearby loop: no unambiguous side
          }
          const bool onTheBoundary = model->SurfaceContains(f, uv[0], uv[1]);
          wrong += !onTheBoundary;
          EXPECT_TRUE(onTheBoundary) << file << " face " << f << " edge " << e << " t=" << t;
          ++checked;
          for (double offset : { 1e-5, 1e-6, 1e-7, 1e-8 })
          {
            const double s = inward * offset * scale;
            const bool in = model->SurfaceContains(f, uv[0] + s * nu, uv[1] + s * nv);
            const bool out = model->SurfaceContains(f, uv[0] - s * nu, uv[1] - s * nv);
            wrong += !in + out;
            EXPECT_TRUE(in && !out)
              << file << " face " << f << " edge " << e << " t=" << t << " offset " << offset
              << ": inside " << in << ", outside " << out;
            checked += 2;
            exactOnOutside += exact(-inward * offset);
            ++outsideProbes;
          }
        }
      }
    }
    gmsh::clear();
  }
  std::printf("containment next to the loops: %lld probes, %lld wrong; BRepClass_FaceClassifier "
              "counts %lld of %lld outside probes (1e-8..1e-5 of the UV size) as on the face\n",
    checked,
    wrong,
    exactOnOutside,
    outsideProbes);
  EXPECT_GT(checked, 2000);
  EXPECT_EQ(wrong, 0);
}

TEST(OCCTModel, ClonesAnswerLikeTheOriginalInParallel)
{
  // CloneForThread shares the shape and the classifier polygons and rebuilds the evaluators: two
  // clones queried from two threads at once must give bit-identical answers to the original
  // queried serially (evaluation, containment, projections).
  for (const std::string& file : { ModelFile("loft", "step"),
         ModelFile("bspline_hole", "step"),
         std::string(HCS_DATA_DIR) + "/propeller.step" })
  {
    std::string error;
    auto model = OCCTModel::Load(file, error);
    ASSERT_TRUE(model) << error;
    struct Query
    {
      int Face, Edge;
      double U, V, T, P[3];
    };
    std::vector<Query> queries;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> unit(-0.05, 1.05), jitter(-0.02, 0.02);
    const double size = model->ModelSize();
    for (int i = 0; i < 400; ++i)
    {
      Query q;
      q.Face = 1 + i % model->NumberOfEntities(2);
      q.Edge = 1 + i % model->NumberOfEntities(1);
      const hcs::ParameterRange ru = model->SurfaceURange(q.Face),
                                rv = model->SurfaceVRange(q.Face);
      const hcs::ParameterRange r = model->CurveRange(q.Edge);
      q.U = ru.Min + unit(rng) * (ru.Max - ru.Min);
      q.V = rv.Min + unit(rng) * (rv.Max - rv.Min);
      q.T = r.Min + unit(rng) * (r.Max - r.Min);
      model->SurfaceD2(q.Face, q.U, q.V, q.P, nullptr, nullptr, nullptr, nullptr, nullptr);
      for (double& x : q.P)
      {
        x += jitter(rng) * size;
      }
      queries.push_back(q);
    }
    auto answer = [&queries](const hcs::GeometryModel& m)
    {
      std::vector<double> out;
      for (const Query& q : queries)
      {
        double p[3], du[3], dv[3], duu[3], duv[3], dvv[3], c[3], d1[3], d2[3];
        m.SurfaceD2(q.Face, q.U, q.V, p, du, dv, duu, duv, dvv);
        m.CurveD2(q.Edge, q.T, c, d1, d2);
        double u = 0, v = 0, distance = 0, t = 0, curveDistance = 0;
        const bool projected = m.ProjectOnSurface(q.Face, q.P, u, v, distance);
        const bool onCurve = m.ProjectOnCurve(q.Edge, q.P, t, curveDistance);
        out.insert(out.end(),
          { p[0],
            p[1],
            p[2],
            du[0],
            dv[1],
            duu[2],
            duv[0],
            dvv[1],
            c[0],
            d1[1],
            d2[2],
            static_cast<double>(m.SurfaceContains(q.Face, q.U, q.V)),
            static_cast<double>(projected),
            u,
            v,
            distance,
            static_cast<double>(onCurve),
            t,
            curveDistance });
      }
      return out;
    };
    const std::vector<double> serial = answer(*model);
    auto a = model->CloneForThread();
    auto b = model->CloneForThread();
    ASSERT_TRUE(a && b);
    std::vector<double> ra, rb;
    std::thread first([&] { ra = answer(*a); });
    std::thread second([&] { rb = answer(*b); });
    first.join();
    second.join();
    ASSERT_EQ(ra.size(), serial.size());
    ASSERT_EQ(rb.size(), serial.size());
    long long differences = 0;
    for (std::size_t i = 0; i < serial.size(); ++i)
    {
      // Bitwise: NaN never appears (every query is a finite point), so != is exact.
      differences += (ra[i] != serial[i]) + (rb[i] != serial[i]);
    }
    EXPECT_EQ(differences, 0) << file;
  }
}

TEST(OCCTModel, ProjectionRecoversKnownParameters)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.02, 0.98);
  int curves = 0, surfaces = 0;
  double worstCurve = 0, worstSurface = 0, worstOffset = 0;
  for (const Loaded& m : AllModels())
  {
    const OCCTModel& model = *m.Model;
    const double size = model.ModelSize();
    for (int e = 1; e <= model.NumberOfEntities(1); ++e)
    {
      if (model.IsDegeneratedCurve(e))
      {
        continue;
      }
      const hcs::ParameterRange r = model.CurveRange(e);
      for (int k = 0; k < 5; ++k)
      {
        const double t = r.Min + unit(rng) * (r.Max - r.Min);
        double p[3], q[3];
        model.CurveD2(e, t, p, nullptr, nullptr);
        double tp = 0, distance = 1;
        ASSERT_TRUE(model.ProjectOnCurve(e, p, tp, distance)) << m.Label << " edge " << e;
        model.CurveD2(e, tp, q, nullptr, nullptr);
        EXPECT_LE(distance, 1e-9 * size) << m.Label << " edge " << e << " t=" << t;
        EXPECT_NEAR(Distance(p, q), distance, 1e-12 * size);
        EXPECT_TRUE(hcs_test::Distance(p, q) <= 1e-9 * size);
        worstCurve = std::max(worstCurve, Distance(p, q));
        ++curves;
      }
    }
    for (int f = 1; f <= model.NumberOfEntities(2); ++f)
    {
      const hcs::ParameterRange ru = model.SurfaceURange(f), rv = model.SurfaceVRange(f);
      int tried = 0;
      for (int k = 0; k < 200 && tried < 6; ++k)
      {
        const double u = ru.Min + unit(rng) * (ru.Max - ru.Min);
        const double v = rv.Min + unit(rng) * (rv.Max - rv.Min);
        if (!model.SurfaceContains(f, u, v))
        {
          continue;
        }
        ++tried;
        double p[3], du[3], dv[3], q[3];
        model.SurfaceD2(f, u, v, p, du, dv, nullptr, nullptr, nullptr);
        double up = 0, vp = 0, distance = 1;
        ASSERT_TRUE(model.ProjectOnSurface(f, p, up, vp, distance)) << m.Label << " face " << f;
        model.SurfaceD2(f, up, vp, q, nullptr, nullptr, nullptr, nullptr, nullptr);
        EXPECT_LE(distance, 1e-9 * size) << m.Label << " face " << f;
        EXPECT_LE(Distance(p, q), 1e-9 * size) << m.Label << " face " << f;
        EXPECT_TRUE(model.SurfaceContains(f, up, vp));
        worstSurface = std::max(worstSurface, Distance(p, q));
        // Lift off the surface along the normal by 1e-3 of the model size: the foot is the same
        // point (curvature radii here are >= 0.5, far above the offset) and the distance the
        // offset.
        const double n[3] = { du[1] * dv[2] - du[2] * dv[1],
          du[2] * dv[0] - du[0] * dv[2],
          du[0] * dv[1] - du[1] * dv[0] };
        const double nn = Norm(n);
        if (nn < 1e-9)
        {
          continue;
        }
        const double delta = 1e-3 * size;
        const double lifted[3] = {
          p[0] + delta * n[0] / nn, p[1] + delta * n[1] / nn, p[2] + delta * n[2] / nn
        };
        ASSERT_TRUE(model.ProjectOnSurface(f, lifted, up, vp, distance));
        model.SurfaceD2(f, up, vp, q, nullptr, nullptr, nullptr, nullptr, nullptr);
        EXPECT_NEAR(distance, delta, 1e-7 * size) << m.Label << " face " << f;
        EXPECT_LE(Distance(p, q), 1e-6 * size) << m.Label << " face " << f;
        worstOffset = std::max(worstOffset, Distance(p, q));
        ++surfaces;
      }
    }
  }
  std::printf("projection: %d curve points (worst %.3g), %d surface points (worst %.3g, lifted "
              "%.3g)\n",
    curves,
    worstCurve,
    surfaces,
    worstSurface,
    worstOffset);
  EXPECT_GT(curves, 100);
  EXPECT_GT(surfaces, 100);
}

TEST(OCCTModel, ProjectionMatchesTheExactShapeDistance)
{
  // ProjectOnSurface (closed forms, or grid + Newton on free-form surfaces, accepted when the
  // foot is inside the face) against BRepExtrema_DistShapeShape between the point and the face
  // (ProjectOnSurfaceExact), for points scattered up to 3% of the model size around every face:
  // the same distance, and a foot on the face.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0), offset(-0.03, 0.03);
  long long compared = 0, freeForm = 0;
  double worst = 0.0;
  for (const Loaded& m : AllModels())
  {
    if (m.Label.find(".igs") != std::string::npos || m.Label.find(".brep") != std::string::npos)
    {
      continue; // the same shapes as the .step models
    }
    const OCCTModel& model = *m.Model;
    const double size = model.ModelSize();
    for (int f = 1; f <= model.NumberOfEntities(2); ++f)
    {
      const hcs::ParameterRange ru = model.SurfaceURange(f), rv = model.SurfaceVRange(f);
      int tried = 0;
      for (int k = 0; k < 400 && tried < 8; ++k)
      {
        const double u = ru.Min + unit(rng) * (ru.Max - ru.Min);
        const double v = rv.Min + unit(rng) * (rv.Max - rv.Min);
        if (!model.SurfaceContainsExact(f, u, v))
        {
          continue;
        }
        ++tried;
        double p[3];
        model.SurfaceD2(f, u, v, p, nullptr, nullptr, nullptr, nullptr, nullptr);
        for (double& x : p)
        {
          x += offset(rng) * size;
        }
        double uf = 0, vf = 0, df = 0, ue = 0, ve = 0, de = 0;
        ASSERT_TRUE(model.ProjectOnSurfaceExact(f, p, ue, ve, de)) << m.Label << " face " << f;
        ASSERT_TRUE(model.ProjectOnSurface(f, p, uf, vf, df)) << m.Label << " face " << f;
        EXPECT_NEAR(df, de, 1e-9 * size)
          << m.Label << " face " << f << " point (" << p[0] << ", " << p[1] << ", " << p[2] << ")";
        EXPECT_TRUE(model.SurfaceContains(f, uf, vf)) << m.Label << " face " << f;
        double q[3];
        model.SurfaceD2(f, uf, vf, q, nullptr, nullptr, nullptr, nullptr, nullptr);
        EXPECT_NEAR(Distance(p, q), df, 1e-12 * size);
        worst = std::max(worst, std::abs(df - de) / size);
        ++compared;
        freeForm += m.Label.find("bspline") != std::string::npos ||
                    m.Label.find("loft") != std::string::npos ||
                    m.Label.find("propeller") != std::string::npos;
      }
    }
  }
  std::printf(
    "projection vs BRepExtrema: %lld points (%lld on free-form models), worst |d - d_exact| "
    "%.3g of the model size\n",
    compared,
    freeForm,
    worst);
  EXPECT_GT(compared, 300);
  EXPECT_GT(freeForm, 50);
}

TEST(OCCTModel, ProjectionStaysOnTheTrimmedFace)
{
  // A point above the hole's center: the nearest point of the untrimmed plane is the hole center,
  // which is not on the face; the nearest point of the face is on the hole's circle.
  std::string error;
  auto model = OCCTModel::Load(ModelFile("plate_hole", "step"), error);
  ASSERT_TRUE(model) << error;
  for (double height : { 0.0, 1.0 })
  {
    const double p[3] = { 5.3, 5.0, height };
    double u = 0, v = 0, distance = 0;
    ASSERT_TRUE(model->ProjectOnSurface(1, p, u, v, distance));
    double q[3];
    model->SurfaceD2(1, u, v, q, nullptr, nullptr, nullptr, nullptr, nullptr);
    EXPECT_TRUE(model->SurfaceContains(1, u, v));
    EXPECT_NEAR(std::hypot(q[0] - 5, q[1] - 5), 2.0, 1e-6);
    EXPECT_NEAR(q[0], 7.0, 1e-5); // along +x from the center
    EXPECT_NEAR(distance, std::hypot(1.7, height), 1e-6);
  }
  // A point outside the plate projects onto its border.
  const double p[3] = { -1.0, 3.0, 0.5 };
  double u = 0, v = 0, distance = 0;
  ASSERT_TRUE(model->ProjectOnSurface(1, p, u, v, distance));
  double q[3];
  model->SurfaceD2(1, u, v, q, nullptr, nullptr, nullptr, nullptr, nullptr);
  const double expected[3] = { 0.0, 3.0, 0.0 };
  EXPECT_TRUE(Near(q, expected, 1e-6));
  EXPECT_NEAR(distance, std::hypot(1.0, 0.5), 1e-6);

  // Curves: a point beyond an edge's end projects to that end (restricted to the edge range).
  auto box = OCCTModel::Load(ModelFile("box", "step"), error);
  ASSERT_TRUE(box);
  for (int e = 1; e <= box->NumberOfEntities(1); ++e)
  {
    const hcs::ParameterRange r = box->CurveRange(e);
    double a[3], b[3];
    box->CurveD2(e, r.Min, a, nullptr, nullptr);
    box->CurveD2(e, r.Max, b, nullptr, nullptr);
    const double beyond[3] = { 2 * b[0] - a[0], 2 * b[1] - a[1], 2 * b[2] - a[2] };
    double t = 0;
    ASSERT_TRUE(box->ProjectOnCurve(e, beyond, t, distance));
    EXPECT_NEAR(t, r.Max, 1e-9 * (r.Max - r.Min));
    EXPECT_NEAR(distance, Distance(a, b), 1e-9);
  }
}

TEST(OCCTModel, EvaluationMatchesGmsh)
{
  // gmsh evaluates the same STEP file through its own entity classes; same tag + same parameter
  // must give the same point, which checks the entity numbering and the parameterization at once.
  for (const std::string& name : ModelNames())
  {
    const std::string path = ModelFile(name, "step");
    std::string error;
    auto model = OCCTModel::Load(path, error);
    ASSERT_TRUE(model) << error;
    hcs_test::InitializeGmsh();
    gmsh::clear();
    gmsh::open(path);
    for (int dim = 1; dim <= 2; ++dim)
    {
      gmsh::vectorpair entities;
      gmsh::model::getEntities(entities, dim);
      ASSERT_EQ(static_cast<int>(entities.size()), model->NumberOfEntities(dim)) << name;
      for (const auto& entity : entities)
      {
        const int tag = entity.second;
        std::vector<double> params, coord;
        if (dim == 1)
        {
          if (model->IsDegeneratedCurve(tag))
          {
            continue;
          }
          const hcs::ParameterRange r = model->CurveRange(tag);
          params = { r.Min + 0.3 * (r.Max - r.Min) };
        }
        else
        {
          const hcs::ParameterRange ru = model->SurfaceURange(tag), rv = model->SurfaceVRange(tag);
          params = { ru.Min + 0.4 * (ru.Max - ru.Min), rv.Min + 0.6 * (rv.Max - rv.Min) };
        }
        gmsh::model::getValue(dim, tag, params, coord);
        ASSERT_EQ(coord.size(), 3u);
        double p[3];
        if (dim == 1)
          model->CurveD2(tag, params[0], p, nullptr, nullptr);
        else
          model->SurfaceD2(
            tag, params[0], params[1], p, nullptr, nullptr, nullptr, nullptr, nullptr);
        EXPECT_TRUE(Near(p, coord.data(), 1e-9 * model->ModelSize()))
          << name << " dim " << dim << " tag " << tag;
      }
    }
    gmsh::clear();
  }
}

TEST(OCCTModel, BadInputsGiveClearErrors)
{
  std::string error;
  // Missing file.
  EXPECT_FALSE(OCCTModel::Load(hcs_test::OutputPath("does_not_exist.step"), error));
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;
  EXPECT_FALSE(OCCTModel::Load("", error));
  EXPECT_NE(error.find("does not exist"), std::string::npos) << error;

  // A directory is not a file.
  const std::string dir = hcs_test::OutputPath("a_directory.step");
  ::mkdir(dir.c_str(), 0755);
  EXPECT_FALSE(OCCTModel::Load(dir, error));
  EXPECT_NE(error.find("not a regular file"), std::string::npos) << error;

  // Unreadable file (only testable when not running as root, who reads everything).
  const std::string locked = hcs_test::OutputPath("locked.step");
  hcs_test::WriteText(locked, "ISO-10303-21;\n");
  ::chmod(locked.c_str(), 0);
  if (::geteuid() != 0)
  {
    EXPECT_FALSE(OCCTModel::Load(locked, error));
    EXPECT_NE(error.find("cannot be opened"), std::string::npos) << error;
  }
  ::chmod(locked.c_str(), 0644);

  // Unknown extension.
  const std::string unknown = hcs_test::OutputPath("model.stl");
  hcs_test::WriteText(unknown, "solid x\nendsolid x\n");
  EXPECT_FALSE(OCCTModel::Load(unknown, error));
  EXPECT_NE(error.find("unknown extension"), std::string::npos) << error;

  // Text files named like CAD files; also a real model under another format's extension.
  for (const char* ext : { "step", "STP", "igs", "IGES", "brep", "brp" })
  {
    const std::string path = hcs_test::OutputPath(std::string("not_cad.") + ext);
    hcs_test::WriteText(path, "this is a plain text file,\nnot a CAD model\n");
    EXPECT_FALSE(OCCTModel::Load(path, error)) << path;
    EXPECT_NE(error.find("not a readable"), std::string::npos) << path << ": " << error;
  }
  {
    const std::string brepAsStep = hcs_test::OutputPath("brep_content.step");
    std::ifstream in(ModelFile("box", "brep"));
    std::ofstream out(brepAsStep);
    out << in.rdbuf();
    out.close();
    EXPECT_FALSE(OCCTModel::Load(brepAsStep, error));
    EXPECT_NE(error.find("STEP"), std::string::npos) << error;
  }
  // Empty shapes, as gmsh writes an empty model.
  hcs_test::InitializeGmsh();
  gmsh::clear();
  gmsh::model::add("empty");
  gmsh::model::occ::synchronize();
  for (const char* ext : { "brep", "step" })
  {
    const std::string path = hcs_test::OutputPath(std::string("empty.") + ext);
    gmsh::write(path);
    EXPECT_FALSE(OCCTModel::Load(path, error)) << path;
    EXPECT_TRUE(error.find("empty") != std::string::npos ||
                error.find("no transferable shape") != std::string::npos)
      << path << ": " << error;
    std::printf("empty %s: %s\n", ext, error.c_str());
  }
  gmsh::clear();

  // Case-insensitive extensions load fine.
  const std::string upper = hcs_test::OutputPath("BOX_UPPER.STEP");
  {
    std::ifstream in(ModelFile("box", "step"));
    std::ofstream out(upper);
    out << in.rdbuf();
  }
  auto model = OCCTModel::Load(upper, error);
  EXPECT_TRUE(model) << error;

  // Out-of-range tags do not crash and say "no such entity".
  ASSERT_TRUE(model);
  double p[3];
  model->VertexPoint(999, p);
  EXPECT_FALSE(std::isfinite(p[0]));
  EXPECT_FALSE(model->SurfaceContains(0, 0, 0));
  double t = 0, d = 0, u = 0, v = 0;
  EXPECT_FALSE(model->ProjectOnCurve(13, p, t, d));
  EXPECT_FALSE(model->ProjectOnSurface(7, p, u, v, d));
  EXPECT_FALSE(model->EntityBounds(2, 7, p, p));
}
