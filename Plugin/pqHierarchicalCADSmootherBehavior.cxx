#include "pqHierarchicalCADSmootherBehavior.h"

#include "pqActiveObjects.h"
#include "pqApplicationCore.h"
#include "pqDataRepresentation.h"
#include "pqObjectBuilder.h"
#include "pqOutputPort.h"
#include "pqPipelineFilter.h"
#include "pqPipelineSource.h"
#include "pqServerManagerModel.h"
#include "pqView.h"
#include "vtkDataObject.h"
#include "vtkPVArrayInformation.h"
#include "vtkPVDataInformation.h"
#include "vtkPVDataSetAttributesInformation.h"
#include "vtkSMPVRepresentationProxy.h"
#include "vtkSMParaViewPipelineControllerWithRendering.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMSourceProxy.h"
#include "vtkSMTransferFunctionProxy.h"
#include "vtkSMViewLayoutProxy.h"
#include "vtkSMViewProxy.h"

#include <QTimer>

#include <cstring>
#include <string>

namespace
{
constexpr int HistoryPort = 1;
// "Never" in PVLookupTable's AutomaticRescaleRangeMode: the range stays [0, 1].
constexpr int NeverRescale = -1;

bool InView(pqRepresentation* representation, const char* viewType)
{
  pqView* view = representation->getView();
  return view && std::strcmp(view->getViewProxy()->GetXMLName(), viewType) == 0;
}
} // namespace

//------------------------------------------------------------------------------------------------
pqHierarchicalCADSmootherBehavior::pqHierarchicalCADSmootherBehavior(QObject* parent)
  : QObject(parent)
{
}

pqHierarchicalCADSmootherBehavior::~pqHierarchicalCADSmootherBehavior() = default;

void pqHierarchicalCADSmootherBehavior::startup()
{
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  // A view announces a representation once it holds it (the model announces it earlier, before
  // the representation knows its view).
  auto watch = [this](pqView* view)
  {
    QObject::connect(view,
      &pqView::representationAdded,
      this,
      &pqHierarchicalCADSmootherBehavior::onRepresentationAdded);
  };
  for (pqView* view : model->findItems<pqView*>())
  {
    watch(view);
  }
  QObject::connect(model, &pqServerManagerModel::viewAdded, this, watch);
  // pqApplyBehavior marks a source unmodified once it has shown all its outputs.
  QObject::connect(model,
    &pqServerManagerModel::modifiedStateChanged,
    this,
    &pqHierarchicalCADSmootherBehavior::onModifiedStateChanged);
  QObject::connect(model,
    &pqServerManagerModel::preSourceRemoved,
    this,
    [this](pqPipelineSource* source) { this->Pending.remove(source); });
}

void pqHierarchicalCADSmootherBehavior::shutdown()
{
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::disconnect(model, nullptr, this, nullptr);
  for (pqView* view : model->findItems<pqView*>())
  {
    QObject::disconnect(view, nullptr, this, nullptr);
  }
  this->Pending.clear();
}

//------------------------------------------------------------------------------------------------
bool pqHierarchicalCADSmootherBehavior::IsSmoother(pqPipelineSource* source)
{
  return source && std::strcmp(source->getProxy()->GetXMLName(), "HierarchicalCADSmoother") == 0;
}

bool pqHierarchicalCADSmootherBehavior::RunFailed(pqPipelineSource* smoother)
{
  // A successful run keeps every input point; a failed request leaves the output empty.
  auto* filter = qobject_cast<pqPipelineFilter*>(smoother);
  pqOutputPort* input = filter ? filter->getAnyInput() : nullptr;
  const vtkIdType inputPoints =
    input ? input->getDataInformation()->GetNumberOfPoints() : vtkIdType(0);
  return inputPoints > 0 &&
         smoother->getOutputPort(0)->getDataInformation()->GetNumberOfPoints() == 0;
}

