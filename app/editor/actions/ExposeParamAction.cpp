#include "ExposeParamAction.h"

#include <QDialog>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QLineEdit>

#include "EditorModel.h"
#include "graph_runtime/ExposeParam.h"

namespace skg {
namespace {

std::optional<ExposedParam> askInDialog(QWidget* parent, const ExposedParam& proposal, bool numeric) {
  QDialog d(parent);
  d.setWindowTitle("Expose as a graph parameter");
  auto* form = new QFormLayout(&d);
  auto* name = new QLineEdit(QString::fromStdString(proposal.name));
  auto* label = new QLineEdit(QString::fromStdString(proposal.label));
  auto* doc = new QLineEdit(QString::fromStdString(proposal.doc));
  auto* lo = new QLineEdit(proposal.min ? QString::number(*proposal.min) : QString());
  auto* hi = new QLineEdit(proposal.max ? QString::number(*proposal.max) : QString());
  form->addRow("Name (for --set)", name);
  form->addRow("Label", label);
  form->addRow("Doc", doc);
  if (numeric) {
    lo->setPlaceholderText("the parameter's own");
    hi->setPlaceholderText("the parameter's own");
    form->addRow("Minimum", lo);
    form->addRow("Maximum", hi);
  }
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  QObject::connect(buttons, &QDialogButtonBox::accepted, &d, &QDialog::accept);
  QObject::connect(buttons, &QDialogButtonBox::rejected, &d, &QDialog::reject);
  form->addRow(buttons);
  if (d.exec() != QDialog::Accepted) return std::nullopt;
  ExposedParam p = proposal;
  p.name = name->text().trimmed().toStdString();
  p.label = label->text().trimmed().toStdString();
  p.doc = doc->text().trimmed().toStdString();
  auto bound = [](QLineEdit* e) -> std::optional<double> {
    bool ok = false;
    const double v = e->text().trimmed().toDouble(&ok);
    return ok ? std::optional<double>(v) : std::nullopt;
  };
  p.min = numeric ? bound(lo) : std::nullopt;
  p.max = numeric ? bound(hi) : std::nullopt;
  return p;
}

}  // namespace

QString exposeParameter(QWidget* parent, EditorModel& model, const std::vector<std::pair<std::string, std::string>>& targets,
                        const ExposeChooser& chooser) {
  if (targets.empty()) return "Expose: no parameter";
  const Graph& g = model.graph();
  const ParamSpec* spec = g.node(targets.front().first).type->findParam(targets.front().second);
  if (!spec) return "Expose: no such parameter";
  ExposedParam proposal;
  proposal.targets = targets;
  proposal.label = displayLabel(*spec);
  proposal.doc = spec->doc;
  proposal.min = spec->min;
  proposal.max = spec->max;
  // The parameter's own name, numbered if the graph already exposes one of that name.
  PresetInfo info;
  try {
    info = presetInfo(g, "this graph");
  } catch (const std::exception& e) {
    return "Expose refused: " + QString::fromStdString(e.what());
  }
  auto taken = [&](const std::string& n) {
    return std::any_of(info.exposed.begin(), info.exposed.end(), [&](const ExposedParam& e) { return e.name == n; });
  };
  proposal.name = spec->name;
  for (int i = 2; taken(proposal.name); ++i) proposal.name = spec->name + "_" + std::to_string(i);
  const bool numeric = spec->type == ParamType::Int || spec->type == ParamType::Float;
  const std::optional<ExposedParam> chosen = chooser ? chooser(proposal) : askInDialog(parent, proposal, numeric);
  if (!chosen) return {};
  try {
    model.setMetadata(withExposed(g, *chosen), QString("Expose %1").arg(QString::fromStdString(chosen->name)));
  } catch (const std::exception& e) {
    return "Expose refused: " + QString::fromStdString(e.what());
  }
  return QString("Exposed %1 (%2 target%3): `skingraph-cook --set %1=VALUE` sets it")
      .arg(QString::fromStdString(chosen->name))
      .arg(chosen->targets.size())
      .arg(chosen->targets.size() == 1 ? "" : "s");
}

QString unexposeParameter(EditorModel& model, const std::string& name) {
  try {
    model.setMetadata(withoutExposed(model.graph(), name), QString("Unexpose %1").arg(QString::fromStdString(name)));
  } catch (const std::exception& e) {
    return "Unexpose refused: " + QString::fromStdString(e.what());
  }
  return QString("Unexposed %1").arg(QString::fromStdString(name));
}

}  // namespace skg
