#include "widgets/trace_view_toolbar.hpp"

#include <QAction>
#include <QActionGroup>
#include <QMenu>
#include <QSignalBlocker>
#include <QToolButton>

namespace seedumi {

TraceViewToolbar::TraceViewToolbar(TraceView& view, const QStringList& group_names, QWidget* parent)
    : QToolBar(tr("Trace controls"), parent), view_(view) {
  setObjectName(QStringLiteral("trace_toolbar"));
  setToolButtonStyle(Qt::ToolButtonTextOnly);
  setIconSize(QSize(12, 12));

  auto* arrangement = new QActionGroup(this);
  overlaid_ = addAction(tr("Overlaid"));
  overlaid_->setToolTip(tr("Human and robot traces in one plot, the discrepancy band between"));
  side_by_side_ = addAction(tr("Side by side"));
  side_by_side_->setToolTip(tr("Human plot left, robot plot right, same range"));
  for (QAction* a : {overlaid_, side_by_side_}) {
    a->setCheckable(true);
    arrangement->addAction(a);
  }
  connect(overlaid_, &QAction::triggered, this,
          [this] { view_.setArrangement(TraceArrangement::Overlaid); });
  connect(side_by_side_, &QAction::triggered, this,
          [this] { view_.setArrangement(TraceArrangement::SideBySide); });
  addSeparator();

  const int columns = view_.gridColumns();
  const int rows = (view_.channelCount() + columns - 1) / columns;
  auto* joints_menu = new QMenu(this);
  QAction* show_all = joints_menu->addAction(tr("Show all joints"));
  connect(show_all, &QAction::triggered, this, [this] {
    view_.setVisibleChannels(std::vector<bool>(view_.visibleChannels().size(), true));
  });
  for (int r = 0; r < rows; ++r) {
    const QString name = r < group_names.size() ? group_names[r] : tr("row %1").arg(r + 1);
    QAction* group = addAction(name);
    group->setCheckable(true);
    group->setToolTip(tr("Show or hide every %1 joint").arg(name));
    connect(group, &QAction::triggered, this, [this, r](bool on) { toggleGroup(r, on); });
    group_actions_.push_back(group);
    joints_menu->addSection(name);
    for (int c = r * columns; c < std::min(view_.channelCount(), (r + 1) * columns); ++c) {
      QAction* joint = joints_menu->addAction(view_.channel(c).name);
      joint->setCheckable(true);
      connect(joint, &QAction::triggered, this,
              [this, c](bool on) { view_.setChannelVisible(c, on); });
      joint_actions_.push_back(joint);
    }
  }
  addSeparator();
  joints_button_ = new QToolButton(this);
  joints_button_->setText(tr("Joints"));
  joints_button_->setToolTip(tr("Pick single joints"));
  joints_button_->setMenu(joints_menu);
  joints_button_->setPopupMode(QToolButton::InstantPopup);
  addWidget(joints_button_);

  connect(&view_, &TraceView::arrangementChanged, this, &TraceViewToolbar::syncFromView);
  connect(&view_, &TraceView::visibleChannelsChanged, this, &TraceViewToolbar::syncFromView);
  syncFromView();
}

QAction* TraceViewToolbar::arrangementAction(TraceArrangement arrangement) const {
  return arrangement == TraceArrangement::Overlaid ? overlaid_ : side_by_side_;
}

QAction* TraceViewToolbar::groupAction(int row) const {
  return row >= 0 && row < groupCount() ? group_actions_[static_cast<std::size_t>(row)] : nullptr;
}

QAction* TraceViewToolbar::jointAction(int channel) const {
  return channel >= 0 && channel < static_cast<int>(joint_actions_.size())
             ? joint_actions_[static_cast<std::size_t>(channel)]
             : nullptr;
}

void TraceViewToolbar::toggleGroup(int row, bool show) {
  std::vector<bool> visible = view_.visibleChannels();
  const int columns = view_.gridColumns();
  for (int c = row * columns; c < std::min(view_.channelCount(), (row + 1) * columns); ++c) {
    visible[static_cast<std::size_t>(c)] = show;
  }
  view_.setVisibleChannels(std::move(visible));
  syncFromView();  // no change (already so) emits nothing, yet the button must match
}

void TraceViewToolbar::syncFromView() {
  overlaid_->setChecked(view_.arrangement() == TraceArrangement::Overlaid);
  side_by_side_->setChecked(view_.arrangement() == TraceArrangement::SideBySide);
  const int columns = view_.gridColumns();
  for (int r = 0; r < groupCount(); ++r) {
    bool any = false;
    for (int c = r * columns; c < std::min(view_.channelCount(), (r + 1) * columns); ++c) {
      any = any || view_.channelVisible(c);
    }
    const QSignalBlocker block(group_actions_[static_cast<std::size_t>(r)]);
    group_actions_[static_cast<std::size_t>(r)]->setChecked(any);
  }
  for (int c = 0; c < static_cast<int>(joint_actions_.size()); ++c) {
    const QSignalBlocker block(joint_actions_[static_cast<std::size_t>(c)]);
    joint_actions_[static_cast<std::size_t>(c)]->setChecked(view_.channelVisible(c));
  }
  const int shown = view_.visibleChannelCount();
  joints_button_->setText(shown == view_.channelCount()
                              ? tr("Joints")
                              : tr("Joints (%1 of %2)").arg(shown).arg(view_.channelCount()));
}

QString arrangementName(TraceArrangement arrangement) {
  return arrangement == TraceArrangement::SideBySide ? QStringLiteral("side_by_side")
                                                     : QStringLiteral("overlaid");
}

TraceArrangement arrangementFromName(const QString& name) {
  return name == QLatin1String("side_by_side") ? TraceArrangement::SideBySide
                                               : TraceArrangement::Overlaid;
}

QStringList hiddenChannelNames(const TraceView& view) {
  QStringList hidden;
  for (int c = 0; c < view.channelCount(); ++c) {
    if (!view.channelVisible(c)) hidden << view.channel(c).name;
  }
  return hidden;
}

void showAllBut(TraceView& view, const QStringList& hidden_names) {
  std::vector<bool> visible(static_cast<std::size_t>(view.channelCount()), true);
  for (int c = 0; c < view.channelCount(); ++c) {
    if (hidden_names.contains(view.channel(c).name)) visible[static_cast<std::size_t>(c)] = false;
  }
  view.setVisibleChannels(std::move(visible));
}

}  // namespace seedumi
