#include "Inspector.h"

#include <algorithm>

#include <QFormLayout>
#include <QLabel>
#include <QMenu>
#include <QToolButton>
#include <QVBoxLayout>

#include "EditorModel.h"
#include "ParamEditors.h"
#include "graph_runtime/ExposeParam.h"

namespace skg {

Inspector::Inspector(EditorModel& model, QWidget* parent) : QScrollArea(parent), model_(model) {
  setObjectName("inspector");
  setWidgetResizable(true);
  connect(&model_, &EditorModel::paramChanged, this, &Inspector::refresh);
  connect(&model_, &EditorModel::nodeRemoved, this, [this](const std::string& id) {
    if (std::find(nodes_.begin(), nodes_.end(), id) != nodes_.end()) showNode({});
  });
  connect(&model_, &EditorModel::graphReset, this, [this] { showNode({}); });
  rebuild();
}

ParamEditor* Inspector::editor(const std::string& param) const {
  auto it = editors_.find(param);
  return it == editors_.end() ? nullptr : it->second;
}

void Inspector::showNode(const std::string& id) {
  if (model_.graph().hasNode(id)) showNodes({id});
  else showNodes({});
}

void Inspector::showNodes(const std::set<std::string>& ids) {
  nodes_.clear();
  mixedTypes_.clear();
  std::set<std::string> types;
  for (const std::string& id : ids)
    if (model_.graph().hasNode(id)) nodes_.push_back(id), types.insert(model_.graph().node(id).type->name);
  if (types.size() > 1) {
    for (const std::string& t : types) mixedTypes_ += (mixedTypes_.empty() ? "" : ", ") + t;
    nodes_.clear();
  }
  node_ = nodes_.empty() ? std::string() : nodes_.front();
  rebuild();
}

void Inspector::expose(const std::string& param) {
  std::vector<std::pair<std::string, std::string>> targets;
  for (const std::string& id : nodes_) targets.emplace_back(id, param);
  if (const QString m = exposeParameter(this, model_, targets, exposeChooser_); !m.isEmpty()) Q_EMIT message(m);
}

bool Inspector::mixed(const std::string& param) const {
  if (nodes_.size() < 2) return false;
  const ParamValue* first = model_.graph().node(nodes_.front()).params.find(param);
  for (const std::string& id : nodes_)
    if (!(*model_.graph().node(id).params.find(param) == *first)) return true;
  return false;
}

// A row whose value differs across the selection: its label in italics with "(mixed)".
void Inspector::markMixed(const std::string& param) {
  auto it = labels_.find(param);
  if (it == labels_.end()) return;
  it->second->setText(rowLabelText(displayLabel(*model_.graph().node(node_).type->findParam(param)), mixed(param)));
}

void Inspector::rebuild() {
  editors_.clear();
  labels_.clear();
  auto* page = new QWidget;
  auto* outer = new QVBoxLayout(page);
  if (node_.empty()) {
    auto* hint = new QLabel(mixedTypes_.empty() ? QString("Select a node to edit its parameters.")
                                                : QString("The selection mixes %1: select nodes of one type to edit them together.")
                                                      .arg(QString::fromStdString(mixedTypes_)));
    hint->setWordWrap(true);
    outer->addWidget(hint);
    outer->addStretch();
    setWidget(page);
    return;
  }
  const GraphNode& n = model_.graph().node(node_);
  QString shown = QString::fromStdString(node_);
  if (nodes_.size() > 1) {
    QStringList ids;
    for (const std::string& id : nodes_) ids << QString::fromStdString(id);
    shown = QString("%1 nodes").arg(nodes_.size()) + "</b> (" + ids.join(", ").toHtmlEscaped() + ") <b>";
  }
  auto* title = new QLabel(QString("<b>%1</b> &nbsp;<i>%2</i><br><small>%3</small>%4")
                               .arg(shown, QString::fromStdString(n.type->name), QString::fromStdString(n.type->doc).toHtmlEscaped(),
                                    nodes_.size() > 1 ? "<br><small>An edit sets the parameter on all of them.</small>" : ""));
  title->setWordWrap(true);
  outer->addWidget(title);
  auto* form = new QFormLayout;
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  // In a narrow dock a label goes above its field rather than pushing the row wider than the dock.
  form->setRowWrapPolicy(QFormLayout::WrapLongRows);
  form_ = form;
  rows_.clear();
  std::string group;
  for (const ParamSpec& spec : n.type->params) {
    if (!spec.group.empty() && spec.group != group) {  // a heading per group
      group = spec.group;
      auto* heading = new QLabel("<b>" + QString::fromStdString(group).toHtmlEscaped() + "</b>", page);
      heading->setObjectName(QString::fromStdString("group_" + group));
      form->addRow(heading);
    }
    ParamEditor* e = createParamEditor(spec, page);
    e->setObjectName(QString::fromStdString("param_" + spec.name));
    e->setValue(*n.params.find(spec.name));
    e->setToolTip(QString::fromStdString(spec.doc));
    const std::string param = spec.name;
    connect(e, &ParamEditor::edited, this, [this, param](const ParamValue& v, bool continuing) {
      const std::string why = model_.setParamOnNodes(nodes_, param, v, continuing ? 1 : 0);
      if (!why.empty()) {
        Q_EMIT message(QString::fromStdString(why));
        refresh(node_, param);  // show the value the graph kept
      }
      if (!continuing) model_.endMerge();
    });
    connect(e, &ParamEditor::gestureEnded, &model_, &EditorModel::endMerge);
    QToolButton* reset = nullptr;
    QWidget* cell = editorWithButton(e, "↺", "Reset to the default", reset, page);
    connect(reset, &QToolButton::clicked, this, [this, param] {
      const std::string why = model_.setParamOnNodes(nodes_, param, model_.graph().node(node_).type->findParam(param)->defaultValue);
      if (!why.empty()) Q_EMIT message(QString::fromStdString(why));
    });
    auto* label = new QLabel(QString::fromStdString(displayLabel(spec)), page);
    label->setToolTip(QString::fromStdString(spec.name + ": " + spec.doc));  // the id, for --set
    label->setContextMenuPolicy(Qt::CustomContextMenu);
    connect(label, &QLabel::customContextMenuRequested, this, [this, param, label](QPoint at) {
      std::string exposedAs;
      try {
        exposedAs = exposedNameOf(presetInfo(model_.graph(), "this graph"), node_, param);
      } catch (const std::exception&) {
      }
      QMenu menu(this);
      if (exposedAs.empty()) menu.addAction("Expose as a graph parameter…", this, [this, param] { expose(param); });
      else
        menu.addAction(QString("Unexpose '%1'").arg(QString::fromStdString(exposedAs)), this,
                       [this, exposedAs] { Q_EMIT message(unexposeParameter(model_, exposedAs)); });
      menu.exec(label->mapToGlobal(at));
    });
    rows_[spec.name] = form->rowCount();
    form->addRow(label, cell);
    editors_[spec.name] = e;
    labels_[spec.name] = label;
    markMixed(spec.name);
  }
  applyVisibility();
  outer->addLayout(form);
  outer->addStretch();
  setWidget(page);
}

void Inspector::refresh(const std::string& node, const std::string& param) {
  if (std::find(nodes_.begin(), nodes_.end(), node) == nodes_.end()) return;
  if (node == node_)
    if (ParamEditor* e = editor(param)) e->setValue(*model_.graph().node(node).params.find(param));
  markMixed(param);
  applyVisibility();
}

void Inspector::applyVisibility() {
  if (!form_ || node_.empty() || !model_.graph().hasNode(node_)) return;
  const GraphNode& n = model_.graph().node(node_);
  for (const ParamSpec& spec : n.type->params)
    if (auto it = rows_.find(spec.name); it != rows_.end()) form_->setRowVisible(it->second, paramApplies(spec, n.params));
}

bool Inspector::rowShown(const std::string& param) const {
  auto it = rows_.find(param);
  return it != rows_.end() && form_ && form_->isRowVisible(it->second);
}

}  // namespace skg
