#include "hcsPartitionedGrid.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataSetAttributes.h>
#include <vtkFieldData.h>
#include <vtkGenerateGlobalIds.h>
#include <vtkGhostCellsGenerator.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkMultiProcessController.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>
#include <unordered_map>

namespace hcs
{

namespace
{

// Integers per node in the ownership handshake: global id, 3 coordinates, dimension, tag, 2
// parameters (doubles as their bits), and the number of cells around it the sender owns.
constexpr std::size_t RecordSize = 9;

std::vector<long long> ReadIds(vtkDataArray* ids, vtkIdType count)
{
  std::vector<long long> values(static_cast<std::size_t>(count));
  for (vtkIdType i = 0; i < count; ++i)
  {
    values[static_cast<std::size_t>(i)] =
      ids ? static_cast<long long>(ids->GetComponent(i, 0)) : static_cast<long long>(i);
  }
  return values;
}

long long Bits(double x)
{
  long long bits = 0;
  std::memcpy(&bits, &x, sizeof(double));
  return bits;
}

// The canonical cell key: the ids of a cell's first (up to) 8 nodes, sorted and in cell order,
// with its node count and type. A linear cell has at most 8 nodes; a Lagrange cell lists its
// corners first (VTK's order), and its corners already determine it: the key needs no more,
// and keeping it a fixed-size value keeps the sort free of allocations.
struct CellKey
{
  static constexpr int Capacity = 8;
  std::array<long long, Capacity> Sorted{};
  std::array<long long, Capacity> Ordered{};
  int Nodes = 0; ///< all nodes of the cell
  int Count = 0; ///< the nodes in the key: min(Nodes, Capacity)
  int Type = 0;

