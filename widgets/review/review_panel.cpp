#include "widgets/review/review_panel.hpp"

#include <algorithm>
#include <cmath>

#include <QAction>
#include <QComboBox>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QSplitter>
#include <QTimer>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

#include "core/errors.hpp"
#include "core/hand/hand_layout.hpp"
#include "widgets/fisheye_view.hpp"
#include "widgets/review/discrepancy_plot.hpp"
#include "widgets/review/review_timeline.hpp"
#include "widgets/trace_view.hpp"

namespace seedumi {
namespace {

std::vector<TraceChannel> hand_channels() {
  std::vector<TraceChannel> channels;
  for (const JointInfo& j : HandLayout::wuji().joints()) {
    channels.push_back({QString::fromUtf8(j.name.data(), static_cast<qsizetype>(j.name.size())),
                        j.limits.lower_rad, j.limits.upper_rad});
  }
  return channels;
}

QString seconds_text(std::int64_t t_ns) {
  return QString::number(double(t_ns) * 1e-9, 'f', 3);
}

}  // namespace

ReviewPanel::ReviewPanel(ReviewCatalog* catalog, QWidget* parent)
    : QWidget(parent), catalog_(catalog) {
  setFocusPolicy(Qt::StrongFocus);
  undo_ = new QUndoStack(this);
  buildUi();
  play_timer_ = new QTimer(this);
  play_timer_->setInterval(kPlayIntervalMs);
  play_timer_->setTimerType(Qt::PreciseTimer);
  connect(play_timer_, &QTimer::timeout, this, &ReviewPanel::tick);
  updateLabels();
  showMessage(tr("No episode open: File \u25B8 Open episode\u2026, or open one from the browser."),
              false);
}

ReviewPanel::~ReviewPanel() = default;

void ReviewPanel::setCatalog(ReviewCatalog* catalog) {
  catalog_ = catalog;
}

void ReviewPanel::buildUi() {
  title_ = new QLabel(tr("Review"), this);
  QFont bold = title_->font();
  bold.setBold(true);
  title_->setFont(bold);

  play_button_ = new QToolButton(this);
  play_button_->setText(tr("\u25B6 Play"));
  play_button_->setToolTip(tr("Play / pause (Space)"));
  play_button_->setFocusPolicy(Qt::NoFocus);  // keys go to the panel
  connect(play_button_, &QToolButton::clicked, this, &ReviewPanel::togglePlay);

  speed_box_ = new QComboBox(this);
  speed_box_->setFocusPolicy(Qt::NoFocus);
  for (double s : kSpeeds) speed_box_->addItem(QString::number(s) + QStringLiteral("\u00D7"), s);
  speed_box_->setCurrentIndex(2);
  connect(speed_box_, &QComboBox::activated, this,
          [this](int i) { setSpeed(speed_box_->itemData(i).toDouble()); });

  time_label_ = new QLabel(this);
  time_label_->setMinimumWidth(150);
  trim_label_ = new QLabel(this);
  trim_label_->setMinimumWidth(150);

  replay_box_ = new QComboBox(this);
  replay_box_->setFocusPolicy(Qt::NoFocus);
  replay_box_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  replay_box_->setMinimumContentsLength(22);  // leaves room for the trim on a 1280 px screen
  replay_box_->setToolTip(tr("Where the orange (robot) traces and the discrepancy come from"));
  connect(replay_box_, &QComboBox::activated, this, &ReviewPanel::selectRobotSide);

  auto* undo_button = new QToolButton(this);
  QAction* undo = undo_->createUndoAction(this, tr("Undo"));
  undo->setShortcuts({QKeySequence(Qt::CTRL | Qt::Key_Z)});
  undo->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  addAction(undo);
  // Plain buttons: the actions' texts ("Undo Out point at 21.500 s") would
  // crowd the bar; the command's name goes into the tooltip instead.
  undo_button->setText(tr("Undo"));
  undo_button->setFocusPolicy(Qt::NoFocus);
  connect(undo_button, &QToolButton::clicked, undo, &QAction::trigger);
  connect(undo, &QAction::changed, undo_button, [undo, undo_button] {
    undo_button->setEnabled(undo->isEnabled());
    undo_button->setToolTip(undo->text() + QStringLiteral(" (Ctrl+Z)"));
  });
  undo_button->setEnabled(false);
  auto* redo_button = new QToolButton(this);
  QAction* redo = undo_->createRedoAction(this, tr("Redo"));
  redo->setShortcuts(
      {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)});
  redo->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  addAction(redo);
  redo_button->setText(tr("Redo"));
  redo_button->setFocusPolicy(Qt::NoFocus);
  connect(redo_button, &QToolButton::clicked, redo, &QAction::trigger);
  connect(redo, &QAction::changed, redo_button, [redo, redo_button] {
    redo_button->setEnabled(redo->isEnabled());
    redo_button->setToolTip(redo->text() + QStringLiteral(" (Ctrl+Shift+Z)"));
  });
  redo_button->setEnabled(false);
  auto* clear_button = new QToolButton(this);
  clear_button->setText(tr("Clear trim"));
  clear_button->setFocusPolicy(Qt::NoFocus);
  connect(clear_button, &QToolButton::clicked, this, &ReviewPanel::clearTrim);