//------------------------------------------------------------------------------------------------
void pqHierarchicalCADSmootherBehavior::onRepresentationAdded(pqRepresentation* representation)
{
  auto* data = qobject_cast<pqDataRepresentation*>(representation);
  pqPipelineSource* source = data ? data->getInput() : nullptr;
  // Only the representations pqApplyBehavior creates on the first Apply.
  if (!IsSmoother(source) || source->modifiedState() != pqProxy::UNINITIALIZED)
  {
    return;
  }
  FirstApply& apply = this->Pending[source];
  pqView* view = data->getView();
  if (view && !apply.ViewsOfOutputs.contains(view))
  {
    apply.ViewsOfOutputs.insert(view);
    // Apply hides the input right after showing output 0: remember whether it was visible.
    vtkNew<vtkSMParaViewPipelineControllerWithRendering> controller;
    auto* filter = qobject_cast<pqPipelineFilter*>(source);
    for (pqOutputPort* input : filter ? filter->getAllInputs() : QList<pqOutputPort*>())
    {
      if (controller->GetVisibility(
            input->getSourceProxy(), input->getPortNumber(), view->getViewProxy()))
      {
        apply.InputShownIn.insert(view);
      }
    }
  }
  if (RunFailed(source))
  {
    return; // nothing to dress up; onModifiedStateChanged takes it all back
  }
  const int port = data->getOutputPortFromInput()->getPortNumber();
  if (port == 0 && InView(representation, "RenderView"))
  {
    ColourByQuality(representation);
  }
  else if (port == HistoryPort && InView(representation, "XYChartView"))
  {
    PlotHistory(representation);
  }
}

void pqHierarchicalCADSmootherBehavior::onModifiedStateChanged(pqServerManagerModelItem* item)
{
  auto* source = qobject_cast<pqPipelineSource*>(item);
  if (!this->Pending.contains(source) || source->modifiedState() == pqProxy::UNINITIALIZED)
  {
    return;
  }
  // The first Apply is over: every output has been shown.
  if (RunFailed(source))
  {
    // After the Apply has returned: views and representations are not deleted under its feet.
    QPointer<pqPipelineSource> smoother(source);
    QTimer::singleShot(0,
      this,
      [this, smoother]()
      {
        if (smoother)
        {
          this->TakeBackFailedApply(smoother);
        }
      });
  }
  else
  {
    this->Pending.remove(source);
  }
}

//------------------------------------------------------------------------------------------------
void pqHierarchicalCADSmootherBehavior::TakeBackFailedApply(pqPipelineSource* smoother)
{
  const FirstApply apply = this->Pending.take(smoother);
  pqObjectBuilder* builder = pqApplicationCore::instance()->getObjectBuilder();
  vtkNew<vtkSMParaViewPipelineControllerWithRendering> controller;
  for (pqView* view : apply.ViewsOfOutputs)
  {
    for (int port = 0; port < smoother->getNumberOfOutputPorts(); ++port)
    {
      for (pqDataRepresentation* representation : smoother->getRepresentations(port, view))
      {
        builder->destroy(representation);
      }
    }
    if (view->getRepresentations().isEmpty())
    {
      // A view made for the outputs only (the history's chart): close it and its layout cell.
      vtkSMViewLayoutProxy* layout = vtkSMViewLayoutProxy::FindLayout(view->getViewProxy());
      const int location = layout ? layout->GetViewLocation(view->getViewProxy()) : -1;
      builder->destroy(view);
      if (layout && location >= 0)
      {
        layout->Collapse(location);
      }
      continue;
    }
    // The closed view may have been the active one: the next Apply shows the outputs in the
    // active view, which must be this one again (not a new view).
    pqActiveObjects::instance().setActiveView(view);
    if (apply.InputShownIn.contains(view))
    {
      auto* filter = qobject_cast<pqPipelineFilter*>(smoother);
      for (pqOutputPort* input : filter ? filter->getAllInputs() : QList<pqOutputPort*>())
      {
        controller->Show(input->getSourceProxy(), input->getPortNumber(), view->getViewProxy());
      }
    }
    view->render();
  }
  // Not applied yet, as far as the GUI is concerned: the next Apply shows the outputs again.
  smoother->setModifiedState(pqProxy::UNINITIALIZED);
}