  CellKey(const SmoothingMesh& mesh, const std::vector<long long>& ids, long long c)
  {
    const auto begin = mesh.CellOffsets[static_cast<std::size_t>(c)];
    Nodes = static_cast<int>(mesh.CellOffsets[static_cast<std::size_t>(c) + 1] - begin);
    Count = std::min(Nodes, Capacity);
    for (int a = 0; a < Count; ++a)
    {
      Ordered[static_cast<std::size_t>(a)] =
        ids[static_cast<std::size_t>(mesh.CellConnectivity[static_cast<std::size_t>(begin + a)])];
    }
    Sorted = Ordered;
    std::sort(Sorted.begin(), Sorted.begin() + Count);
    Type = static_cast<int>(mesh.CellTypes[static_cast<std::size_t>(c)]);
  }
  bool SameNodes(const CellKey& other) const
  {
    return Nodes == other.Nodes &&
           std::equal(Sorted.begin(), Sorted.begin() + Count, other.Sorted.begin());
  }
  bool operator<(const CellKey& other) const
  {
    // Sorted ids first (a cell is its node set), then the node order, then the type.
    const int common = std::min(Count, other.Count);
    for (int a = 0; a < common; ++a)
    {
      if (Sorted[static_cast<std::size_t>(a)] != other.Sorted[static_cast<std::size_t>(a)])
      {
        return Sorted[static_cast<std::size_t>(a)] < other.Sorted[static_cast<std::size_t>(a)];
      }
    }
    if (Nodes != other.Nodes)
    {
      return Nodes < other.Nodes;
    }
    for (int a = 0; a < Count; ++a)
    {
      if (Ordered[static_cast<std::size_t>(a)] != other.Ordered[static_cast<std::size_t>(a)])
      {
        return Ordered[static_cast<std::size_t>(a)] < other.Ordered[static_cast<std::size_t>(a)];
      }
    }
    return Type < other.Type;
  }
};

// Puts the mesh cells in the order of their keys; returns the permutation (new -> old).
std::vector<long long> CanonicalCellOrder(const SmoothingMesh& mesh,
  const std::vector<long long>& ids)
{
  const long long cells = mesh.NumberOfCells();
  // Sort by the smallest node id first (cheap), the full key only among equal smallest ids.
  std::vector<long long> smallest(static_cast<std::size_t>(cells));
  for (long long c = 0; c < cells; ++c)
  {
    long long s = std::numeric_limits<long long>::max();
    for (long long k = mesh.CellOffsets[static_cast<std::size_t>(c)];
         k < mesh.CellOffsets[static_cast<std::size_t>(c) + 1];
         ++k)
    {
      s = std::min(
        s, ids[static_cast<std::size_t>(mesh.CellConnectivity[static_cast<std::size_t>(k)])]);
    }
    smallest[static_cast<std::size_t>(c)] = s;
  }
  std::vector<long long> order(static_cast<std::size_t>(cells));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(),
    order.end(),
    [&](long long a, long long b)
    {
      const long long sa = smallest[static_cast<std::size_t>(a)];
      const long long sb = smallest[static_cast<std::size_t>(b)];
      if (sa != sb)
      {
        return sa < sb;
      }
      return CellKey(mesh, ids, a) < CellKey(mesh, ids, b);
    });
  return order;
}

void PermuteCells(SmoothingMesh& mesh,
  std::vector<vtkIdType>& cellIds,
  const std::vector<long long>& order)
{
  std::vector<ElementType> types;
  std::vector<long long> offsets{ 0 };
  std::vector<long long> connectivity;
  std::vector<vtkIdType> ids;
  types.reserve(order.size());
  offsets.reserve(order.size() + 1);
  connectivity.reserve(mesh.CellConnectivity.size());
  ids.reserve(order.size());
  for (const long long c : order)
  {
    const auto i = static_cast<std::size_t>(c);
    types.push_back(mesh.CellTypes[i]);
    connectivity.insert(connectivity.end(),
      mesh.CellConnectivity.begin() + mesh.CellOffsets[i],
      mesh.CellConnectivity.begin() + mesh.CellOffsets[i + 1]);
    offsets.push_back(static_cast<long long>(connectivity.size()));
    ids.push_back(cellIds[i]);
  }
  mesh.CellTypes = std::move(types);
  mesh.CellOffsets = std::move(offsets);
  mesh.CellConnectivity = std::move(connectivity);
  cellIds = std::move(ids);
}

// One point per global id: a rank holding two pieces of a .pvtu (or a serial process reading
// one) has the points of their interface twice, with the same id. They are one node; left
// apart, the mesh would be cracked along them. Returns the input itself when no id repeats.
// `merged` receives the merged point of every input point.
vtkSmartPointer<vtkUnstructuredGrid> MergePointsById(vtkUnstructuredGrid* input,
  const std::vector<long long>& ids,
  std::vector<vtkIdType>& merged,
  std::string& error)
{
  std::unordered_map<long long, vtkIdType> first;
  first.reserve(ids.size());
  merged.resize(ids.size());
  std::vector<vtkIdType> representative;
  for (std::size_t p = 0; p < ids.size(); ++p)
  {
    const auto inserted = first.emplace(ids[p], static_cast<vtkIdType>(representative.size()));
    if (inserted.second)
    {
      representative.push_back(static_cast<vtkIdType>(p));
    }
    merged[p] = inserted.first->second;
  }
  if (representative.size() == ids.size())
  {
    return input;
  }
  for (std::size_t p = 0; p < ids.size(); ++p)
  {
    double x[3];
    double y[3];
    input->GetPoint(static_cast<vtkIdType>(p), x);
    input->GetPoint(representative[static_cast<std::size_t>(merged[p])], y);
    if (x[0] != y[0] || x[1] != y[1] || x[2] != y[2])
    {
      error = "two points of this rank's piece have the global id " + std::to_string(ids[p]) +
              " but different positions";
      return nullptr;
    }
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataType(input->GetPoints()->GetDataType());
  points->SetNumberOfPoints(static_cast<vtkIdType>(representative.size()));
  grid->GetPointData()->CopyAllocate(input->GetPointData(), points->GetNumberOfPoints());
  for (std::size_t u = 0; u < representative.size(); ++u)
  {
    points->SetPoint(static_cast<vtkIdType>(u), input->GetPoint(representative[u]));
    grid->GetPointData()->CopyData(
      input->GetPointData(), representative[u], static_cast<vtkIdType>(u));
  }
  grid->SetPoints(points);
  // The ids themselves (a copy of the attribute need not keep its role).
  vtkNew<vtkIdTypeArray> mergedIds;
  mergedIds->SetName(input->GetPointData()->GetGlobalIds()
                       ? input->GetPointData()->GetGlobalIds()->GetName()
                       : "GlobalPointIds");
  mergedIds->SetNumberOfTuples(points->GetNumberOfPoints());
  for (std::size_t u = 0; u < representative.size(); ++u)
  {
    mergedIds->SetValue(
      static_cast<vtkIdType>(u), ids[static_cast<std::size_t>(representative[u])]);
  }
  grid->GetPointData()->SetGlobalIds(mergedIds);
  grid->Allocate(input->GetNumberOfCells());
  vtkNew<vtkIdList> cellPoints;
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    input->GetCellPoints(c, cellPoints);
    for (vtkIdType k = 0; k < cellPoints->GetNumberOfIds(); ++k)
    {
      cellPoints->SetId(k, merged[static_cast<std::size_t>(cellPoints->GetId(k))]);
    }
    grid->InsertNextCell(input->GetCellType(c), cellPoints);
  }
  grid->GetCellData()->ShallowCopy(input->GetCellData());
  grid->GetFieldData()->ShallowCopy(input->GetFieldData());
  return grid;
}

} // namespace