  auto* bar = new QHBoxLayout;
  bar->addWidget(title_);
  bar->addSpacing(12);
  bar->addWidget(play_button_);
  bar->addWidget(speed_box_);
  bar->addWidget(time_label_);
  bar->addStretch(1);
  bar->addWidget(new QLabel(tr("Robot side:"), this));
  bar->addWidget(replay_box_);
  bar->addSpacing(12);
  bar->addWidget(trim_label_);
  bar->addWidget(clear_button);
  bar->addWidget(undo_button);
  bar->addWidget(redo_button);

  traces_ = new TraceView(hand_channels(), 4, this);
  traces_->setWindowNs(kTraceWindowNs);
  traces_->setSource(&trace_source_);
  frame_ = new FisheyeView(this);
  auto* split = new QSplitter(Qt::Horizontal, this);
  split->addWidget(traces_);
  split->addWidget(frame_);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);

  discrepancy_ = new DiscrepancyPlot(this);
  timeline_ = new ReviewTimeline(this);
  connect(timeline_, &ReviewTimeline::scrubRequested, this, [this](std::int64_t t) {
    pause();
    seek(t);
  });

  message_ = new QLabel(this);
  message_->setWordWrap(true);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addLayout(bar);
  layout->addWidget(split, 1);
  layout->addWidget(discrepancy_);
  layout->addWidget(timeline_);
  layout->addWidget(message_);
}

QString ReviewPanel::episodeUid() const {
  return episode_ ? QString::fromStdString(episode_->uid()) : QString();
}

std::optional<JointVector> ReviewPanel::jointsAt(ReviewTrack track, std::int64_t t_ns) const {
  if (!episode_) return std::nullopt;
  if (track == ReviewTrack::RobotEncoders && replay_) return replay_->joints_at(track, t_ns);
  return episode_->joints_at(track, t_ns);
}

TrimSpan ReviewPanel::trim() const {
  return episode_ ? episode_->trim() : TrimSpan{};
}

QString ReviewPanel::message() const {
  return message_->text();
}

void ReviewPanel::showMessage(const QString& text, bool error) {
  message_->setText(text);
  message_->setStyleSheet(error ? QStringLiteral("color: #c0392b; font-weight: bold;") : QString());
  if (error) emit errorOccurred(text);
}

