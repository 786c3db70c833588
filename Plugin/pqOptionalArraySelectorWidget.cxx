#include "pqOptionalArraySelectorWidget.h"

#include "pqCoreUtilities.h"
#include "vtkCommand.h"
#include "vtkSMArrayListDomain.h"
#include "vtkSMProperty.h"

#include <QComboBox>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include <algorithm>

//------------------------------------------------------------------------------------------------
pqOptionalArraySelectorWidget::pqOptionalArraySelectorWidget(vtkSMProxy* proxy,
  vtkSMProperty* property,
  QWidget* parent)
  : pqPropertyWidget(proxy, parent)
  , ComboBox(new QComboBox(this))
  , Domain(property->FindDomain<vtkSMArrayListDomain>())
{
  this->setChangeAvailableAsChangeFinished(true);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  this->ComboBox->setObjectName("ComboBox");
  layout->addWidget(this->ComboBox);

  this->fill();
  if (this->Domain)
  {
    pqCoreUtilities::connect(this->Domain, vtkCommand::DomainModifiedEvent, this, SLOT(fill()));
  }
  // Element 4 of (default name, port, connection, association, name).
  this->addPropertyLink(this, "arrayName", SIGNAL(arrayNameChanged()), property, 4);
  QObject::connect(this->ComboBox,
    QOverload<int>::of(&QComboBox::currentIndexChanged),
    this,
    [this](int index)
    {
      if (index >= 0)
      {
        this->ArrayName = this->ComboBox->itemData(index).toString();
        Q_EMIT this->arrayNameChanged();
      }
    });
}

pqOptionalArraySelectorWidget::~pqOptionalArraySelectorWidget() = default;

//------------------------------------------------------------------------------------------------
void pqOptionalArraySelectorWidget::fill()
{
  const QSignalBlocker blocker(this->ComboBox);
  this->ComboBox->clear();
  this->ComboBox->addItem(noneText(), noneText());
  for (unsigned int i = 0; this->Domain && i < this->Domain->GetNumberOfStrings(); ++i)
  {
    const QString name = this->Domain->GetString(i);
    this->ComboBox->addItem(name, name);
  }
  this->setArrayName(this->ArrayName);
}

void pqOptionalArraySelectorWidget::setArrayName(const QString& name)
{
  this->ArrayName = name;
  int index = this->ComboBox->findData(name);
  if (index < 0 && !name.isEmpty())
  {
    // Not in the input (yet): shown, marked, as ParaView's own selectors do.
    this->ComboBox->addItem(name + " (?)", name);
    index = this->ComboBox->count() - 1;
  }
  const QSignalBlocker blocker(this->ComboBox);
  this->ComboBox->setCurrentIndex(std::max(index, 0));
}