PartitionedGrid::PartitionedGrid(vtkMultiProcessController* controller)
  : Communicator_(new ControllerCommunicator(controller))
  , Controller_(controller)
  , Distributed_(Communicator_->NumberOfPieces() > 1)
{
}

PartitionedGrid::~PartitionedGrid() = default;

bool PartitionedGrid::AllRanks(bool ok, std::string& error)
{
  if (!Distributed_)
  {
    return ok;
  }
  double first = ok ? Communicator_->NumberOfPieces() : Communicator_->Piece();
  Communicator_->Minimum(&first, 1);
  if (static_cast<int>(first) < Communicator_->NumberOfPieces())
  {
    if (ok)
    {
      error = "rank " + std::to_string(static_cast<int>(first)) +
              " failed (its own message tells why); every rank stops";
    }
    return false;
  }
  return true;
}

long long PartitionedGrid::Sum(long long value)
{
  std::int64_t v = value;
  Communicator_->SumIntegers(&v, 1);
  return v;
}

int PartitionedGrid::Maximum(int value)
{
  double v = value;
  Communicator_->Maximum(&v, 1);
  return static_cast<int>(v);
}

bool PartitionedGrid::EnsureGlobalIds(vtkUnstructuredGrid* input,
  vtkSmartPointer<vtkUnstructuredGrid>& withIds,
  std::string& error)
{
  // An empty piece lacks every array, the ids too: it does not count.
  const bool has =
    input->GetPointData()->GetGlobalIds() != nullptr || input->GetNumberOfPoints() == 0;
  withIds = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (Sum(has ? 0 : 1) == 0)
  {
    withIds->ShallowCopy(input);
    return true;
  }
  // Some rank has no point ids: number the points of all ranks together (coincident points of
  // different ranks get one id). The result is crack-free but numbers the points unlike a
  // serial run, so it is not bit-identical to one.
  vtkNew<vtkGenerateGlobalIds> generate;
  generate->SetController(Controller_);
  generate->SetInputData(input);
  generate->Update();
  auto* output = vtkUnstructuredGrid::SafeDownCast(generate->GetOutputDataObject(0));
  if (!output || (output->GetNumberOfPoints() > 0 && !output->GetPointData()->GetGlobalIds()))
  {
    error = "the input has no point global ids and vtkGenerateGlobalIds could not make them";
    return false;
  }
  withIds->ShallowCopy(output);
  // Its ghost-point flags are not ghost cells: the ghost generator decides ownership anew.
  withIds->GetPointData()->RemoveArray(vtkDataSetAttributes::GhostArrayName());
  return true;
}