bool ReviewPanel::openEpisode(const QString& uid) {
  QElapsedTimer clock;
  clock.start();
  if (catalog_ == nullptr) {
    showMessage(tr("Cannot open %1: no catalog").arg(uid), true);
    return false;
  }
  const std::string id = uid.toStdString();
  std::unique_ptr<ReviewEpisode> next;
  TrimSpan catalog_trim;
  std::vector<std::string> replays;
  std::vector<EpisodeMarker> catalog_markers;
  try {
    next = std::make_unique<ReviewEpisode>(ReviewEpisode::open(catalog_->episode_folder(id)));
    catalog_trim = catalog_->trim(id);
    catalog_markers = catalog_->markers(id);
    if (catalog_->kind(id) == EpisodeKind::HumanDemo) replays = catalog_->replays_of(id);
  } catch (const Error& e) {
    showMessage(tr("Cannot open episode %1: %2").arg(uid, QString::fromStdString(e.what())), true);
    return false;
  }
  pause();
  undo_->clear();  // commands refer to the episode they were made on
  QString note;
  try {
    next->set_trim(catalog_trim);
  } catch (const ConfigError& e) {
    note = tr("The catalog's trim does not fit this episode and is ignored here: %1")
               .arg(QString::fromStdString(e.what()));
  }
  episode_ = std::move(next);
  replay_.reset();
  recorded_marks_ns_.clear();
  for (const ReviewMarker& m : episode_->recorded_marks()) recorded_marks_ns_.push_back(m.t_ns);
  catalog_markers_ = std::move(catalog_markers);
  updateMarkers();
  shown_frame_.reset();

  replay_uids_.clear();
  replay_box_->clear();
  replay_box_->addItem(tr("this episode's robot unit"));
  for (const std::string& r : replays) {
    replay_uids_.push_back(QString::fromStdString(r));
    replay_box_->addItem(tr("replay %1").arg(QString::fromStdString(r)));
  }
  const JointTrack* robot = episode_->track(ReviewTrack::RobotEncoders);
  trace_source_.setTracks(episode_->track(ReviewTrack::HumanEncoders), robot);
  resetTraces();

  const auto& h = episode_->header().header;
  title_->setText(tr("%1  \u00B7  %2%3")
                      .arg(uid, QString::fromStdString(h.kind),
                           h.task.empty()
                               ? QString()
                               : QStringLiteral("  \u00B7  ") + QString::fromStdString(h.task)));
  timeline_->setDurationNs(episode_->duration_ns());
  timeline_->setTrim(episode_->trim());
  discrepancy_->setTrim(episode_->trim());
  if (!replay_uids_.empty()) {
    selectRobotSide(1);  // a demo with replays: compare with the first replay
  } else {
    updateDiscrepancy();
  }
  if (!episode_->video_problem().empty()) {
    note += (note.isEmpty() ? QString() : QStringLiteral("\n")) +
            tr("Video: %1").arg(QString::fromStdString(episode_->video_problem()));
  }
  playhead_ns_ = -1;  // so the seek below counts as a move
  seek(episode_->trimmed_span().begin_ns);
  last_open_ms_ = double(clock.nsecsElapsed()) * 1e-6;
  showMessage(note.isEmpty() ? tr("Opened %1 in %2 ms (%3 s)")
                                   .arg(uid)
                                   .arg(last_open_ms_, 0, 'f', 0)
                                   .arg(double(episode_->duration_ns()) * 1e-9, 0, 'f', 1)
                             : note,
              !note.isEmpty() && !episode_->video_problem().empty());
  emit episodeOpened(uid);
  return true;
}

