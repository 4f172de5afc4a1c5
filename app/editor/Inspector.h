#pragma once
// The inspector: the selected node's parameters as widgets (ParamEditors),
// with their docs as tooltips and a reset-to-default button each. Edits go
// to the model as undoable steps (a slider drag is one); the widgets follow
// the model when it changes from elsewhere (undo, the viewers).

#include <map>
#include <string>

#include <QScrollArea>

class QFormLayout;

namespace skg {

class EditorModel;
class ParamEditor;

class Inspector : public QScrollArea {
  Q_OBJECT
public:
  explicit Inspector(EditorModel& model, QWidget* parent = nullptr);
  void showNode(const std::string& id);  // empty: nothing selected
  const std::string& node() const { return node_; }
  ParamEditor* editor(const std::string& param) const;
  // Whether the parameter's row is shown (visibility rules: ParamSpec::shownWhen).
  bool rowShown(const std::string& param) const;

Q_SIGNALS:
  void message(const QString& text);

private:
  void rebuild();
  void refresh(const std::string& node, const std::string& param);
  // Hides the rows whose parameter does not apply to the node's other values.
  void applyVisibility();
  EditorModel& model_;
  std::string node_;
  std::map<std::string, ParamEditor*> editors_;
  QFormLayout* form_ = nullptr;
  std::map<std::string, int> rows_;  // parameter -> its row in form_
};

}  // namespace skg