bool PartitionedGrid::Prepare(vtkUnstructuredGrid* input, std::string& error)
{
  if (!Distributed_)
  {
    InputIds_ = ReadIds(input->GetPointData()->GetGlobalIds(), input->GetNumberOfPoints());
    std::vector<vtkIdType> merged;
    Working_ = MergePointsById(input, InputIds_, merged, error);
    if (!Working_)
    {
      return false;
    }
    PointIds_ = ReadIds(Working_->GetPointData()->GetGlobalIds(), Working_->GetNumberOfPoints());
    PointOwner_.assign(PointIds_.size(), 0);
    CellOwned_.assign(static_cast<std::size_t>(Working_->GetNumberOfCells()), 1);
    return true;
  }
  vtkSmartPointer<vtkUnstructuredGrid> withIds;
  if (!AllRanks(EnsureGlobalIds(input, withIds, error), error))
  {
    return false;
  }
  InputIds_ = ReadIds(withIds->GetPointData()->GetGlobalIds(), withIds->GetNumberOfPoints());
  std::vector<vtkIdType> merged;
  withIds = MergePointsById(withIds, InputIds_, merged, error);
  if (!AllRanks(withIds != nullptr, error))
  {
    return false;
  }
  vtkNew<vtkGhostCellsGenerator> ghosts;
  ghosts->SetController(Controller_);
  ghosts->SetNumberOfGhostLayers(1);
  ghosts->BuildIfRequiredOff();
  ghosts->SetInputData(withIds);
  ghosts->Update();
  withIds = nullptr;
  auto* ghosted = vtkUnstructuredGrid::SafeDownCast(ghosts->GetOutputDataObject(0));
  if (!ghosted || (ghosted->GetNumberOfPoints() > 0 && !ghosted->GetPointData()->GetGlobalIds()))
  {
    error = "vtkGhostCellsGenerator did not give the ghost layer with its point ids";
    return AllRanks(false, error);
  }
  // The ghost cells of two neighbours may bring the same point twice: one node.
  const std::vector<long long> ghostedIds =
    ReadIds(ghosted->GetPointData()->GetGlobalIds(), ghosted->GetNumberOfPoints());
  Working_ = MergePointsById(ghosted, ghostedIds, merged, error);
  if (!AllRanks(Working_ != nullptr, error))
  {
    return false;
  }
  PointIds_ = ReadIds(Working_->GetPointData()->GetGlobalIds(), Working_->GetNumberOfPoints());
  // A node is this rank's when the generator left its copy here unmarked.
  std::vector<unsigned char> owned(PointIds_.size(), 0);
  vtkUnsignedCharArray* pointGhosts = ghosted->GetPointGhostArray();
  for (std::size_t p = 0; p < ghostedIds.size(); ++p)
  {
    const bool copy = pointGhosts && (pointGhosts->GetValue(static_cast<vtkIdType>(p)) &
                                       vtkDataSetAttributes::DUPLICATEPOINT);
    owned[static_cast<std::size_t>(merged[p])] |= copy ? 0 : 1;
  }
  vtkUnsignedCharArray* cellGhosts = Working_->GetCellGhostArray();
  CellOwned_.assign(static_cast<std::size_t>(Working_->GetNumberOfCells()), 1);
  for (vtkIdType c = 0; cellGhosts && c < Working_->GetNumberOfCells(); ++c)
  {
    CellOwned_[static_cast<std::size_t>(c)] =
      (cellGhosts->GetValue(c) & vtkDataSetAttributes::DUPLICATECELL) ? 0 : 1;
  }
  return AllRanks(FindOwners(owned, error), error);
}

