#pragma once
// One widget per parameter type, for the inspector: a checkbox, a slider with
// a numeric field, a combo, a text field, a file picker, a colour picker,
// vector fields, a point list. Each shows a value and reports edits; it does
// not validate (the model does, with the runtime's one validation path).

#include <QWidget>

#include "graph_runtime/Parameter.h"

class QToolButton;

namespace skg {

class ParamEditor : public QWidget {
  Q_OBJECT
public:
  explicit ParamEditor(const ParamSpec& spec, QWidget* parent = nullptr) : QWidget(parent), spec_(spec) {}
  // Shows a value without reporting it as an edit.
  virtual void setValue(const ParamValue& value) = 0;
  const ParamSpec& spec() const { return spec_; }

Q_SIGNALS:
  // continuing: part of a gesture (a slider drag) that gestureEnded() closes.
  void edited(const skg::ParamValue& value, bool continuing);
  void gestureEnded();

protected:
  const ParamSpec& spec_;
};

ParamEditor* createParamEditor(const ParamSpec& spec, QWidget* parent);

// A parameter row's field: the editor, growing, and a small button beside it
// (reset, unexpose), in one widget; the button is returned for connecting.
QWidget* editorWithButton(ParamEditor* editor, const QString& text, const QString& tip, QToolButton*& button, QWidget* parent);
// A row's label: plain, or in italics with "(mixed)" when the values it edits differ.
QString rowLabelText(const std::string& label, bool mixed);

}  // namespace skg
