#pragma once
// Undo and redo from every widget of the editor's window.
//
// A focused text field (an inspector value, a path, a spin box) takes
// Ctrl+Z for its own text undo, so the graph's undo did nothing right after
// an artist typed a value, which is when it is pressed most. Inspector fields
// commit each value to the graph as it is entered, so the graph's history is
// the one that matters: in any text widget of the window, the undo and redo
// keys (QKeySequence::Undo / Redo: Ctrl+Z, Ctrl+Shift+Z, Ctrl+Y) undo and
// redo the graph, and the field follows the model as it does for the menu's
// Undo. Text typed but not yet committed (no Enter, focus kept) is dropped by
// that refresh, as in Substance Designer's and Gaffer's editors. Other
// widgets already reach the window's Undo action.

#include <QObject>

class QUndoStack;
class QWidget;

namespace skg {

class UndoFromAnyWidget : public QObject {
public:
  // Filters the application's key events for widgets inside `window`.
  UndoFromAnyWidget(QWidget& window, QUndoStack& stack);
  bool eventFilter(QObject* watched, QEvent* event) override;

private:
  QWidget& window_;
  QUndoStack& stack_;
};

}  // namespace skg