bool PartitionedGrid::FindOwners(const std::vector<unsigned char>& owned, std::string& error)
{
  // A directory of owners, node id modulo the ranks: every rank files its owned nodes, then
  // asks for the owners of its copies. (The generator's own data cannot tell a copy's owner
  // when the node lies on three pieces or more.)
  const int ranks = Communicator_->NumberOfPieces();
  std::vector<int> everyone;
  for (int r = 0; r < ranks; ++r)
  {
    everyone.push_back(r);
  }
  auto directory = [ranks](long long id)
  { return static_cast<std::size_t>((id % ranks + ranks) % ranks); };
  std::vector<std::vector<long long>> filed(static_cast<std::size_t>(ranks));
  std::vector<std::vector<long long>> asked(static_cast<std::size_t>(ranks));
  for (std::size_t n = 0; n < PointIds_.size(); ++n)
  {
    (owned[n] ? filed : asked)[directory(PointIds_[n])].push_back(PointIds_[n]);
  }
  const std::vector<std::vector<long long>> filings =
    Communicator_->ExchangeIntegers(everyone, filed);
  std::unordered_map<long long, int> owner;
  for (int r = 0; r < ranks; ++r)
  {
    for (const long long id : filings[static_cast<std::size_t>(r)])
    {
      if (!owner.emplace(id, r).second)
      {
        error = "node " + std::to_string(id) +
                " is owned by two ranks: the pieces overlap (was the whole mesh given to every "
                "rank, or a cell to two ranks without marking it as a ghost cell?)";
        return false;
      }
    }
  }
  const std::vector<std::vector<long long>> questions =
    Communicator_->ExchangeIntegers(everyone, asked);
  std::vector<std::vector<long long>> answers(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r)
  {
    for (const long long id : questions[static_cast<std::size_t>(r)])
    {
      const auto it = owner.find(id);
      answers[static_cast<std::size_t>(r)].push_back(it == owner.end() ? -1 : it->second);
    }
  }
  const std::vector<std::vector<long long>> replies =
    Communicator_->ExchangeIntegers(everyone, answers);
  // The replies come in the order of the questions.
  std::vector<std::size_t> next(static_cast<std::size_t>(ranks), 0);
  PointOwner_.assign(PointIds_.size(), Rank());
  for (std::size_t n = 0; n < PointIds_.size(); ++n)
  {
    if (owned[n])
    {
      continue;
    }
    const std::size_t d = directory(PointIds_[n]);
    const long long answer = replies[d][next[d]++];
    if (answer < 0)
    {
      error = "no rank owns node " + std::to_string(PointIds_[n]);
      return false;
    }
    PointOwner_[n] = static_cast<int>(answer);
  }
  return true;
}

bool PartitionedGrid::MakePiece(SmoothingMesh& mesh,
  std::vector<vtkIdType>& cellIds,
  MeshPiece& piece,
  std::string& error)
{
  PermuteCells(mesh, cellIds, CanonicalCellOrder(mesh, PointIds_));
  piece.Communicator = Communicator_.get();
  piece.NodeGlobalIds = PointIds_;
  piece.NodeOwned.resize(PointIds_.size());
  for (std::size_t n = 0; n < PointIds_.size(); ++n)
  {
    piece.NodeOwned[n] = PointOwner_[n] == Rank() ? 1 : 0;
  }
  piece.CellOwned.resize(cellIds.size());
  for (std::size_t c = 0; c < cellIds.size(); ++c)
  {
    piece.CellOwned[c] = CellOwned_[static_cast<std::size_t>(cellIds[c])];
  }
  piece.Links.clear();
  if (!Distributed_)
  {
    return true;
  }
  // Two cells on the same nodes: a cell owned by two ranks (a partition with duplicates).
  for (long long c = 1; c < mesh.NumberOfCells(); ++c)
  {
    if (CellKey(mesh, PointIds_, c).SameNodes(CellKey(mesh, PointIds_, c - 1)))
    {
      error = "two cells of this rank's piece have the same nodes: the partition holds a cell "
              "twice (mark duplicated cells as ghost cells, vtkGhostType DUPLICATECELL)";
      return AllRanks(false, error);
    }
  }
  return AllRanks(LinkPieces(mesh, piece, error), error);
}

