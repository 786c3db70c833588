// The core's Lagrange elements against VTK's own Lagrange cells (VTK 9.2): node order (the
// parametric coordinates of every node), shape functions and their derivatives at random
// points, and the cell type ids; then the quality filter on grids of Lagrange cells mixed with
// linear ones: a straight-sided Lagrange cell measures as its linear cell, a curved one is
// measured, a folded one is inverted, incomplete or anisotropic cells are reported.
#include "vtkMeshDistortionQuality.h"

#include "hcsDistortion.h"
#include "hcsElementType.h"
#include "hcsGridConversion.h"
#include "hcsLagrangeBasis.h"
#include "hcsQuadrature.h"
#include "hcsReferenceElement.h"

#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkGenericCell.h>
#include <vtkHigherOrderHexahedron.h>
#include <vtkHigherOrderQuadrilateral.h>
#include <vtkHigherOrderWedge.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <Eigen/Dense>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace
{
using hcs::ElementType;

const ElementType Families[] = { ElementType::Triangle,
  ElementType::Quadrilateral,
  ElementType::Tetrahedron,
  ElementType::Hexahedron,
  ElementType::Wedge };

using CellPointer = std::unique_ptr<vtkCell, void (*)(vtkCell*)>;

// A VTK Lagrange cell of the family and order with `n` points at the origin.
CellPointer MakeCell(ElementType type, int order)
{
  const int n = hcs::LagrangeNodeCount(type, order);
  CellPointer cell(vtkGenericCell::InstantiateCell(hcs::VTKLagrangeCellTypeFromElementType(type)),
    [](vtkCell* c) { c->Delete(); });
  if (auto* hex = vtkHigherOrderHexahedron::SafeDownCast(cell.get()))
    hex->SetOrder(order, order, order);
  else if (auto* quad = vtkHigherOrderQuadrilateral::SafeDownCast(cell.get()))
    quad->SetOrder(order, order);
  else if (auto* wedge = vtkHigherOrderWedge::SafeDownCast(cell.get()))
    wedge->SetOrder(order, order, order, n);
  cell->PointIds->SetNumberOfIds(n);
  cell->Points->SetNumberOfPoints(n);
  for (int i = 0; i < n; ++i)
  {
    cell->PointIds->SetId(i, i);
    cell->Points->SetPoint(i, 0.0, 0.0, 0.0);
  }
  cell->Initialize();
  return cell;
}

TEST(LagrangeCells, CellTypeIdsAreVTKs)
{
  EXPECT_EQ(hcs::VTKLagrangeCellTypeFromElementType(ElementType::Triangle), VTK_LAGRANGE_TRIANGLE);
  EXPECT_EQ(hcs::VTKLagrangeCellTypeFromElementType(ElementType::Quadrilateral),
    VTK_LAGRANGE_QUADRILATERAL);
  EXPECT_EQ(
    hcs::VTKLagrangeCellTypeFromElementType(ElementType::Tetrahedron), VTK_LAGRANGE_TETRAHEDRON);
  EXPECT_EQ(
    hcs::VTKLagrangeCellTypeFromElementType(ElementType::Hexahedron), VTK_LAGRANGE_HEXAHEDRON);
  EXPECT_EQ(hcs::VTKLagrangeCellTypeFromElementType(ElementType::Wedge), VTK_LAGRANGE_WEDGE);
  EXPECT_EQ(hcs::VTKLagrangeCellTypeFromElementType(ElementType::Pyramid), VTK_LAGRANGE_PYRAMID);
  for (ElementType type : Families)
  {
    ElementType back = ElementType::Pyramid;
    EXPECT_TRUE(
      hcs::LagrangeElementTypeFromVTKCellType(hcs::VTKLagrangeCellTypeFromElementType(type), back));
    EXPECT_EQ(back, type);
  }
  ElementType unused;
  EXPECT_FALSE(hcs::LagrangeElementTypeFromVTKCellType(VTK_LAGRANGE_PYRAMID, unused));
  EXPECT_FALSE(hcs::LagrangeElementTypeFromVTKCellType(VTK_HEXAHEDRON, unused));
}

TEST(LagrangeCells, NodeOrderIsVTKs)
{
  for (ElementType type : Families)
  {
    for (int p = 1; p <= hcs::MaximumLagrangeOrder; ++p)
    {
      SCOPED_TRACE(std::string(hcs::ElementTypeName(type)) + " order " + std::to_string(p));
      const CellPointer cell = MakeCell(type, p);
      const hcs::LagrangeBasis basis(type, p);
      ASSERT_EQ(cell->GetNumberOfPoints(), basis.NumberOfNodes());
      const double* pcoords = cell->GetParametricCoords();
      ASSERT_NE(pcoords, nullptr);
      for (int n = 0; n < basis.NumberOfNodes(); ++n)
      {
        double xi[3] = { 0, 0, 0 };
        basis.MasterNode(n, xi);
        for (int c = 0; c < 3; ++c)
        {
          ASSERT_NEAR(xi[c], pcoords[3 * n + c], 1e-12) << "node " << n << " coordinate " << c;
        }
      }
    }
  }
}

TEST(LagrangeCells, ShapeFunctionsAndDerivativesAreVTKs)
{
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (ElementType type : Families)
  {
    for (int p = 2; p <= 5; ++p)
    {
      SCOPED_TRACE(std::string(hcs::ElementTypeName(type)) + " order " + std::to_string(p));
      const CellPointer cell = MakeCell(type, p);
      const hcs::LagrangeBasis basis(type, p);
      const int n = basis.NumberOfNodes();
      const int dim = basis.Dimension();
      std::vector<double> N(n), dN(n * dim), vtkN(n), vtkDerivs(n * dim);
      for (int trial = 0; trial < 10; ++trial)
      {
        double x[3] = { unit(rng), unit(rng), unit(rng) };
        if (type == ElementType::Triangle || type == ElementType::Wedge)
        {
          x[1] *= 1.0 - x[0];
        }
        if (type == ElementType::Tetrahedron)
        {
          x[1] *= 1.0 - x[0];
          x[2] *= 1.0 - x[0] - x[1];
        }
        if (dim == 2)
          x[2] = 0.0;
        basis.Evaluate(x, N.data(), dN.data());
        cell->InterpolateFunctions(x, vtkN.data());
        cell->InterpolateDerivs(x, vtkDerivs.data());
        // VTK 9.2's layout: the Lagrange simplices and the wedge list all derivatives along r,
        // then along s (then t), as the linear cells do; the Lagrange quadrilateral and
        // hexahedron interleave them node by node.
        const bool interleaved =
          type == ElementType::Quadrilateral || type == ElementType::Hexahedron;
        for (int i = 0; i < n; ++i)
        {
          EXPECT_NEAR(N[i], vtkN[i], 1e-11) << "node " << i;
          for (int k = 0; k < dim; ++k)
          {
            const double vtk = interleaved ? vtkDerivs[i * dim + k] : vtkDerivs[k * n + i];
            EXPECT_NEAR(dN[i * dim + k], vtk, 1e-9) << "node " << i << " d/dx" << k;
          }
        }
      }
    }
  }
}

// ---- the quality filter on Lagrange cells --------------------------------------------------

struct Cell
{
  int VTKType;
  std::vector<double> Points;
};

vtkSmartPointer<vtkUnstructuredGrid> MakeGrid(const std::vector<Cell>& cells)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  grid->Allocate(static_cast<vtkIdType>(cells.size()));
  for (const Cell& cell : cells)
  {
    vtkNew<vtkIdList> ids;
    for (std::size_t i = 0; i < cell.Points.size() / 3; ++i)
    {
      ids->InsertNextId(points->InsertNextPoint(&cell.Points[3 * i]));
    }
    grid->InsertNextCell(cell.VTKType, ids);
  }
  grid->SetPoints(points);
  return grid;
}

