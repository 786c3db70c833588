// Mesh nodes with their CAD classification, read through the gmsh API (from a .msh file or from
// the mesh gmsh holds in memory), in the layout ValidateNodeClassification takes. Also pairs each
// Data/*.msh with the Data/*.step it was meshed from.
#pragma once

#include <gmsh.h>

#include <algorithm>
#include <dirent.h>
#include <string>
#include <utility>
#include <vector>

namespace hcs_test
{

struct ClassifiedNodes
{
  std::vector<double> Points;     // 3 per node
  std::vector<int> Dimension;     // 1 per node
  std::vector<int> Tag;           // 1 per node
  std::vector<double> Parameters; // 2 per node
  long long Size() const { return static_cast<long long>(this->Dimension.size()); }
};

/// Nodes of the mesh of the current gmsh model, each on its lowest-dimensional entity.
inline ClassifiedNodes NodesOfCurrentMesh()
{
  ClassifiedNodes nodes;
  gmsh::vectorpair entities;
  gmsh::model::getEntities(entities);
  for (const auto& entity : entities)
  {
    std::vector<std::size_t> tags;
    std::vector<double> coord, param;
    gmsh::model::mesh::getNodes(tags, coord, param, entity.first, entity.second, false, true);
    const bool hasParam = (entity.first == 1 || entity.first == 2) &&
                          param.size() == tags.size() * static_cast<std::size_t>(entity.first);
    for (std::size_t i = 0; i < tags.size(); ++i)
    {
      nodes.Points.insert(nodes.Points.end(), coord.begin() + 3 * i, coord.begin() + 3 * i + 3);
      nodes.Dimension.push_back(entity.first);
      nodes.Tag.push_back(entity.second);
      double uv[2] = { 0.0, 0.0 };
      if (hasParam)
      {
        for (int k = 0; k < entity.first; ++k)
        {
          uv[k] = param[entity.first * i + k];
        }
      }
      nodes.Parameters.push_back(uv[0]);
      nodes.Parameters.push_back(uv[1]);
    }
  }
  return nodes;
}

inline ClassifiedNodes ReadMeshNodes(const std::string& mshPath)
{
  gmsh::clear();
  gmsh::open(mshPath);
  ClassifiedNodes nodes = NodesOfCurrentMesh();
  gmsh::clear();
  return nodes;
}

inline std::vector<std::string> DataFiles(const std::string& extension)
{
  std::vector<std::string> files;
  if (DIR* dir = opendir(HCS_DATA_DIR))
  {
    while (dirent* entry = readdir(dir))
    {
      const std::string file = entry->d_name;
      if (file.size() > extension.size() &&
          file.compare(file.size() - extension.size(), extension.size(), extension) == 0)
      {
        files.push_back(file);
      }
    }
    closedir(dir);
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// (mesh, CAD) pairs of Data/: the CAD file of `x_y.msh` is the longest `x*.step` stem that
/// prefixes the mesh stem (tiny_box_tet.msh -> tiny_box.step).
inline std::vector<std::pair<std::string, std::string>> DataMeshCADPairs()
{
  std::vector<std::pair<std::string, std::string>> pairs;
  const std::vector<std::string> steps = DataFiles(".step");
  for (const std::string& msh : DataFiles(".msh"))
  {
    const std::string stem = msh.substr(0, msh.size() - 4);
    std::string best;
    for (const std::string& step : steps)
    {
      const std::string s = step.substr(0, step.size() - 5);
      if (stem.compare(0, s.size(), s) == 0 && (stem.size() == s.size() || stem[s.size()] == '_') &&
          s.size() > best.size())
      {
        best = s;
      }
    }
    if (!best.empty())
    {
      pairs.push_back({ std::string(HCS_DATA_DIR) + "/" + msh,
        std::string(HCS_DATA_DIR) + "/" + best + ".step" });
    }
  }
  return pairs;
}

} // namespace hcs_test
