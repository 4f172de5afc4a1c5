#include "NodePalette.h"

#include <QKeyEvent>
#include <QLineEdit>
#include <QListWidget>
#include <QVBoxLayout>

#include "EditorStyle.h"
#include "graph_runtime/NodeRegistry.h"

namespace skg {

int fuzzyScore(const QString& query, const QString& candidate) {
  if (query.isEmpty()) return 0;
  int score = 0, qi = 0, run = 0;
  for (int ci = 0; ci < candidate.size() && qi < query.size(); ++ci) {
    if (candidate[ci].toLower() != query[qi].toLower()) {
      run = 0;
      continue;
    }
    const bool wordStart = ci == 0 || candidate[ci].isUpper() || candidate[ci - 1] == '_' || candidate[ci - 1] == ' ';
    score += 1 + 2 * run + (wordStart ? 3 : 0);
    ++run;
    ++qi;
  }
  if (qi < query.size()) return -1;
  return score * 100 / int(10 + candidate.size());  // shorter names win ties
}

std::vector<QString> rankNodeTypes(const NodeRegistry& registry, const QString& query) {
  std::vector<std::pair<int, QString>> scored;
  for (const std::string& name : registry.typeNames()) {
    const NodeTypeInfo& t = registry.get(name);
    const QString n = QString::fromStdString(name);
    int s = fuzzyScore(query, n);
    if (s < 0) {
      // The category matches too ("synth" lists every Synthesis node), a little lower.
      const int c = fuzzyScore(query, QString::fromStdString(t.category));
      if (c >= 0) s = c / 2;
    }
    if (query.isEmpty()) s = 0;
    if (s >= 0) scored.emplace_back(s, n);
  }
  std::stable_sort(scored.begin(), scored.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first > b.first;
    return a.second < b.second;
  });
  std::vector<QString> out;
  for (auto& [s, n] : scored) out.push_back(n);
  return out;
}

NodePalette::NodePalette(const NodeRegistry& registry, QWidget* parent)
    : QFrame(parent, Qt::Popup), registry_(registry), search_(new QLineEdit(this)), list_(new QListWidget(this)) {
  setObjectName("nodePalette");
  setFrameStyle(QFrame::Box);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  search_->setPlaceholderText("Add node…");
  layout->addWidget(search_);
  layout->addWidget(list_);
  resize(300, 320);
  connect(search_, &QLineEdit::textChanged, this, &NodePalette::refresh);
  connect(search_, &QLineEdit::returnPressed, this, &NodePalette::choose);
  connect(list_, &QListWidget::itemActivated, this, &NodePalette::choose);
  search_->installEventFilter(this);
}

void NodePalette::popup(QPoint globalPos) {
  search_->clear();
  refresh();
  move(globalPos);
  show();
  search_->setFocus();
}

void NodePalette::refresh() {
  list_->clear();
  for (const QString& name : rankNodeTypes(registry_, search_->text())) {
    const NodeTypeInfo& t = registry_.get(name.toStdString());
    auto* item = new QListWidgetItem(QString("%1   ·  %2").arg(name, QString::fromStdString(t.category)), list_);
    item->setData(Qt::UserRole, name);
    item->setToolTip(QString::fromStdString(t.doc));
    item->setForeground(categoryColor(t.category).lighter(160));
  }
  if (list_->count()) list_->setCurrentRow(0);
}

void NodePalette::choose() {
  QListWidgetItem* item = list_->currentItem();
  if (!item) return;
  const QString type = item->data(Qt::UserRole).toString();
  hide();
  Q_EMIT typeChosen(type);
}

bool NodePalette::eventFilter(QObject* o, QEvent* e) {
  if (o == search_ && e->type() == QEvent::KeyPress) {
    auto* k = static_cast<QKeyEvent*>(e);
    if (k->key() == Qt::Key_Down || k->key() == Qt::Key_Up) {
      const int row = std::clamp(list_->currentRow() + (k->key() == Qt::Key_Down ? 1 : -1), 0, list_->count() - 1);
      list_->setCurrentRow(row);
      return true;
    }
    if (k->key() == Qt::Key_Escape) {
      hide();
      return true;
    }
  }
  return QFrame::eventFilter(o, e);
}

}  // namespace skg