// Nodes of the Lagrange cell x = F(master node), 3 coordinates each.
template<typename F>
std::vector<double> LagrangeNodes(ElementType type, int order, F map)
{
  const hcs::LagrangeBasis basis(type, order);
  std::vector<double> points;
  for (int n = 0; n < basis.NumberOfNodes(); ++n)
  {
    double xi[3] = { 0, 0, 0 };
    basis.MasterNode(n, xi);
    const std::array<double, 3> x = map(xi);
    points.insert(points.end(), x.begin(), x.end());
  }
  return points;
}

class WarningCounter : public vtkCommand
{
public:
  static WarningCounter* New() { return new WarningCounter; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    ++this->Warnings;
    this->Last = data ? static_cast<const char*>(data) : "";
  }
  int Warnings = 0;
  std::string Last;
};

double CellValue(vtkUnstructuredGrid* grid, const char* name, vtkIdType c)
{
  vtkDataArray* array = grid->GetCellData()->GetArray(name);
  return array ? array->GetComponent(c, 0) : std::nan("");
}

// eta_e = sqrt(int eta(S)^2 over the unit ideal) for a hexahedron with the closed-form map
// Jacobian DF(xi): S = DF D(phi_I)^-1, the ideal a cube of volume 1, 12^3 Gauss points.
template<typename Jacobian>
double ReferenceDistortion(Jacobian DF)
{
  const hcs::QuadratureRule line = hcs::GaussLegendreUnitInterval(12);
  const double side = 1.0; // the unit-volume cube: D(phi_I) = I
  double sum = 0.0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      for (int k = 0; k < 12; ++k)
      {
        const double xi[3] = { line.Points[i], line.Points[j], line.Points[k] };
        const Eigen::Matrix3d S = DF(xi) / side;
        const double eta = S.squaredNorm() / (3.0 * std::cbrt(S.determinant() * S.determinant()));
        sum += line.Weights[i] * line.Weights[j] * line.Weights[k] * eta * eta;
      }
  return std::sqrt(sum);
}

