// Test geometries for the CAD tests, built with gmsh's OpenCASCADE kernel (which calls
// BRepPrimAPI_MakeBox/Cylinder/Sphere/Cone/Torus and GeomAPI for the B-spline patch) and written
// to HCS_TEST_OUTPUT_DIR as BREP and STEP; IGES is written by hcs::OCCTModel::Write from the BREP.
// gmsh is used instead of OCCT directly because the tests do not see OCCT's include directories
// (hcs_cad keeps them private).
#pragma once

#include "hcsOCCTModel.h"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

namespace hcs_test
{

inline void InitializeGmsh()
{
  static bool initialized = false;
  if (!initialized)
  {
    gmsh::initialize();
    gmsh::option::setNumber("General.Terminal", 0);
    initialized = true;
  }
}

/// Names of the generated models; each has a closed-form bounding box diagonal.
inline const std::vector<std::string>& ModelNames()
{
  static const std::vector<std::string> names = {
    "box", "cylinder", "sphere", "cone", "torus", "bspline", "plate_hole", "bspline_hole", "loft"
  };
  return names;
}

/// Diagonal of the exact bounding box of each generated model.
inline double ExpectedModelSize(const std::string& name)
{
  if (name == "box")
    return std::sqrt(1.0 + 4.0 + 9.0); // 1 x 2 x 3
  if (name == "cylinder")
    return std::sqrt(4.0 + 4.0 + 4.0); // r = 1, h = 2
  if (name == "sphere")
    return std::sqrt(3.0 * 4.0); // r = 1
  if (name == "cone")
    return std::sqrt(4.0 + 4.0 + 4.0); // r = 1 at the base, apex at z = 2
  if (name == "torus")
    return std::sqrt(25.0 + 25.0 + 1.0); // R = 2, r = 0.5
  if (name == "plate_hole")
    return std::sqrt(100.0 + 100.0); // 10 x 10 plate in z = 0
  return -1.0; // bspline, bspline_hole, loft: no closed form (control net bounds only)
}

inline std::string OutputPath(const std::string& file)
{
  return std::string(HCS_TEST_OUTPUT_DIR) + "/" + file;
}

/// Builds model `name` in a fresh gmsh model (the current one afterwards).
inline void BuildInGmsh(const std::string& name)
{
  InitializeGmsh();
  gmsh::clear();
  gmsh::model::add(name);
  namespace occ = gmsh::model::occ;
  if (name == "box")
  {
    occ::addBox(0, 0, 0, 1, 2, 3);
  }
  else if (name == "cylinder")
  {
    occ::addCylinder(0, 0, 0, 0, 0, 2, 1);
  }
  else if (name == "sphere")
  {
    occ::addSphere(0, 0, 0, 1);
  }
  else if (name == "cone")
  {
    occ::addCone(0, 0, 0, 0, 0, 2, 1, 0); // r2 = 0: a true apex
  }
  else if (name == "torus")
  {
    occ::addTorus(0, 0, 0, 2, 0.5);
  }
  else if (name == "bspline" || name == "bspline_hole")
  {
    // 5 x 4 control net over [0,4] x [0,3] with a bump: a cubic x cubic patch.
    std::vector<int> points;
    for (int j = 0; j < 4; ++j)
    {
      for (int i = 0; i < 5; ++i)
      {
        const double z = 0.4 * std::sin(1.3 * i) * std::cos(0.9 * j) + 0.1 * i * j;
        points.push_back(occ::addPoint(i, j, z));
      }
    }
    const int patch = occ::addBSplineSurface(points, 5);
    if (name == "bspline_hole")
    {
      gmsh::vectorpair controlPoints;
      for (const int point : points)
      {
        controlPoints.push_back({ 0, point });
      }
      occ::remove(controlPoints);
      // A trimmed B-spline face: the patch minus a vertical cylinder, whose intersection curve
      // (a B-spline pcurve) is the inner loop.
      const int cylinder = occ::addCylinder(2.1, 1.4, -3, 0, 0, 6, 0.6);
      gmsh::vectorpair out;
      std::vector<gmsh::vectorpair> map;
      occ::cut({ { 2, patch } }, { { 3, cylinder } }, out, map);
    }
  }
  else if (name == "loft")
  {
    // A loft through three four-edge sections (straight sides, a spline bottom and an
    // overhanging spline top): four B-spline side faces and two planes trimmed by splines.
    std::vector<int> wires;
    for (int j = 0; j < 3; ++j)
    {
      const double y = 0.5 * j, s = j == 1 ? 1.15 : 1.0;
      const int p0 = occ::addPoint(0, y, 0), p1 = occ::addPoint(2 * s, y, 0);
      const int p2 = occ::addPoint(2 * s, y, 0.6), p3 = occ::addPoint(0, y, 0.6);
      std::vector<int> top{ p2 };
      for (const auto& xz :
        std::vector<std::pair<double, double>>{
          { 1.6, 0.65 }, { 1.0, 0.8 }, { 1.2, 1.1 }, { 0.75, 1.2 }, { 0.5, 0.8 }, { 0.2, 0.65 } })
      {
        top.push_back(occ::addPoint(xz.first * s, y, xz.second + 0.1 * j));
      }
      top.push_back(p3);
      const int middle = occ::addPoint(s, y, -0.1 - 0.05 * j);
      wires.push_back(occ::addWire({ occ::addSpline({ p0, middle, p1 }),
        occ::addLine(p1, p2),
        occ::addSpline(top),
        occ::addLine(p3, p0) }));
    }
    gmsh::vectorpair loft;
    occ::addThruSections(wires, loft, -1, true, false);
    occ::synchronize();
    // Keep the solid and its boundary only (the section wires and spline points stay otherwise).
    gmsh::vectorpair keep = loft, boundary;
    for (int dim = 3; dim > 0; --dim)
    {
      gmsh::vectorpair of;
      for (const auto& e : keep)
      {
        if (e.first == dim)
        {
          of.push_back(e);
        }
      }
      gmsh::model::getBoundary(of, boundary, false, false, false);
      for (auto& b : boundary)
      {
        b.second = std::abs(b.second);
      }
      keep.insert(keep.end(), boundary.begin(), boundary.end());
    }
    for (int dim = 2; dim >= 0; --dim)
    {
      gmsh::vectorpair all, drop;
      gmsh::model::getEntities(all, dim);
      for (const auto& e : all)
      {
        if (std::find(keep.begin(), keep.end(), e) == keep.end())
        {
          drop.push_back(e);
        }
      }
      occ::remove(drop);
    }
  }
  else if (name == "plate_hole")
  {
    const int plate = occ::addRectangle(0, 0, 0, 10, 10);
    const int hole = occ::addDisk(5, 5, 0, 2, 2);
    gmsh::vectorpair out;
    std::vector<gmsh::vectorpair> map;
    occ::cut({ { 2, plate } }, { { 2, hole } }, out, map);
  }
  else
  {
    throw std::runtime_error("unknown test model " + name);
  }
  occ::synchronize();
}

/// Path of model `name` in format `ext` ("brep", "step" or "igs"), generated on first use.
inline std::string ModelFile(const std::string& name, const std::string& ext)
{
  static std::map<std::string, std::string> done;
  const std::string key = name + "." + ext;
  auto it = done.find(key);
  if (it != done.end())
  {
    return it->second;
  }
  // The process id keeps parallel test processes (ctest -j) from writing each other's files;
  // the files are removed when the process exits.
  static struct Cleanup
  {
    std::vector<std::string> Files;
    ~Cleanup()
    {
      for (const std::string& file : this->Files)
      {
        std::remove(file.c_str());
      }
    }
  } cleanup;
  const std::string path =
    OutputPath("hcs_model_" + std::to_string(static_cast<long>(::getpid())) + "_" + key);
  cleanup.Files.push_back(path);
  if (ext == "brep" || ext == "step")
  {
    BuildInGmsh(name);
    gmsh::write(path);
    gmsh::clear();
  }
  else
  {
    std::string error;
    auto model = hcs::OCCTModel::Load(ModelFile(name, "brep"), error);
    if (!model || !model->Write(path, error))
    {
      throw std::runtime_error("cannot write " + path + ": " + error);
    }
  }
  done[key] = path;
  return path;
}

inline void WriteText(const std::string& path, const std::string& text)
{
  std::ofstream out(path);
  out << text;
}

inline double Norm(const double a[3])
{
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

inline double Distance(const double a[3], const double b[3])
{
  const double d[3] = { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
  return Norm(d);
}

} // namespace hcs_test