//------------------------------------------------------------------------------------------------
void pqHierarchicalCADSmootherBehavior::ColourByQuality(pqRepresentation* representation)
{
  vtkSMProxy* proxy = representation->getProxy();
  auto* data = qobject_cast<pqDataRepresentation*>(representation);
  vtkPVDataInformation* info = data->getInputDataInformation();
  if (!info->GetCellDataInformation()->GetArrayInformation("Quality"))
  {
    return;
  }
  // Its own colour map: ParaView's Mesh Quality also writes "Quality", on other scales.
  vtkSMPropertyHelper(proxy, "UseSeparateColorMap").Set(1);
  vtkSMPVRepresentationProxy::SetScalarColoring(proxy, "Quality", vtkDataObject::CELL);
  vtkSMProxy* lut = vtkSMPropertyHelper(proxy, "LookupTable").GetAsProxy();
  if (!lut)
  {
    return;
  }
  vtkSMTransferFunctionProxy::ApplyPreset(lut, "Spectral_lowBlue", /*rescale=*/false);
  vtkSMTransferFunctionProxy::InvertTransferFunction(lut);
  vtkSMTransferFunctionProxy::RescaleTransferFunction(lut, 0.0, 1.0);
  vtkSMPropertyHelper(lut, "AutomaticRescaleRangeMode").Set(NeverRescale);
  const double grey[3] = { 0.6, 0.6, 0.6 };
  vtkSMPropertyHelper(lut, "NanColor").Set(grey, 3);
  lut->UpdateVTKObjects();
  proxy->UpdateVTKObjects();
}

void pqHierarchicalCADSmootherBehavior::PlotHistory(pqRepresentation* representation)
{
  vtkSMProxy* proxy = representation->getProxy();
  vtkSMPropertyHelper(proxy, "UseIndexForXAxis").Set(0);
  vtkSMPropertyHelper(proxy, "XArrayName").Set("Sweep");
  // Every column is listed: those not named here are hidden.
  auto* data = qobject_cast<pqDataRepresentation*>(representation);
  vtkPVDataSetAttributesInformation* columns =
    data->getInputDataInformation()->GetRowDataInformation();
  vtkSMPropertyHelper visibility(proxy, "SeriesVisibility");
  vtkSMPropertyHelper corner(proxy, "SeriesPlotCorner");
  const int n = columns->GetNumberOfArrays();
  visibility.SetNumberOfElements(2 * n);
  corner.SetNumberOfElements(2 * n);
  for (int i = 0; i < n; ++i)
  {
    const std::string name = columns->GetArrayInformation(i)->GetName();
    const bool shown = name == "MinimumQuality" || name == "MeanQuality" || name == "InvertedCount";
    visibility.Set(2 * i, name.c_str());
    visibility.Set(2 * i + 1, shown ? "1" : "0");
    corner.Set(2 * i, name.c_str());
    corner.Set(2 * i + 1, name == "InvertedCount" ? "1" : "0"); // 1: the right axis
  }
  proxy->UpdateVTKObjects();

  if (representation->getView()->getRepresentations().size() > 1)
  {
    return; // a chart the user already had: its axes are theirs
  }
  // The chart was made for the history alone: name its axes.
  vtkSMProxy* view = representation->getView()->getViewProxy();
  vtkSMPropertyHelper(view, "ChartTitle").Set("Convergence");
  vtkSMPropertyHelper(view, "BottomAxisTitle").Set("Sweep");
  vtkSMPropertyHelper(view, "LeftAxisTitle").Set("Quality");
  vtkSMPropertyHelper(view, "RightAxisTitle").Set("Inverted cells");
  vtkSMPropertyHelper(view, "LeftAxisUseCustomRange").Set(1);
  vtkSMPropertyHelper(view, "LeftAxisRangeMinimum").Set(0.0);
  vtkSMPropertyHelper(view, "LeftAxisRangeMaximum").Set(1.0);
  view->UpdateVTKObjects();
}