void ReviewPanel::selectRobotSide(int index) {
  if (!episode_) return;
  if (index <= 0 || index > static_cast<int>(replay_uids_.size())) {
    replay_.reset();
    replay_box_->setCurrentIndex(0);
  } else {
    const QString uid = replay_uids_[static_cast<std::size_t>(index - 1)];
    try {
      replay_ = std::make_unique<ReviewEpisode>(
          ReviewEpisode::open(catalog_->episode_folder(uid.toStdString())));
      replay_box_->setCurrentIndex(index);
    } catch (const Error& e) {
      replay_.reset();
      replay_box_->setCurrentIndex(0);
      showMessage(tr("Cannot open replay %1: %2").arg(uid, QString::fromStdString(e.what())), true);
    }
  }
  const JointTrack* robot = replay_ ? replay_->track(ReviewTrack::RobotEncoders)
                                    : episode_->track(ReviewTrack::RobotEncoders);
  trace_source_.setTracks(episode_->track(ReviewTrack::HumanEncoders), robot);
  updateDiscrepancy();
  resetTraces();
}

void ReviewPanel::updateDiscrepancy() {
  const JointTrack* human = episode_ ? episode_->track(ReviewTrack::HumanEncoders) : nullptr;
  const JointTrack* robot = replay_    ? replay_->track(ReviewTrack::RobotEncoders)
                            : episode_ ? episode_->track(ReviewTrack::RobotEncoders)
                                       : nullptr;
  if (human == nullptr || robot == nullptr) {
    discrepancy_->clearSeries(
        tr("No discrepancy: the episode lacks the human or the robot encoder stream"));
    return;
  }
  DiscrepancySeries s =
      discrepancy_series(*human, *robot, episode_->duration_ns(), kDiscrepancyBinNs);
  const QString against = replay_ ? tr("replay %1").arg(QString::fromStdString(replay_->uid()))
                                  : tr("this episode's robot unit");
  const QString caption = tr("|human \u2212 robot| vs %1   \u00B7   RMS over the episode %2 rad")
                              .arg(against)
                              .arg(double(s.overall_rms_rad), 0, 'f', 3);
  discrepancy_->setSeries(std::move(s), episode_->duration_ns(), caption);
}

void ReviewPanel::resetTraces() {
  // The view keeps what it pulled and appends only newer rows; after a jump
  // back, or a new robot side, it has to start over.
  traces_->setSource(&trace_source_);
  traces_now_ns_ = playhead_ns_;
}

void ReviewPanel::seek(std::int64_t t_ns) {
  if (!episode_) return;
  QElapsedTimer clock;
  clock.start();
  t_ns = std::clamp<std::int64_t>(t_ns, 0, episode_->duration_ns());
  const bool moved = t_ns != playhead_ns_;
  const bool backwards = t_ns < traces_now_ns_ || t_ns - traces_now_ns_ > kTraceWindowNs;
  playhead_ns_ = t_ns;
  trace_source_.setPlayheadNs(t_ns);
  if (backwards) {
    resetTraces();  // refreshes too
  } else {
    traces_->refresh();
    traces_now_ns_ = t_ns;
  }
  timeline_->setPlayheadNs(t_ns);
  discrepancy_->setPlayheadNs(t_ns);
  updateFrame();
  updateLabels();
  last_seek_ms_ = double(clock.nsecsElapsed()) * 1e-6;
  if (moved) emit playheadChanged(t_ns);
}

void ReviewPanel::updateFrame() {
  const auto index = episode_->frame_at(playhead_ns_);
  const auto& frames = episode_->frames();
  FrameStats stats;
  if (frames.size() >= 2) {
    const double span_s = double(frames.back().t_ns - frames.front().t_ns) * 1e-9;
    stats.measured_fps = span_s > 0 ? double(frames.size() - 1) / span_s : 0.0;
    stats.frames_received = frames.size();
    const std::int64_t expected = frames.back().frame_index - frames.front().frame_index + 1;
    stats.frames_dropped = static_cast<std::uint64_t>(
        std::max<std::int64_t>(0, expected - std::int64_t(frames.size())));
  }
  if (!index || !episode_->has_video()) {
    frame_->setStats(stats);
    return;
  }
  // How long the shown frame has been on screen at the playhead: a gap in the
  // camera stream reads "no data for ..." exactly as it did live.
  stats.frame_age_ns = std::max<std::int64_t>(0, playhead_ns_ - frames[*index].t_ns);
  if (shown_frame_ == index) {
    frame_->setStats(stats);
    return;
  }
  try {
    DecodedFrame f = episode_->decode_frame(*index);
    auto pixels = std::make_shared<const std::vector<std::uint8_t>>(std::move(f.bgr));
    frame_->setFrame(FisheyeView::imageFromBgr24(pixels, f.width, f.height), stats);
    shown_frame_ = index;
  } catch (const Error& e) {
    frame_->setStats(stats);
    showMessage(tr("Frame %1: %2").arg(*index).arg(QString::fromStdString(e.what())), true);
  }
}

