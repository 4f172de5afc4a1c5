#include "GraphParamsPanel.h"

#include <QFormLayout>
#include <QLabel>
#include <QToolButton>
#include <QVBoxLayout>

#include "EditorModel.h"
#include "ParamEditors.h"
#include "graph_runtime/ExposeParam.h"

namespace skg {

GraphParamsPanel::GraphParamsPanel(EditorModel& model, QWidget* parent) : QScrollArea(parent), model_(model) {
  setObjectName("graphParams");
  setWidgetResizable(true);
  connect(&model_, &EditorModel::metadataChanged, this, &GraphParamsPanel::rebuild);
  connect(&model_, &EditorModel::graphReset, this, &GraphParamsPanel::rebuild);
  connect(&model_, &EditorModel::paramChanged, this, &GraphParamsPanel::refresh);
  connect(&model_, &EditorModel::nodeRemoved, this, &GraphParamsPanel::rebuild);
  rebuild();
}

ParamEditor* GraphParamsPanel::editor(const std::string& name) const {
  auto it = editors_.find(name);
  return it == editors_.end() ? nullptr : it->second;
}

void GraphParamsPanel::rebuild() {
  editors_.clear();
  labels_.clear();
  auto* page = new QWidget;
  auto* outer = new QVBoxLayout(page);
  try {
    info_ = presetInfo(model_.graph(), "this graph");
  } catch (const std::exception& e) {
    info_ = {};
    outer->addWidget(new QLabel("The graph's exposed parameters cannot be read: " + QString::fromStdString(e.what())));
  }
  if (info_.exposed.empty())
    outer->addWidget(new QLabel("No graph parameters. Right-click a parameter in the inspector and choose Expose to add one."));
  auto* form = new QFormLayout;
  form->setRowWrapPolicy(QFormLayout::WrapLongRows);
  specs_.clear();
  for (const ExposedParam& e : info_.exposed) {
    const auto& [node0, param0] = e.targets.front();
    if (!model_.graph().hasNode(node0)) continue;
    ParamSpec spec = *model_.graph().node(node0).type->findParam(param0);
    if (e.min) spec.min = spec.min ? std::max(*spec.min, *e.min) : *e.min;
    if (e.max) spec.max = spec.max ? std::min(*spec.max, *e.max) : *e.max;
    const ParamSpec& kept = specs_.emplace(e.name, spec).first->second;
    ParamEditor* ed = createParamEditor(kept, page);
    ed->setObjectName(QString::fromStdString("graphParam_" + e.name));
    ed->setValue(*model_.graph().node(node0).params.find(param0));
    QStringList targets;
    for (const auto& [n, p] : e.targets) targets << QString::fromStdString(n + "." + p);
    const QString tip = QString::fromStdString(e.name + (e.doc.empty() ? "" : ": " + e.doc)) + "\nsets " + targets.join(", ");
    ed->setToolTip(tip);
    const std::string name = e.name;
    const auto allTargets = e.targets;
    connect(ed, &ParamEditor::edited, this, [this, allTargets](const ParamValue& v, bool continuing) {
      if (const std::string why = model_.setParamTargets(allTargets, v, continuing ? 7 : 0); !why.empty())
        Q_EMIT message(QString::fromStdString(why));
      if (!continuing) model_.endMerge();
    });
    connect(ed, &ParamEditor::gestureEnded, &model_, &EditorModel::endMerge);
    QToolButton* remove = nullptr;
    QWidget* cell = editorWithButton(ed, "✕", "Unexpose: the node parameters stay as they are", remove, page);
    remove->setObjectName(QString::fromStdString("unexpose_" + e.name));
    connect(remove, &QToolButton::clicked, this, [this, name] {
      try {
        model_.setMetadata(withoutExposed(model_.graph(), name), QString("Unexpose %1").arg(QString::fromStdString(name)));
      } catch (const std::exception& ex) {
        Q_EMIT message(QString::fromStdString(ex.what()));
      }
    });
    auto* l = new QLabel(labelText(e), page);
    l->setToolTip(tip);
    form->addRow(l, cell);
    editors_[e.name] = ed;
    labels_[e.name] = l;
  }
  outer->addLayout(form);
  outer->addStretch();
  setWidget(page);
}

QString GraphParamsPanel::labelText(const ExposedParam& e) const {
  const Graph& g = model_.graph();
  const auto& [node0, param0] = e.targets.front();
  bool mixed = false;
  for (const auto& [n, p] : e.targets)
    mixed = mixed || (g.hasNode(n) && g.hasNode(node0) && !(*g.node(n).params.find(p) == *g.node(node0).params.find(param0)));
  return rowLabelText(e.label.empty() ? e.name : e.label, mixed);
}

// A target changed (here, in the inspector, by undo): the row's value and mark follow, the widgets stay
// (a slider being dragged is not rebuilt under the mouse).
void GraphParamsPanel::refresh(const std::string& node, const std::string& param) {
  const std::string name = exposedNameOf(info_, node, param);
  if (name.empty()) return;
  for (const ExposedParam& e : info_.exposed) {
    if (e.name != name || !editors_.count(name)) continue;
    const auto& [node0, param0] = e.targets.front();
    if (model_.graph().hasNode(node0)) editors_.at(name)->setValue(*model_.graph().node(node0).params.find(param0));
    labels_.at(name)->setText(labelText(e));
  }
}

}  // namespace skg
