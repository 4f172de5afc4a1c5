#pragma once
// The inspector: the selected node's parameters as widgets (ParamEditors),
// with their docs as tooltips and a reset-to-default button each. Edits go
// to the model as undoable steps (a slider drag is one); the widgets follow
// the model when it changes from elsewhere (undo, the viewers). Several
// selected nodes of one type are edited together: the first one's values are
// shown, a parameter whose values differ is marked "mixed", and an edit sets
// it on all of them as one step.

#include <map>
#include <set>
#include <vector>
#include <string>

#include <QScrollArea>

#include "actions/ExposeParamAction.h"

class QFormLayout;
class QLabel;

namespace skg {

class EditorModel;
class ParamEditor;

class Inspector : public QScrollArea {
  Q_OBJECT
public:
  explicit Inspector(EditorModel& model, QWidget* parent = nullptr);
  void showNode(const std::string& id);  // empty: nothing selected
  void showNodes(const std::set<std::string>& ids);
  const std::string& node() const { return node_; }  // the first of the nodes shown
  const std::vector<std::string>& nodes() const { return nodes_; }
  // Whether the selected nodes hold different values of the parameter.
  bool mixed(const std::string& param) const;
  // Right-click on a row's label: Expose (every shown node's parameter as
  // targets) or Unexpose. Tests pass a chooser instead of the dialog.
  void setExposeChooser(ExposeChooser chooser) { exposeChooser_ = std::move(chooser); }
  void expose(const std::string& param);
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
  void markMixed(const std::string& param);
  std::string node_;
  std::vector<std::string> nodes_;
  std::string mixedTypes_;  // the types, when the selection mixes them
  ExposeChooser exposeChooser_;
  std::map<std::string, ParamEditor*> editors_;
  QFormLayout* form_ = nullptr;
  std::map<std::string, int> rows_;  // parameter -> its row in form_
  std::map<std::string, QLabel*> labels_;
};

}  // namespace skg
