// A structural check of a .msh file before libgmsh reads it.
//
// libgmsh 4.8 trusts the counts and tags of an MSH file: a node tag of -2147483648 or 2^63-1,
// a block count of -5 or 1e11, a block holding more nodes than its section header announced,
// make it write out of bounds or free twice, and the process dies (a ParaView session with it).
// This pre-scan walks the sections the way gmsh's readers do (same line buffers, same tokens,
// same section matching) and refuses a file in which gmsh would read anything out of range:
// counts that do not add up or do not fit in the bytes left, tags outside 1..2^31-1 (gmsh looks
// nodes up by int), duplicate tags, elements or periodic links that use undefined nodes or
// entities, unknown element types, non-finite coordinates, lines longer than gmsh's buffers.
//
// It is no second parser: it keeps only the node tags and entity keys it needs to check the
// references, and gmsh still reads the file. What it accepts: MSH 4.1 and 2.2, ASCII or binary
// (native byte order), sections $MeshFormat, $PhysicalNames, $Entities, $Nodes, $Elements,
// $Periodic (4.1), $ParametricNodes (2.2) and any section gmsh skips. It refuses partitioned
// meshes, ghost elements and post-processing data ($NodeData, $ElementData, $ElementNodeData),
// which gmsh would also read. It assumes gmsh reads with Mesh.IgnorePeriodicity = 1 and
// Mesh.IgnoreParametrization = 1 (the reader sets both).
#pragma once

#include <cstdint>
#include <string>

namespace hcs
{

struct MshPreScanReport
{
  bool Valid = false;
  /// Why the file was refused: the section, where (line, or byte offset in a binary file) and
  /// what, e.g. "$Elements, line 57: element 12 uses node 99, which $Nodes does not define".
  std::string Error;
  double Version = 0.0;
  bool Binary = false;
  std::uint64_t Nodes = 0;
  std::uint64_t Elements = 0;
};

/// Checks the file at `path` (which the caller has made sure is a regular file).
MshPreScanReport PreScanMsh(const std::string& path);

} // namespace hcs
