// vtkGmshCADMeshReader in pieces: the reader's part that splits the mesh it read (the reading
// itself is vtkGmshCADMeshReader.cxx's ReadWholeMesh).
//
// Why read on one rank and scatter: the file is read by the Gmsh API, which reads a whole file,
// so every rank reading it would hold the whole mesh; reading once and sending each rank its
// piece leaves every rank but the first with its piece only, and the first with it once the
// pieces have left. The pieces are those of hcsRecursiveBisection.h on the cell centroids, so
// a process that asks for piece p of n alone gets the same cells as rank p in a parallel run.
#include "vtkGmshCADMeshReader.h"

#include "hcsRecursiveBisection.h"

#include "vtkCellData.h"
#include "vtkExtractCells.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnstructuredGrid.h"

#include <vector>

vtkCxxSetObjectMacro(vtkGmshCADMeshReader, Controller, vtkMultiProcessController);

namespace
{

constexpr int StatusTag = 48641;
constexpr int PieceTag = 48642;

// Point and cell numbers of the whole mesh, as the global ids the pieces carry.
void AddGlobalIds(vtkUnstructuredGrid* grid)
{
  vtkNew<vtkIdTypeArray> points;
  points->SetName("GlobalPointIds");
  points->SetNumberOfTuples(grid->GetNumberOfPoints());
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
  {
    points->SetValue(p, p);
  }
  grid->GetPointData()->SetGlobalIds(points);
  vtkNew<vtkIdTypeArray> cells;
  cells->SetName("GlobalCellIds");
  cells->SetNumberOfTuples(grid->GetNumberOfCells());
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    cells->SetValue(c, c);
  }
  grid->GetCellData()->SetGlobalIds(cells);
}

std::vector<int> PieceOfEveryCell(vtkUnstructuredGrid* grid, int pieces)
{
  std::vector<double> centroids(3 * static_cast<std::size_t>(grid->GetNumberOfCells()), 0.0);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    grid->GetCellPoints(c, ids);
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
    {
      double x[3];
      grid->GetPoint(ids->GetId(k), x);
      for (int a = 0; a < 3; ++a)
      {
        centroids[3 * static_cast<std::size_t>(c) + static_cast<std::size_t>(a)] +=
          x[a] / static_cast<double>(ids->GetNumberOfIds());
      }
    }
  }
  return hcs::BisectCells(centroids, pieces);
}

// The cells of one piece and the points they use, with all their data.
vtkSmartPointer<vtkUnstructuredGrid> ExtractPiece(vtkUnstructuredGrid* grid,
  const std::vector<int>& piece,
  int which)
{
  vtkNew<vtkIdList> cells;
  for (std::size_t c = 0; c < piece.size(); ++c)
  {
    if (piece[c] == which)
    {
      cells->InsertNextId(static_cast<vtkIdType>(c));
    }
  }
  vtkNew<vtkExtractCells> extract;
  extract->SetInputData(grid);
  extract->SetCellList(cells);
  extract->Update();
  vtkSmartPointer<vtkUnstructuredGrid> result = extract->GetOutput();
  return result;
}

} // namespace

//------------------------------------------------------------------------------------------------
int vtkGmshCADMeshReader::RequestInformation(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  outputVector->GetInformationObject(0)->Set(CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

//------------------------------------------------------------------------------------------------
int vtkGmshCADMeshReader::RequestData(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkInformation* info = outputVector->GetInformationObject(0);
  const int piece = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
                      ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
                      : 0;
  const int pieces = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
                       ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
                       : 1;
  if (pieces <= 1)
  {
    return this->ReadWholeMesh(request, inputVector, outputVector);
  }
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  vtkMultiProcessController* controller = this->Controller;
  const bool together = controller && controller->GetNumberOfProcesses() == pieces &&
                        controller->GetLocalProcessId() == piece;
  if (!together)
  {
    // One piece of several, on its own: read everything, keep the piece.
    if (!this->ReadWholeMesh(request, inputVector, outputVector))
    {
      return 0;
    }
    AddGlobalIds(output);
    output->ShallowCopy(ExtractPiece(output, PieceOfEveryCell(output, pieces), piece));
    return 1;
  }

  // Rank 0 reads and tells the others whether it could.
  int status = piece == 0 ? this->ReadWholeMesh(request, inputVector, outputVector) : 0;
  if (piece == 0)
  {
    for (int rank = 1; rank < pieces; ++rank)
    {
      controller->Send(&status, 1, rank, StatusTag);
    }
  }
  else
  {
    controller->Receive(&status, 1, 0, StatusTag);
    if (!status)
    {
      vtkErrorMacro("Rank 0 could not read '" << (this->FileName ? this->FileName : "")
                                              << "' (its own message tells why).");
    }
  }
  if (!status)
  {
    return 0;
  }
  if (piece != 0)
  {
    vtkNew<vtkUnstructuredGrid> received;
    controller->Receive(received, 0, PieceTag);
    output->ShallowCopy(received);
    return 1;
  }
  AddGlobalIds(output);
  const std::vector<int> cellPiece = PieceOfEveryCell(output, pieces);
  for (int rank = 1; rank < pieces; ++rank)
  {
    controller->Send(ExtractPiece(output, cellPiece, rank), rank, PieceTag);
  }
  output->ShallowCopy(ExtractPiece(output, cellPiece, 0));
  return 1;
}
