#pragma once
// The controls above a TraceView: overlaid or side by side, one checkable
// button per finger (a grid row of the view), and a menu of single joints.
// It only drives the view's public API and follows its signals, so the view
// changed from elsewhere (settings, a script) shows here too.
#include <QStringList>
#include <QToolBar>

#include "widgets/trace_view.hpp"

class QAction;
class QToolButton;

namespace seedumi {

class TraceViewToolbar : public QToolBar {
  Q_OBJECT
 public:
  // group_names: one per grid row of the view (the fingers, thumb..little);
  // rows without a name are called "row N".
  TraceViewToolbar(TraceView& view, const QStringList& group_names, QWidget* parent = nullptr);

  QAction* arrangementAction(TraceArrangement arrangement) const;
  // Checked while any joint of that row is shown; triggering it shows or hides the whole row.
  QAction* groupAction(int row) const;
  QAction* jointAction(int channel) const;
  QToolButton* jointsButton() const { return joints_button_; }
  int groupCount() const { return static_cast<int>(group_actions_.size()); }

 private:
  void syncFromView();
  void toggleGroup(int row, bool show);

  TraceView& view_;
  QAction* overlaid_ = nullptr;
  QAction* side_by_side_ = nullptr;
  std::vector<QAction*> group_actions_;
  std::vector<QAction*> joint_actions_;
  QToolButton* joints_button_ = nullptr;
};

// What the main window persists: the arrangement as a word, and the hidden
// joints by name (robust to channels added or reordered later).
QString arrangementName(TraceArrangement arrangement);
// Unknown names give Overlaid.
TraceArrangement arrangementFromName(const QString& name);
QStringList hiddenChannelNames(const TraceView& view);
// Hides exactly the channels named (unknown names are ignored), shows the rest.
void showAllBut(TraceView& view, const QStringList& hidden_names);

}  // namespace seedumi
