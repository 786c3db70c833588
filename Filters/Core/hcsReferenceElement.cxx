#include "hcsReferenceElement.h"

#include "hcsLagrangeBasis.h"
#include "hcsQuadrature.h"

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

namespace hcs
{

namespace
{

// VTK parametric coordinates of the nodes (vtkTriangle, vtkQuad, vtkTetra, vtkHexahedron,
// vtkWedge, vtkPyramid). The pyramid apex is listed at (1/2, 1/2, 1) as VTK does; its shape
// function (N4 = t) does not depend on r and s.
std::vector<double> MasterNodeCoordinates(ElementType type)
{
  switch (type)
  {
    case ElementType::Triangle:
      return { 0, 0, 1, 0, 0, 1 };
    case ElementType::Quadrilateral:
      return { 0, 0, 1, 0, 1, 1, 0, 1 };
    case ElementType::Tetrahedron:
      return { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    case ElementType::Hexahedron:
      return { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 };
    case ElementType::Wedge:
      return { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1 };
    case ElementType::Pyramid:
      return { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1 };
  }
  return {};
}

// The regular element of each type in VTK node order, before scaling to unit measure.
std::vector<double> RawIdealNodes(ElementType type)
{
  const double s3 = std::sqrt(3.0);
  switch (type)
  {
    case ElementType::Triangle:
      return { 0, 0, 1, 0, 0.5, 0.5 * s3 };
    case ElementType::Quadrilateral:
      return { 0, 0, 1, 0, 1, 1, 0, 1 };
    case ElementType::Tetrahedron:
      // (0, 1, 2) counter-clockwise seen from node 3, as VTK requires.
      return { 0, 0, 0, 1, 0, 0, 0.5, 0.5 * s3, 0, 0.5, s3 / 6.0, std::sqrt(2.0 / 3.0) };
    case ElementType::Hexahedron:
      return { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 };
    case ElementType::Wedge:
      // VTK's wedge as vtkWedge's parametric coordinates, gmsh's prism and Verdict's positive
      // volume have it: the right-hand normal of (0, 1, 2) points TOWARDS (3, 4, 5). (vtkWedge's
      // class comment says "away"; its parametric coordinates and Verdict disagree with it, and
      // every gmsh prism would read as inverted.) All nine edges have length 1.
      return { 0, 0, 0, 1, 0, 0, 0.5, 0.5 * s3, 0, 0, 0, 1, 1, 0, 1, 0.5, 0.5 * s3, 1 };
    case ElementType::Pyramid:
      // VTK's pyramid: the normal of the base (0, 1, 2, 3) points towards the apex. All eight
      // edges have length 1: apex height 1/sqrt(2) above the base centre.
      return { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, std::sqrt(0.5) };
  }
  return {};
}

// Edges leaving each node (before the orientation fix-up). A pyramid apex gets four frames.
std::vector<std::array<int, 4>> CornerTopology(ElementType type)
{
  switch (type)
  {
    case ElementType::Triangle:
      return { { 0, 1, 2, -1 }, { 1, 2, 0, -1 }, { 2, 0, 1, -1 } };
    case ElementType::Quadrilateral:
      return { { 0, 1, 3, -1 }, { 1, 2, 0, -1 }, { 2, 3, 1, -1 }, { 3, 0, 2, -1 } };
    case ElementType::Tetrahedron:
      return { { 0, 1, 2, 3 }, { 1, 2, 0, 3 }, { 2, 0, 1, 3 }, { 3, 0, 2, 1 } };
    case ElementType::Hexahedron:
      return { { 0, 1, 3, 4 },
        { 1, 2, 0, 5 },
        { 2, 3, 1, 6 },
        { 3, 0, 2, 7 },
        { 4, 7, 5, 0 },
        { 5, 4, 6, 1 },
        { 6, 5, 7, 2 },
        { 7, 6, 4, 3 } };
    case ElementType::Wedge:
      return { { 0, 1, 2, 3 },
        { 1, 2, 0, 4 },
        { 2, 0, 1, 5 },
        { 3, 5, 4, 0 },
        { 4, 3, 5, 1 },
        { 5, 4, 3, 2 } };
    case ElementType::Pyramid:
      return { { 0, 1, 3, 4 },
        { 1, 2, 0, 4 },
        { 2, 3, 1, 4 },
        { 3, 0, 2, 4 },
        { 4, 0, 1, 2 },
        { 4, 1, 2, 3 },
        { 4, 2, 3, 0 },
        { 4, 3, 0, 1 } };
  }
  return {};
}

// The straight-sided ideal of a Lagrange element: the linear ideal element's map (affine for
// every family but the pyramid) evaluated at the master nodes.
std::vector<double> StraightIdealNodes(ElementType type, const std::vector<double>& masterNodes)
{
  const ReferenceElement& linear = ReferenceElement::Get(type);
  const int dim = linear.Dimension();
  const int corners = linear.NumberOfNodes();
  std::vector<double> ideal;
  std::vector<double> N(static_cast<std::size_t>(corners));
  for (std::size_t n = 0; n < masterNodes.size() / static_cast<std::size_t>(dim); ++n)
  {
    linear.EvaluateShapeFunctions(
      &masterNodes[n * static_cast<std::size_t>(dim)], N.data(), nullptr);
    for (int c = 0; c < dim; ++c)
    {
      double y = 0.0;
      for (int i = 0; i < corners; ++i)
      {
        y += N[static_cast<std::size_t>(i)] * linear.IdealNodes()[i * dim + c];
      }
      ideal.push_back(y);
    }
  }
  return ideal;
}

} // namespace

ReferenceElement::~ReferenceElement() = default;
ReferenceElement::ReferenceElement(ReferenceElement&&) noexcept = default;

void ReferenceElement::EvaluateShapeFunctions(const double* xi, double* N, double* dN) const
{
  if (Basis_)
  {
    Basis_->Evaluate(xi, N, dN);
    return;
  }
  const double r = xi[0];
  const double s = xi[1];
  const double t = Dimension_ == 3 ? xi[2] : 0.0;
  // Shape functions and gradients written out per type (VTK's interpolation functions).
  double n[8] = {};
  double d[8][3] = {};
  switch (Type_)
  {
    case ElementType::Triangle:
      n[0] = 1 - r - s;
      n[1] = r;
      n[2] = s;
      d[0][0] = -1, d[0][1] = -1;
      d[1][0] = 1;
      d[2][1] = 1;
      break;
    case ElementType::Quadrilateral:
    case ElementType::Hexahedron:
    {
      // Tensor-product linear basis: node with master coordinates (a, b, c) in {0, 1}^dim.
      const double* m = MasterNodes_.data();
      for (int i = 0; i < NumberOfNodes_; ++i)
      {
        double f[3], g[3];
        for (int k = 0; k < Dimension_; ++k)
        {
          const double x = xi[k];
          const bool one = m[i * Dimension_ + k] > 0.5;
          f[k] = one ? x : 1 - x;
          g[k] = one ? 1 : -1;
        }
        if (Dimension_ == 2)
        {
          n[i] = f[0] * f[1];
          d[i][0] = g[0] * f[1];
          d[i][1] = f[0] * g[1];
        }
        else
        {
          n[i] = f[0] * f[1] * f[2];
          d[i][0] = g[0] * f[1] * f[2];
          d[i][1] = f[0] * g[1] * f[2];
          d[i][2] = f[0] * f[1] * g[2];
        }
      }
      break;
    }
    case ElementType::Tetrahedron:
      n[0] = 1 - r - s - t;
      n[1] = r;
      n[2] = s;
      n[3] = t;
      d[0][0] = d[0][1] = d[0][2] = -1;
      d[1][0] = 1;
      d[2][1] = 1;
      d[3][2] = 1;
      break;
    case ElementType::Wedge:
    {
      const double l[3] = { 1 - r - s, r, s };
      const double dl[3][2] = { { -1, -1 }, { 1, 0 }, { 0, 1 } };
      for (int i = 0; i < 3; ++i)
      {
        n[i] = l[i] * (1 - t);
        n[i + 3] = l[i] * t;
        d[i][0] = dl[i][0] * (1 - t);
        d[i][1] = dl[i][1] * (1 - t);
        d[i][2] = -l[i];
        d[i + 3][0] = dl[i][0] * t;
        d[i + 3][1] = dl[i][1] * t;
        d[i + 3][2] = l[i];
      }
      break;
    }
    case ElementType::Pyramid:
    {
      // VTK's pyramid: bilinear base times (1 - t), apex t (a hexahedron collapsed at t = 1).
      const double f[4] = { (1 - r) * (1 - s), r * (1 - s), r * s, (1 - r) * s };
      const double fr[4] = { -(1 - s), 1 - s, s, -s };
      const double fs[4] = { -(1 - r), -r, r, 1 - r };
      for (int i = 0; i < 4; ++i)
      {
        n[i] = f[i] * (1 - t);
        d[i][0] = fr[i] * (1 - t);
        d[i][1] = fs[i] * (1 - t);
        d[i][2] = -f[i];
      }
      n[4] = t;
      d[4][2] = 1;
      break;
    }
  }
  for (int i = 0; i < NumberOfNodes_; ++i)
  {
    if (N)
    {
      N[i] = n[i];
    }
    if (dN)
    {
      for (int k = 0; k < Dimension_; ++k)
      {
        dN[i * Dimension_ + k] = d[i][k];
      }
    }
  }
}

namespace
{
// The rule of ReferenceElement(type, order); empty when the family has no such order (the
// constructor then says so).
QuadratureRule StandardRule(ElementType type, int order)
{
  if (LagrangeNodeCount(type, order) == 0)
  {
    return {};
  }
  return order == 1 ? DefaultQuadrature(type) : LagrangeQuadrature(type, order);
}
} // namespace

ReferenceElement::ReferenceElement(ElementType type, int order)
  : ReferenceElement(type, order, StandardRule(type, order))
{
}

ReferenceElement::ReferenceElement(ElementType type, int order, const QuadratureRule& rule)
  : Type_(type)
  , Order_(order)
  , Dimension_(ElementDimension(type))
  , NumberOfNodes_(LagrangeNodeCount(type, order))
{
  if (NumberOfNodes_ == 0)
  {
    throw std::invalid_argument("ReferenceElement: no " + std::string(ElementTypeName(type)) +
                                " of order " + std::to_string(order));
  }
  const int dim = Dimension_;
  const int nodes = NumberOfNodes_;
  if (order == 1)
  {
    MasterNodes_ = MasterNodeCoordinates(type);
  }
  else
  {
    Basis_ = std::make_unique<LagrangeBasis>(type, order);
    MasterNodes_.resize(static_cast<std::size_t>(nodes * dim));
    for (int n = 0; n < nodes; ++n)
    {
      Basis_->MasterNode(n, &MasterNodes_[static_cast<std::size_t>(n * dim)]);
    }
  }
  NumberOfQuadraturePoints_ = rule.NumberOfPoints();
  QuadraturePoints_ = rule.Points;

  using Matrix = Eigen::MatrixXd;
  std::vector<double> dN(nodes * dim);
  // D(phi_I)(xi) = sum_i y_i (grad_xi N_i)^T for ideal node coordinates Y.
  auto idealJacobian = [&](const std::vector<double>& Y, const double* xi)
  {
    EvaluateShapeFunctions(xi, nullptr, dN.data());
    Matrix J = Matrix::Zero(dim, dim);
    for (int i = 0; i < nodes; ++i)
    {
      for (int r = 0; r < dim; ++r)
      {
        for (int c = 0; c < dim; ++c)
        {
          J(r, c) += Y[i * dim + r] * dN[i * dim + c];
        }
      }
    }
    return J;
  };

  // Scale the regular element to unit measure (the rules integrate |det D(phi_I)| exactly).
  std::vector<double> ideal =
    order == 1 ? RawIdealNodes(type) : StraightIdealNodes(type, MasterNodes_);
  double measure = 0.0;
  for (int q = 0; q < NumberOfQuadraturePoints_; ++q)
  {
    measure +=
      rule.Weights[q] * std::abs(idealJacobian(ideal, &rule.Points[q * dim]).determinant());
  }
  const double scale = std::pow(measure, -1.0 / dim);
  for (double& y : ideal)
  {
    y *= scale;
  }
  IdealNodes_ = ideal;

  double weightSum = 0.0;
  for (int q = 0; q < NumberOfQuadraturePoints_; ++q)
  {
    const double* xi = &rule.Points[q * dim];
    const Matrix J = idealJacobian(ideal, xi); // also leaves grad_xi N in dN
    const Matrix Jinv = J.inverse();
    Weights_.push_back(rule.Weights[q] * std::abs(J.determinant()));
    weightSum += Weights_.back();
    for (int i = 0; i < nodes; ++i)
    {
      for (int c = 0; c < dim; ++c)
      {
        MasterGradients_.push_back(dN[i * dim + c]);
      }
      // b_i = D(phi_I)^-T grad_xi N_i
      for (int c = 0; c < dim; ++c)
      {
        double b = 0.0;
        for (int k = 0; k < dim; ++k)
        {
          b += Jinv(k, c) * dN[i * dim + k];
        }
        IdealGradients_.push_back(b);
      }
    }
    for (int r = 0; r < dim; ++r)
    {
      for (int c = 0; c < dim; ++c)
      {
        IdealInverseJacobians_.push_back(Jinv(r, c));
      }
    }
  }
  // Normalise so the discrete ideal measure is exactly 1 (it is 1 up to rounding already).
  for (double& w : Weights_)
  {
    w /= weightSum;
  }

  if (order > 1)
  {
    BuildSamples();
    return;
  }
  for (const auto& topology : CornerTopology(type))
  {
    CornerFrame frame;
    frame.Node = topology[0];
    for (int j = 0; j < dim; ++j)
    {
      frame.Neighbors[j] = topology[j + 1];
    }
    auto edges = [&]()
    {
      Matrix E(dim, dim);
      for (int j = 0; j < dim; ++j)
      {
        for (int r = 0; r < dim; ++r)
        {
          E(r, j) = ideal[frame.Neighbors[j] * dim + r] - ideal[frame.Node * dim + r];
        }
      }
      return E;
    };
    Matrix E = edges();
    if (E.determinant() < 0.0)
    {
      std::swap(frame.Neighbors[0], frame.Neighbors[1]);
      E = edges();
    }
    const Matrix Einv = E.inverse();
    for (int r = 0; r < dim; ++r)
    {
      for (int c = 0; c < dim; ++c)
      {
        frame.IdealEdgeInverse[r * dim + c] = Einv(r, c);
      }
    }
    double lengths = 1.0;
    for (int j = 0; j < dim; ++j)
    {
      lengths *= E.col(j).norm();
    }
    frame.IdealScaledJacobian = E.determinant() / lengths;
    CornerFrames_.push_back(frame);
  }
}

void ReferenceElement::BuildSamples()
{
  const int dim = Dimension_;
  const int nodes = NumberOfNodes_;
  NumberOfSamplePoints_ = nodes;
  SampleWeight_ = NodeObjectiveWeight / nodes;
  // D(phi_I) is constant (the straight-sided ideal is affine): take it at the first quadrature
  // point, where IdealInverseJacobians_ holds its inverse.
  Eigen::MatrixXd Jinv(dim, dim);
  for (int r = 0; r < dim; ++r)
  {
    for (int c = 0; c < dim; ++c)
    {
      Jinv(r, c) = IdealInverseJacobians_[static_cast<std::size_t>(r * dim + c)];
    }
  }
  const Eigen::MatrixXd J = Jinv.inverse();
  for (int r = 0; r < dim; ++r)
  {
    for (int c = 0; c < dim; ++c)
    {
      IdealJacobian_.push_back(J(r, c)); // row-major
    }
  }
  // The linear element's corner frames as ideal edge matrices (inverse of IdealEdgeInverse).
  const ReferenceElement& linear = Get(Type_);
  for (int k = 0; k < linear.NumberOfCornerFrames(); ++k)
  {
    const CornerFrame& frame = linear.GetCornerFrame(k);
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
      inverse(frame.IdealEdgeInverse, dim, dim);
    const Eigen::MatrixXd E = inverse.inverse();
    for (int r = 0; r < dim; ++r)
    {
      for (int c = 0; c < dim; ++c)
      {
        SampleFrameEdges_.push_back(E(r, c));
      }
    }
    SampleFrameIdealScaled_.push_back(frame.IdealScaledJacobian);
  }
  std::vector<double> dN(static_cast<std::size_t>(nodes * dim));
  for (int s = 0; s < nodes; ++s)
  {
    EvaluateShapeFunctions(&MasterNodes_[static_cast<std::size_t>(s * dim)], nullptr, dN.data());
    for (int i = 0; i < nodes; ++i)
    {
      for (int c = 0; c < dim; ++c)
      {
        double b = 0.0;
        for (int k = 0; k < dim; ++k)
        {
          b += Jinv(k, c) * dN[static_cast<std::size_t>(i * dim + k)];
        }
        SampleIdealGradients_.push_back(b);
      }
    }
  }
}

const ReferenceElement& ReferenceElement::Get(ElementType type, int order)
{
  if (order == 1)
  {
    return Get(type);
  }
  if (order < 2 || order > MaximumLagrangeOrder || type == ElementType::Pyramid)
  {
    throw std::invalid_argument("ReferenceElement::Get: no " + std::string(ElementTypeName(type)) +
                                " of order " + std::to_string(order));
  }
  // Built on first use: a linear-only run never pays for the high-order tables.
  static std::array<std::array<std::unique_ptr<ReferenceElement>, MaximumLagrangeOrder + 1>,
    NumberOfElementTypes>
    elements;
  static std::array<std::array<std::once_flag, MaximumLagrangeOrder + 1>, NumberOfElementTypes>
    built;
  const auto t = static_cast<std::size_t>(type);
  const auto p = static_cast<std::size_t>(order);
  std::call_once(
    built[t][p], [&]() { elements[t][p] = std::make_unique<ReferenceElement>(type, order); });
  return *elements[t][p];
}

const ReferenceElement& ReferenceElement::Get(ElementType type)
{
  // Built once, on first use, by C++11 thread-safe static initialisation.
  static const std::array<ReferenceElement, NumberOfElementTypes> elements = {
    ReferenceElement(ElementType::Triangle),
    ReferenceElement(ElementType::Quadrilateral),
    ReferenceElement(ElementType::Tetrahedron),
    ReferenceElement(ElementType::Hexahedron),
    ReferenceElement(ElementType::Wedge),
    ReferenceElement(ElementType::Pyramid)
  };
  const int index = static_cast<int>(type);
  if (index < 0 || index >= NumberOfElementTypes)
  {
    throw std::invalid_argument("ReferenceElement::Get: unknown element type");
  }
  return elements[index];
}

} // namespace hcs
