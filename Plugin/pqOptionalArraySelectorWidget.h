/**
 * @class   pqOptionalArraySelectorWidget
 * @brief   An array selector whose first choice is "None" (no array).
 *
 * For the smoother's CAD Parametric Coordinates (panel_widget="hcs_optional_array_selector"):
 * "None" means "compute the parameters by projection". ParaView's own none_string would make
 * "None" the default whenever the selector gets its default before the input has run (the
 * domain then holds nothing but "None"), which silently changes what a script created filter
 * does; here the default stays the XML's, and "None" is only ever chosen by the user.
 *
 * The property is a 5-element array selection; the widget edits the array name (element 4).
 */
#pragma once

#include "pqPropertyWidget.h"

#include <QString>

class QComboBox;
class vtkSMArrayListDomain;

class pqOptionalArraySelectorWidget : public pqPropertyWidget
{
  Q_OBJECT
  Q_PROPERTY(QString arrayName READ arrayName WRITE setArrayName NOTIFY arrayNameChanged)

public:
  pqOptionalArraySelectorWidget(vtkSMProxy* proxy, vtkSMProperty* property, QWidget* parent);
  ~pqOptionalArraySelectorWidget() override;

  QString arrayName() const { return this->ArrayName; }
  void setArrayName(const QString& name);

  /// The text of the no-array choice (what the filter receives as the array name).
  static const char* noneText() { return "None"; }

Q_SIGNALS:
  void arrayNameChanged();

private Q_SLOTS:
  void fill(); // the choices: None, then the domain's arrays

private:
  QComboBox* ComboBox;
  vtkSMArrayListDomain* Domain;
  QString ArrayName;
};