bool PartitionedGrid::LinkPieces(const SmoothingMesh& mesh, MeshPiece& piece, std::string& error)
{
  const int rank = Rank();
  const int ranks = Communicator_->NumberOfPieces();
  const auto nodes = static_cast<std::size_t>(mesh.NumberOfNodes());
  // Cells around each node, all and owned.
  std::vector<long long> valence(nodes, 0);
  std::vector<long long> ownedValence(nodes, 0);
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    for (long long k = mesh.CellOffsets[static_cast<std::size_t>(c)];
         k < mesh.CellOffsets[static_cast<std::size_t>(c) + 1];
         ++k)
    {
      const auto n = static_cast<std::size_t>(mesh.CellConnectivity[static_cast<std::size_t>(k)]);
      ++valence[n];
      ownedValence[n] += piece.CellOwned[static_cast<std::size_t>(c)];
    }
  }
  // The copies, by owner, in ascending global id.
  std::vector<std::vector<long long>> copies(static_cast<std::size_t>(ranks));
  for (std::size_t n = 0; n < nodes; ++n)
  {
    const int owner = PointOwner_[n];
    if (owner < 0 || owner >= ranks)
    {
      error = "node " + std::to_string(PointIds_[n]) + " has no valid owner rank";
      return false;
    }
    if (owner != rank)
    {
      copies[static_cast<std::size_t>(owner)].push_back(static_cast<long long>(n));
    }
  }
  std::vector<long long> counts(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r)
  {
    std::vector<long long>& list = copies[static_cast<std::size_t>(r)];
    std::sort(list.begin(),
      list.end(),
      [this](long long a, long long b)
      { return PointIds_[static_cast<std::size_t>(a)] < PointIds_[static_cast<std::size_t>(b)]; });
    counts[static_cast<std::size_t>(r)] = static_cast<long long>(list.size());
  }
  // Who asks whom: counts[s * ranks + r] copies of rank r's nodes on rank s.
  const std::vector<long long> all = Communicator_->AllGather(counts.data(), ranks);
  std::vector<int> neighbours;
  std::vector<std::vector<long long>> requests;
  for (int r = 0; r < ranks; ++r)
  {
    if (r == rank ||
        (counts[static_cast<std::size_t>(r)] == 0 &&
          all[static_cast<std::size_t>(r) * ranks + static_cast<std::size_t>(rank)] == 0))
    {
      continue;
    }
    neighbours.push_back(r);
    requests.emplace_back();
    for (const long long n : copies[static_cast<std::size_t>(r)])
    {
      const auto i = static_cast<std::size_t>(n);
      const long long record[RecordSize] = { PointIds_[i],
        Bits(mesh.Points[3 * i]),
        Bits(mesh.Points[3 * i + 1]),
        Bits(mesh.Points[3 * i + 2]),
        mesh.NodeDimension[i],
        mesh.NodeTag[i],
        Bits(mesh.NodeParameters[2 * i]),
        Bits(mesh.NodeParameters[2 * i + 1]),
        ownedValence[i] };
      requests.back().insert(requests.back().end(), record, record + RecordSize);
    }
  }
  const std::vector<std::vector<long long>> received =
    Communicator_->ExchangeIntegers(neighbours, requests);

  // As the owner: check every copy against the node, sum the cells around it.
  std::unordered_map<long long, long long> owned;
  for (std::size_t n = 0; n < nodes; ++n)
  {
    if (piece.NodeOwned[n])
    {
      owned.emplace(PointIds_[n], static_cast<long long>(n));
    }
  }
  std::vector<long long> total = ownedValence;
  std::ostringstream problem;
  for (std::size_t k = 0; k < neighbours.size(); ++k)
  {
    MeshPiece::Link link;
    link.Piece = neighbours[k];
    link.Receive = copies[static_cast<std::size_t>(neighbours[k])];
    const std::vector<long long>& records = received[k];
    for (std::size_t r = 0; r + RecordSize <= records.size(); r += RecordSize)
    {
      const long long* record = records.data() + r;
      const auto it = owned.find(record[0]);
      if (it == owned.end())
      {
        problem << "rank " << neighbours[k] << " holds a copy of node " << record[0]
                << ", which this rank does not own";
        break;
      }
      const auto i = static_cast<std::size_t>(it->second);
      const long long mine[RecordSize - 1] = { PointIds_[i],
        Bits(mesh.Points[3 * i]),
        Bits(mesh.Points[3 * i + 1]),
        Bits(mesh.Points[3 * i + 2]),
        mesh.NodeDimension[i],
        mesh.NodeTag[i],
        Bits(mesh.NodeParameters[2 * i]),
        Bits(mesh.NodeParameters[2 * i + 1]) };
      if (!std::equal(mine, mine + RecordSize - 1, record))
      {
        problem << "the copy of node " << record[0] << " on rank " << neighbours[k]
                << " differs from the node (position or CAD classification)";
        break;
      }
      total[i] += record[RecordSize - 1];
      link.Send.push_back(it->second);
    }
    if (!problem.str().empty())
    {
      error = problem.str();
      return false;
    }
    if (!link.Send.empty() || !link.Receive.empty())
    {
      piece.Links.push_back(std::move(link));
    }
  }
  for (std::size_t n = 0; n < nodes; ++n)
  {
    if (piece.NodeOwned[n] && total[n] != valence[n])
    {
      problem << "node " << PointIds_[n] << " has " << total[n]
              << " cells over all ranks but its owner holds " << valence[n]
              << ": the ghost layer is incomplete";
      error = problem.str();
      return false;
    }
  }
  return true;
}

