#pragma once
// The graph's own parameters (metadata.exposed, graph_runtime/ExposeParam.h),
// one row each: its label, an editor for its value (the first target's,
// marked "mixed" when the targets differ) within its range, its doc and
// targets as the tooltip, and Unexpose. An edit sets every target as one undo
// step; the rows follow undo, the inspector and files. What
// `skingraph-cook --set NAME=VALUE` sets, in the editor.

#include <map>
#include <string>

#include <QScrollArea>

class QLabel;

#include "graph_runtime/Preset.h"

namespace skg {

class EditorModel;
class ParamEditor;

class GraphParamsPanel : public QScrollArea {
  Q_OBJECT
public:
  explicit GraphParamsPanel(EditorModel& model, QWidget* parent = nullptr);
  ParamEditor* editor(const std::string& name) const;
  int rowCount() const { return int(editors_.size()); }

Q_SIGNALS:
  void message(const QString& text);

private:
  void rebuild();
  void refresh(const std::string& node, const std::string& param);
  QString labelText(const ExposedParam& e) const;  // its label, "(mixed)" when the targets differ
  EditorModel& model_;
  PresetInfo info_;
  std::map<std::string, ParamEditor*> editors_;
  std::map<std::string, QLabel*> labels_;
  std::map<std::string, ParamSpec> specs_;  // each row's spec, narrowed to its range (editors keep a reference)
};

}  // namespace skg