TEST(LagrangeCells, QualityFilterMeasuresLagrangeCellsMixedWithLinearOnes)
{
  // An affine hexahedron (a sheared box) as linear cell, as straight Lagrange cells of orders
  // 2 and 4, the same box with a curved top (order 2), and that box with its top pushed through
  // the bottom at one mid-edge node (folded between the corners).
  auto affine = [](const double* xi)
  {
    return std::array<double, 3>{
      2.0 * xi[0] + 0.3 * xi[1], 1.0 * xi[1] + 0.2 * xi[2], 0.7 * xi[2]
    };
  };
  auto curved = [&](const double* xi)
  {
    std::array<double, 3> x = affine(xi);
    x[2] += 0.3 * xi[2] * xi[0] * (1.0 - xi[0]);
    return x;
  };
  // Its Jacobian: the affine part plus d/dxi of 0.3 t r (1 - r) in z.
  auto curvedJacobian = [](const double* xi)
  {
    Eigen::Matrix3d J;
    J << 2.0, 0.3, 0.0, 0.0, 1.0, 0.2, 0.3 * xi[2] * (1.0 - 2.0 * xi[0]), 0.0,
      0.7 + 0.3 * xi[0] * (1.0 - xi[0]);
    return J;
  };
  std::vector<Cell> cells;
  cells.push_back({ VTK_HEXAHEDRON, LagrangeNodes(ElementType::Hexahedron, 1, affine) });
  cells.push_back({ VTK_LAGRANGE_HEXAHEDRON, LagrangeNodes(ElementType::Hexahedron, 2, affine) });
  cells.push_back({ VTK_LAGRANGE_HEXAHEDRON, LagrangeNodes(ElementType::Hexahedron, 4, affine) });
  cells.push_back({ VTK_LAGRANGE_HEXAHEDRON, LagrangeNodes(ElementType::Hexahedron, 2, curved) });
  std::vector<double> folded = LagrangeNodes(ElementType::Hexahedron, 2, affine);
  folded[3 * 12 + 2] = -1.0; // node 12: inside the top edge 4-5 (VTK order), pushed below
  cells.push_back({ VTK_LAGRANGE_HEXAHEDRON, folded });
  // A 7-node "Lagrange triangle" (VTK's quadratic + centre): no complete element.
  cells.push_back({ VTK_LAGRANGE_TRIANGLE,
    { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.5, 0, 0, 0.5, 0.5, 0, 0, 0.5, 0, 0.3, 0.3, 0 } });
  auto grid = MakeGrid(cells);

  vtkNew<vtkMeshDistortionQuality> filter;
  vtkNew<WarningCounter> warnings;
  filter->AddObserver(vtkCommand::WarningEvent, warnings);
  filter->SetInputData(grid);
  filter->SetCellDimension(3);
  filter->Update();
  vtkUnstructuredGrid* out = filter->GetOutput();
  const double linear = CellValue(out, "Quality", 0);
  ASSERT_TRUE(linear > 0.0 && linear < 1.0);
  EXPECT_NEAR(CellValue(out, "Quality", 1), linear, 1e-12);
  EXPECT_NEAR(CellValue(out, "Quality", 2), linear, 1e-12);
  EXPECT_NEAR(
    CellValue(out, "MinimumScaledJacobian", 1), CellValue(out, "MinimumScaledJacobian", 0), 1e-12);
  // Curved: valid, and its distortion the integral of eta^2 over the element, here computed
  // independently from the closed-form map with a 12^3-point Gauss rule (the filter's 27-point
  // rule integrates the rational integrand only approximately).
  EXPECT_EQ(CellValue(out, "Inverted", 3), 0.0);
  EXPECT_NEAR(CellValue(out, "Distortion", 3), ReferenceDistortion(curvedJacobian), 2e-3);
  EXPECT_EQ(CellValue(out, "Inverted", 4), 1.0);
  EXPECT_EQ(CellValue(out, "Quality", 4), 0.0);
  // The 2D cell is not of the measured dimension: NaN, no warning.
  EXPECT_TRUE(std::isnan(CellValue(out, "Quality", 5)));
  EXPECT_EQ(warnings->Warnings, 0) << warnings->Last;

  // Measured without a dimension filter, the incomplete triangle is reported by name.
  vtkNew<vtkMeshDistortionQuality> all;
  vtkNew<WarningCounter> allWarnings;
  all->AddObserver(vtkCommand::WarningEvent, allWarnings);
  all->SetInputData(grid);
  all->Update();
  EXPECT_EQ(allWarnings->Warnings, 1);
  EXPECT_NE(allWarnings->Last.find("LagrangeTriangle"), std::string::npos) << allWarnings->Last;
  EXPECT_TRUE(std::isnan(CellValue(all->GetOutput(), "Quality", 5)));
}

