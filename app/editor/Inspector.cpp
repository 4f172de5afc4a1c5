#include "Inspector.h"

#include <QFormLayout>
#include <QLabel>
#include <QToolButton>
#include <QVBoxLayout>

#include "EditorModel.h"
#include "ParamEditors.h"

namespace skg {

Inspector::Inspector(EditorModel& model, QWidget* parent) : QScrollArea(parent), model_(model) {
  setObjectName("inspector");
  setWidgetResizable(true);
  connect(&model_, &EditorModel::paramChanged, this, &Inspector::refresh);
  connect(&model_, &EditorModel::nodeRemoved, this, [this](const std::string& id) {
    if (id == node_) showNode({});
  });
  connect(&model_, &EditorModel::graphReset, this, [this] { showNode({}); });
  rebuild();
}

ParamEditor* Inspector::editor(const std::string& param) const {
  auto it = editors_.find(param);
  return it == editors_.end() ? nullptr : it->second;
}

void Inspector::showNode(const std::string& id) {
  node_ = model_.graph().hasNode(id) ? id : std::string();
  rebuild();
}

void Inspector::rebuild() {
  editors_.clear();
  auto* page = new QWidget;
  auto* outer = new QVBoxLayout(page);
  if (node_.empty()) {
    outer->addWidget(new QLabel("Select a node to edit its parameters."));
    outer->addStretch();
    setWidget(page);
    return;
  }
  const GraphNode& n = model_.graph().node(node_);
  auto* title = new QLabel(QString("<b>%1</b> &nbsp;<i>%2</i><br><small>%3</small>")
                               .arg(QString::fromStdString(node_), QString::fromStdString(n.type->name),
                                    QString::fromStdString(n.type->doc).toHtmlEscaped()));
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
      const std::string why = model_.setParam(node_, param, v, continuing ? 1 : 0);
      if (!why.empty()) {
        Q_EMIT message(QString::fromStdString(why));
        refresh(node_, param);  // show the value the graph kept
      }
      if (!continuing) model_.endMerge();
    });
    connect(e, &ParamEditor::gestureEnded, &model_, &EditorModel::endMerge);
    auto* cell = new QWidget(page);
    auto* h = new QHBoxLayout(cell);
    h->setContentsMargins(0, 0, 0, 0);
    h->addWidget(e, 1);
    auto* reset = new QToolButton(cell);
    reset->setText("↺");
    reset->setToolTip("Reset to the default");
    connect(reset, &QToolButton::clicked, this, [this, param] {
      const std::string why = model_.resetParam(node_, param);
      if (!why.empty()) Q_EMIT message(QString::fromStdString(why));
    });
    h->addWidget(reset);
    auto* label = new QLabel(QString::fromStdString(displayLabel(spec)), page);
    label->setToolTip(QString::fromStdString(spec.name + ": " + spec.doc));  // the id, for --set
    rows_[spec.name] = form->rowCount();
    form->addRow(label, cell);
    editors_[spec.name] = e;
  }
  applyVisibility();
  outer->addLayout(form);
  outer->addStretch();
  setWidget(page);
}

void Inspector::refresh(const std::string& node, const std::string& param) {
  if (node != node_) return;
  if (ParamEditor* e = editor(param)) e->setValue(*model_.graph().node(node).params.find(param));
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