void ReviewPanel::updateLabels() {
  if (!episode_) {
    time_label_->setText(tr("\u2014"));
    trim_label_->setText(QString());
    return;
  }
  time_label_->setText(
      tr("%1 / %2 s").arg(seconds_text(playhead_ns_), seconds_text(episode_->duration_ns())));
  const TrimSpan t = episode_->trim();
  if (!t.trimmed()) {
    trim_label_->setText(tr("untrimmed"));
  } else {
    const TimeSpan kept = episode_->trimmed_span();
    trim_label_->setToolTip(tr("keeps %1 s").arg(seconds_text(kept.length_ns())));
    trim_label_->setText(tr("trim %1 \u2013 %2 s")
                             .arg(t.in_ns ? seconds_text(*t.in_ns) : tr("start"),
                                  t.out_ns ? seconds_text(*t.out_ns) : tr("end")));
  }
  play_button_->setText(playing_ ? tr("\u23F8 Pause") : tr("\u25B6 Play"));
}

void ReviewPanel::play() {
  if (!episode_ || playing_) return;
  const TimeSpan kept = episode_->trimmed_span();
  // Play what the trim keeps: from its start when outside it or at its end.
  if (playhead_ns_ < kept.begin_ns || playhead_ns_ >= kept.end_ns - 1) seek(kept.begin_ns);
  playing_ = true;
  play_origin_ns_ = playhead_ns_;
  play_clock_.start();
  play_timer_->start();
  updateLabels();
}

void ReviewPanel::pause() {
  if (!playing_) return;
  playing_ = false;
  play_timer_->stop();
  updateLabels();
}

void ReviewPanel::togglePlay() {
  playing_ ? pause() : play();
}

void ReviewPanel::setSpeed(double speed) {
  speed = std::clamp(speed, kSpeeds[0], kSpeeds[std::size(kSpeeds) - 1]);
  if (playing_) {  // keep the playhead continuous across the change
    play_origin_ns_ = playhead_ns_;
    play_clock_.restart();
  }
  speed_ = speed;
  for (int i = 0; i < speed_box_->count(); ++i) {
    if (std::abs(speed_box_->itemData(i).toDouble() - speed) < 1e-9) speed_box_->setCurrentIndex(i);
  }
  updateLabels();
}

void ReviewPanel::tick() {
  if (!playing_ || !episode_) return;
  const std::int64_t end = episode_->trimmed_span().end_ns;
  const auto t =
      play_origin_ns_ + static_cast<std::int64_t>(double(play_clock_.nsecsElapsed()) * speed_);
  if (t >= end) {
    seek(end);
    pause();
    return;
  }
  seek(t);
}

void ReviewPanel::stepFrames(int frames) {
  if (!episode_ || episode_->frames().empty()) return;
  pause();
  const auto& f = episode_->frames();
  const auto now = episode_->frame_at(playhead_ns_).value_or(0);
  const auto target =
      std::clamp<std::int64_t>(std::int64_t(now) + frames, 0, std::int64_t(f.size()) - 1);
  seek(std::max<std::int64_t>(0, f[static_cast<std::size_t>(target)].t_ns));
}

}  // namespace seedumi
