/**
 * @class   pqRunSummaryWidget
 * @brief   Shows a read-only text property (the smoother's LastRunSummary) as wrapped text.
 *
 * ParaView shows an information-only string property as a greyed line or text editor; the
 * summary of the last run is a few short lines meant to be read at a glance, so it is a
 * label (panel_widget="hcs_run_summary") that follows the property as it is updated.
 */
#pragma once

#include "pqPropertyWidget.h"

class QLabel;

class pqRunSummaryWidget : public pqPropertyWidget
{
  Q_OBJECT

public:
  pqRunSummaryWidget(vtkSMProxy* proxy, vtkSMProperty* property, QWidget* parent);
  ~pqRunSummaryWidget() override;

private Q_SLOTS:
  void showText();

private:
  QLabel* Label;
};