std::vector<vtkIdType> PartitionedGrid::InputToWorking(vtkUnstructuredGrid* input) const
{
  const vtkIdType points = input->GetNumberOfPoints();
  std::vector<vtkIdType> map(static_cast<std::size_t>(points), -1);
  if (!Distributed_ && PointIds_.size() == InputIds_.size())
  {
    std::iota(map.begin(), map.end(), 0);
    return map;
  }
  std::unordered_map<long long, vtkIdType> working;
  working.reserve(PointIds_.size());
  for (std::size_t n = 0; n < PointIds_.size(); ++n)
  {
    working.emplace(PointIds_[n], static_cast<vtkIdType>(n));
  }
  for (vtkIdType p = 0; p < points && static_cast<std::size_t>(p) < InputIds_.size(); ++p)
  {
    const auto it = working.find(InputIds_[static_cast<std::size_t>(p)]);
    map[static_cast<std::size_t>(p)] = it == working.end() ? -1 : it->second;
  }
  return map;
}

long long PartitionedGrid::CountStaleCopies(const SmoothingMesh& mesh, const MeshPiece& piece)
{
  if (!Distributed_)
  {
    return 0;
  }
  std::vector<int> neighbours;
  std::vector<std::vector<double>> send;
  std::vector<std::vector<double>> receive;
  for (const MeshPiece::Link& link : piece.Links)
  {
    neighbours.push_back(link.Piece);
    send.emplace_back();
    for (const long long n : link.Send)
    {
      const auto i = static_cast<std::size_t>(n);
      send.back().insert(
        send.back().end(), mesh.Points.begin() + 3 * i, mesh.Points.begin() + 3 * i + 3);
      send.back().insert(send.back().end(),
        mesh.NodeParameters.begin() + 2 * i,
        mesh.NodeParameters.begin() + 2 * i + 2);
    }
    receive.emplace_back(5 * link.Receive.size());
  }
  Communicator_->Exchange(neighbours, send, receive);
  long long stale = 0;
  for (std::size_t k = 0; k < piece.Links.size(); ++k)
  {
    const double* values = receive[k].data();
    for (const long long n : piece.Links[k].Receive)
    {
      const auto i = static_cast<std::size_t>(n);
      stale += std::memcmp(values, &mesh.Points[3 * i], 3 * sizeof(double)) != 0 ||
               std::memcmp(values + 3, &mesh.NodeParameters[2 * i], 2 * sizeof(double)) != 0;
      values += 5;
    }
  }
  return Sum(stale);
}

} // namespace hcs
