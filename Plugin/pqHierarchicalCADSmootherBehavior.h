/**
 * @class   pqHierarchicalCADSmootherBehavior
 * @brief   What the ParaView GUI does with a Hierarchical CAD Smoother on its first Apply.
 *
 * ParaView shows a new filter's outputs in their preferred views and hides its input. For the
 * smoother that is not enough, and on a failed run it is wrong:
 *  - the smoothed mesh is coloured by cell Quality with its own colour map: inverted Spectral
 *    (dark red at 0 = inverted, pale yellow at 0.5, blue at 1 = ideal) on the fixed range
 *    [0, 1], so that colours mean the same in every run; unmeasured cells (NaN) are grey;
 *  - the convergence history, in its line chart, is plotted against Sweep: minimum and mean
 *    quality on the left axis (0 to 1), the inverted-cell count on the right one;
 *  - when the run fails (no output points for a non-empty input), everything the Apply showed
 *    is taken back: the (empty) representations are deleted, a view created for them is closed
 *    and its layout cell collapsed, the input is shown again if Apply hid it, and the filter
 *    goes back to the not-yet-applied state so that the next Apply shows its outputs afresh.
 *    The error itself is in the Output Messages window.
 * Representations created later (the eye button, Python, a loaded state) are left alone.
 *
 * Loaded by the plugin as an auto-start interface; nothing here runs in pvpython or pvbatch.
 */
#pragma once

#include <QMap>
#include <QObject>
#include <QSet>

class pqPipelineSource;
class pqRepresentation;
class pqServerManagerModelItem;
class pqView;

class pqHierarchicalCADSmootherBehavior : public QObject
{
  Q_OBJECT

public:
  explicit pqHierarchicalCADSmootherBehavior(QObject* parent = nullptr);
  ~pqHierarchicalCADSmootherBehavior() override;

  /// Auto-start interface: connect to / disconnect from the server manager model.
  void startup();
  void shutdown();

private Q_SLOTS:
  void onRepresentationAdded(pqRepresentation* representation);
  void onModifiedStateChanged(pqServerManagerModelItem* item);

private:
  /// A smoother on its first Apply, and what the Apply did that a failure must undo.
  struct FirstApply
  {
    QSet<pqView*> ViewsOfOutputs; // views holding the outputs' new representations
    QSet<pqView*> InputShownIn;   // views in which the input was visible before the Apply
  };

  static bool IsSmoother(pqPipelineSource* source);
  static bool RunFailed(pqPipelineSource* smoother);
  static void ColourByQuality(pqRepresentation* representation);
  static void PlotHistory(pqRepresentation* representation);
  void TakeBackFailedApply(pqPipelineSource* smoother);

  QMap<pqPipelineSource*, FirstApply> Pending; // removed with their source
};