TEST(LagrangeCells, AnisotropicOrdersAreUnsupported)
{
  // Two 9-point Lagrange quadrilaterals; VTK's HigherOrderDegrees cell array says the first is
  // of order (2, 2), the second of orders (2, 1) per direction, which the core does not support.
  std::vector<Cell> cells;
  const std::vector<double> quad = LagrangeNodes(ElementType::Quadrilateral,
    2,
    [](const double* xi) {
      return std::array<double, 3>{ xi[0], xi[1], 0.0 };
    });
  cells.push_back({ VTK_LAGRANGE_QUADRILATERAL, quad });
  cells.push_back({ VTK_LAGRANGE_QUADRILATERAL, quad });
  auto grid = MakeGrid(cells);
  vtkNew<vtkIntArray> degrees;
  degrees->SetName("HigherOrderDegrees");
  degrees->SetNumberOfComponents(3);
  const int isotropic[3] = { 2, 2, 0 };
  const int anisotropic[3] = { 2, 1, 0 };
  degrees->InsertNextTypedTuple(isotropic);
  degrees->InsertNextTypedTuple(anisotropic);
  grid->GetCellData()->AddArray(degrees);
  const hcs::GridCells extracted = hcs::ExtractCells(grid, 2);
  ASSERT_EQ(extracted.Types.size(), 1u);
  EXPECT_EQ(extracted.CellIds.front(), 0);
  EXPECT_EQ(extracted.Unsupported.count(VTK_LAGRANGE_QUADRILATERAL), 1u);
}

} // namespace
