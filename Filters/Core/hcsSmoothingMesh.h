// The mesh the hierarchical smoother works on, as flat arrays, and the derived data the node
// solvers need at every visit (node-to-cell adjacency, reference elements, local sizes, stage
// orderings).
//
// Why flat arrays: the smoother visits every node many times and, at each visit, gathers the
// coordinates of the few cells around that node. Compressed-row (CSR) arrays make that gather a
// couple of contiguous reads with no pointer chasing and no allocation. The VTK filter fills the
// struct from a vtkUnstructuredGrid once and copies the result back once.
#pragma once

#include "hcsElementType.h"

#include <cstdint>
#include <string>
#include <vector>

namespace hcs
{

class ReferenceElement;

/// Flat mesh: nodes with their CAD classification, cells in CSR form with VTK node order.
struct SmoothingMesh
{
  /// 3: volume cells (tetrahedra, hexahedra, wedges, pyramids). 2: planar triangles and
  /// quadrilaterals that all lie on one planar CAD face (dimension-2 nodes are the interior of
  /// such a mesh, dimension-1 nodes its boundary).
  int Dimension = 3;
  std::vector<double> Points;              ///< 3 per node, always xyz
  std::vector<long long> CellOffsets;      ///< CSR, NumberOfCells() + 1 entries, starts at 0
  std::vector<long long> CellConnectivity; ///< VTK node order
  std::vector<ElementType> CellTypes;      ///< one per cell
  std::vector<int> NodeDimension;          ///< CADEntityDimension: 0 vertex .. 3 interior
  std::vector<int> NodeTag;                ///< CADEntityTag (1-based per dimension)
  std::vector<double> NodeParameters;      ///< 2 per node: (t,0) on a curve, (u,v) on a face

  /// Optional, empty or one entry per node: nonzero = the node never moves (ghost nodes of a
  /// distributed piece, nodes the user pinned). Frozen nodes still shape the objective of the
  /// cells they belong to.
  std::vector<unsigned char> Frozen;

  long long NumberOfNodes() const { return static_cast<long long>(Points.size() / 3); }
  long long NumberOfCells() const { return static_cast<long long>(CellTypes.size()); }
  bool IsFrozen(long long node) const
  {
    return !Frozen.empty() && Frozen[static_cast<std::size_t>(node)] != 0;
  }
};

/// Checks array sizes, offsets, connectivity ranges, node counts per cell type (the linear
/// element's, or a complete Lagrange element's of order 2..MaximumLagrangeOrder), and that every
/// cell has the mesh's dimension. Returns an empty string when the mesh is consistent, otherwise
/// one line describing the first problem.
std::string ValidateSmoothingMesh(const SmoothingMesh& mesh);

/// Local edges of a linear element in VTK node order: pairs of local node indices.
/// `count` receives the number of edges (3, 4, 6, 12, 9, 8).
const int (*ElementEdges(ElementType type, int& count))[2];

/// Mean edge length of the ideal (unit-measure) element of a type, over its corner edges.
double IdealMeanEdgeLength(ElementType type);

/// Derived, read-only data built once per Run(): what each node visit needs besides coordinates.
struct SmoothingTopology
{
  /// Cells around node n: NodeCells[NodeCellOffsets[n] .. NodeCellOffsets[n+1]).
  std::vector<long long> NodeCellOffsets;
  std::vector<long long> NodeCells;
  /// Position of node n inside each of those cells (the local index `a` of the derivatives;
  /// up to MaximumElementNodeCount - 1 for Lagrange cells).
  std::vector<std::uint16_t> NodeLocalIndex;

  /// Reference element of each cell, of its family and order (looked up once, not per visit).
  std::vector<const ReferenceElement*> CellReference;

  /// Mean length of the edges of the cells around each node, measured on the input mesh: the
  /// scale of the displacement convergence test. Never zero (falls back to the mesh mean). For
  /// the nodes of Lagrange cells too, the edges are the cell's (between its vertices), so the
  /// tolerance means the same fraction of the element size at every order.
  std::vector<double> LocalSize;

  /// The target size of each cell in the units of det S: the measure of the ideal-shaped cell of
  /// its type whose edges have the mean LocalSize of its corner nodes. Measured on the input
  /// mesh and fixed for the run: the scale of the per-cell regularization (a tangled or
  /// collapsing cell keeps the size its neighbourhood had). Positive.
  std::vector<double> CellReferenceMeasure;

  /// Largest number of cells around one node.
  int MaximumValence = 0;

  /// Builds everything above. The mesh must pass ValidateSmoothingMesh.
  static SmoothingTopology Build(const SmoothingMesh& mesh);
};

/// Fills topology.CellReferenceMeasure from topology.LocalSize (SmoothingTopology::Build calls
/// it; a piece of a distributed mesh calls it again once its copies have their owners' sizes).
void ComputeCellReferenceMeasures(const SmoothingMesh& mesh, SmoothingTopology& topology);

} // namespace hcs
