#include "widgets/browser/episode_table_view.hpp"

#include <QAction>
#include <QKeyEvent>

namespace seedumi {

EpisodeTableView::EpisodeTableView(QWidget* parent) : QTableView(parent) {}

QAction* EpisodeTableView::actionFor(const QKeyEvent* event) const {
  const QKeySequence pressed(event->keyCombination());
  for (QAction* action : actions()) {
    if (!action->isEnabled()) continue;
    for (const QKeySequence& keys : action->shortcuts()) {
      if (keys.matches(pressed) == QKeySequence::ExactMatch) return action;
    }
  }
  return nullptr;
}

bool EpisodeTableView::event(QEvent* event) {
  if (event->type() == QEvent::ShortcutOverride && state() != EditingState) {
    auto* key = static_cast<QKeyEvent*>(event);
    if (actionFor(key) != nullptr) {
      key->accept();  // deliver it to keyPressEvent instead of the shortcut map
      return true;
    }
  }
  return QTableView::event(event);
}

void EpisodeTableView::keyPressEvent(QKeyEvent* event) {
  if (state() != EditingState) {
    if (QAction* action = actionFor(event)) {
      action->trigger();
      event->accept();
      return;
    }
  }
  QTableView::keyPressEvent(event);
}

}  // namespace seedumi
