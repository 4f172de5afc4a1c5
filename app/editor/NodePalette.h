#pragma once
// The Tab palette: type a few letters, pick a node type by fuzzy match
// ("phst" finds PhotometricStereo), Enter adds it where Tab was pressed.

#include <QFrame>
#include <QString>
#include <vector>

class QLineEdit;
class QListWidget;

namespace skg {

class NodeRegistry;

// Subsequence match, case-insensitive: -1 when `query` is not a subsequence of
// `candidate`; otherwise higher for consecutive letters and word starts.
int fuzzyScore(const QString& query, const QString& candidate);
// Node type names ranked for a query (all types, by category, when it is empty).
std::vector<QString> rankNodeTypes(const NodeRegistry& registry, const QString& query);

class NodePalette : public QFrame {
  Q_OBJECT
public:
  NodePalette(const NodeRegistry& registry, QWidget* parent);
  void popup(QPoint globalPos);
  QLineEdit* searchField() const { return search_; }
  QListWidget* list() const { return list_; }

Q_SIGNALS:
  void typeChosen(const QString& type);

protected:
  bool eventFilter(QObject* o, QEvent* e) override;

private:
  void refresh();
  void choose();
  const NodeRegistry& registry_;
  QLineEdit* search_;
  QListWidget* list_;
};

}  // namespace skg
