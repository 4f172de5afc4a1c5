#include "UndoFromAnyWidget.h"

#include <QAbstractSpinBox>
#include <QApplication>
#include <QKeyEvent>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QTextEdit>
#include <QUndoStack>

namespace skg {

namespace {

// The widgets that keep Ctrl+Z for themselves.
bool editsText(const QObject* o) {
  return qobject_cast<const QLineEdit*>(o) || qobject_cast<const QAbstractSpinBox*>(o) || qobject_cast<const QTextEdit*>(o) ||
         qobject_cast<const QPlainTextEdit*>(o);
}

}  // namespace

UndoFromAnyWidget::UndoFromAnyWidget(QWidget& window, QUndoStack& stack) : QObject(&window), window_(window), stack_(stack) {
  qApp->installEventFilter(this);  // removed by Qt when this object goes
}

bool UndoFromAnyWidget::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() != QEvent::ShortcutOverride && event->type() != QEvent::KeyPress) return false;
  auto* widget = qobject_cast<QWidget*>(watched);
  if (!widget || widget->window() != &window_ || !editsText(watched)) return false;
  auto* key = static_cast<QKeyEvent*>(event);
  const bool undo = key->matches(QKeySequence::Undo), redo = key->matches(QKeySequence::Redo);
  if (!undo && !redo) return false;
  if (event->type() == QEvent::ShortcutOverride) {
    event->accept();  // the key comes to this filter as a key press, not to a shortcut
    return true;
  }
  if (undo) stack_.undo();
  else stack_.redo();
  return true;  // the field's own text undo never sees it
}

}  // namespace skg
