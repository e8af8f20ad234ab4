#pragma once
// The browser's table. Its actions carry plain-letter shortcuts (S, F, Del,
// ...) that the session panel also uses application-wide for "the last
// episode". While the table has focus it claims those keys (as a text field
// claims its letters), so they act on the selected rows here and on the last
// episode everywhere else, and Qt never sees an ambiguous shortcut.
#include <QTableView>

class QAction;
class QKeyEvent;

namespace seedumi {

class EpisodeTableView : public QTableView {
 public:
  explicit EpisodeTableView(QWidget* parent = nullptr);
  // A cell editor (the note) is open.
  bool editing() const { return state() == EditingState; }

 protected:
  bool event(QEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  QAction* actionFor(const QKeyEvent* event) const;
};

}  // namespace seedumi
