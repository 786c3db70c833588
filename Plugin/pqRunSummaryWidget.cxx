#include "pqRunSummaryWidget.h"

#include "pqCoreUtilities.h"
#include "vtkCommand.h"
#include "vtkSMProperty.h"
#include "vtkSMPropertyHelper.h"

#include <QLabel>
#include <QVBoxLayout>

pqRunSummaryWidget::pqRunSummaryWidget(vtkSMProxy* proxy, vtkSMProperty* property, QWidget* parent)
  : pqPropertyWidget(proxy, parent)
  , Label(new QLabel(this))
{
  this->setProperty(property);
  this->setShowLabel(false); // the group title says what it is
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  this->Label->setObjectName("Summary");
  this->Label->setWordWrap(true);
  this->Label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(this->Label);
  // The panel refreshes the information properties after each Apply.
  pqCoreUtilities::connect(property, vtkCommand::ModifiedEvent, this, SLOT(showText()));
  this->showText();
}

pqRunSummaryWidget::~pqRunSummaryWidget() = default;

void pqRunSummaryWidget::showText()
{
  vtkSMPropertyHelper helper(this->property());
  this->Label->setText(helper.GetNumberOfElements() > 0 ? helper.GetAsString(0) : "");
}
