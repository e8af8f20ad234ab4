#pragma once
// Reviewing one episode: one timeline scrubs the traces, the fisheye frame and
// (through playheadChanged / jointsAt) the 3D hand together; play, pause and
// speed; markers (the operator's, recorded in the episode, and the
// reviewers', kept in the catalog); non-destructive trims and marker edits
// on one undo stack, each written to the catalog at once; and, for a human demo with robot replays
// in the catalog, the replay's robot trace overlaid with the discrepancy plotted under it.
//
// Keys while the panel (or a view inside it) has focus: Space play/pause,
// I / O in / out at the playhead, M marker, Shift+M or Delete removes the
// catalog marker at the playhead, [ ] previous / next marker,
// Left / Right one frame, Home / End, Ctrl+Z / Ctrl+Shift+Z undo / redo.
// Space belongs to the review while it has focus; elsewhere in the studio
// it keeps starting and stopping recordings.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <QElapsedTimer>
#include <QString>
#include <QWidget>

#include "core/review/review_catalog.hpp"
#include "core/review/review_episode.hpp"
#include "widgets/review/review_trace_source.hpp"

class QComboBox;
class QLabel;
class QTimer;
class QToolButton;
class QUndoStack;

namespace seedumi {

class DiscrepancyPlot;
struct MarkerOps;
class FisheyeView;
class ReviewTimeline;
class TraceView;

class ReviewPanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kPlayIntervalMs = 33;
  static constexpr std::int64_t kDiscrepancyBinNs = 50'000'000;  // 50 ms
  static constexpr std::int64_t kTraceWindowNs = 10'000'000'000;
  static constexpr double kSpeeds[] = {0.25, 0.5, 1.0, 2.0, 4.0};
  // "The marker at the playhead" for removal: the nearest catalog marker
  // within this distance ([ and ] land exactly on one).
  static constexpr std::int64_t kMarkerPickNs = 100'000'000;

  // The catalog is not owned and may be null until setCatalog.
  explicit ReviewPanel(ReviewCatalog* catalog, QWidget* parent = nullptr);
  ~ReviewPanel() override;
  void setCatalog(ReviewCatalog* catalog);

  // Hooks for views that follow the playhead (the 3D hand) and for tests.
  const ReviewEpisode* episode() const { return episode_.get(); }
  const ReviewEpisode* replay() const { return replay_.get(); }
  QString episodeUid() const;
  std::optional<JointVector> jointsAt(ReviewTrack track, std::int64_t t_ns) const;
  std::int64_t playheadNs() const { return playhead_ns_; }
  bool playing() const { return playing_; }
  double speed() const { return speed_; }
  TrimSpan trim() const;
  // Every marker on the timeline (recorded and catalog), in time order.
  const std::vector<std::int64_t>& markersNs() const { return markers_ns_; }
  // The catalog's markers of this episode, in time order, as last written.
  const std::vector<EpisodeMarker>& catalogMarkers() const { return catalog_markers_; }
  // Index into episode()->frames() of the frame on screen.
  std::optional<std::size_t> shownFrame() const { return shown_frame_; }
  double lastSeekMs() const {
    return last_seek_ms_;
  }  // playhead move + frame decode + repaint requests
  double lastOpenMs() const { return last_open_ms_; }
  QString message() const;  // the last error or note shown to the user

  QUndoStack* undoStack() const { return undo_; }
  ReviewTimeline* timeline() const { return timeline_; }
  TraceView* traceView() const { return traces_; }
  FisheyeView* frameView() const { return frame_; }
  DiscrepancyPlot* discrepancyPlot() const { return discrepancy_; }
  QComboBox* replayChooser() const { return replay_box_; }

 public slots:
  // Loads the episode from the catalog (uid as the browser's openRequested
  // gives it). On failure the previous episode stays and the message says why.
  bool openEpisode(const QString& uid);
  void seek(std::int64_t t_ns);
  void play();
  void pause();
  void togglePlay();
  void setSpeed(double speed);
  void stepFrames(int frames);
  void setInAtPlayhead();
  void setOutAtPlayhead();
  void clearTrim();
  void addMarkerAtPlayhead();
  void removeMarkerAtPlayhead();
  void jumpToNextMarker();
  void jumpToPreviousMarker();
  // 0: this episode's own robot-worn unit; 1..n: the n-th replay.
  void selectRobotSide(int index);

 signals:
  void playheadChanged(qint64 t_ns);
  void episodeOpened(const QString& uid);
  void trimChanged(const QString& uid);
  void errorOccurred(const QString& message);

 protected:
  bool event(QEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  void buildUi();
  void tick();
  void showMessage(const QString& text, bool error);
  void applyTrim(const TrimSpan& trim);
  // The catalog write of a marker command's step; on refusal, a message.
  std::optional<std::int64_t> putCatalogMarker(std::int64_t t_ns, const std::string& label);
  bool takeCatalogMarker(std::int64_t marker_id);
  MarkerOps markerOps();
  void updateMarkers();  // markers_ns_ and the timeline from both sources
  void pushTrim(const TrimSpan& next, const QString& text);
  void updateFrame();
  void updateLabels();
  void updateDiscrepancy();
  void resetTraces();

  ReviewCatalog* catalog_ = nullptr;
  std::unique_ptr<ReviewEpisode> episode_;
  std::unique_ptr<ReviewEpisode> replay_;
  std::vector<QString> replay_uids_;
  ReviewTraceSource trace_source_;
  std::int64_t playhead_ns_ = 0;
  std::int64_t traces_now_ns_ = 0;  // the playhead the trace view last pulled to
  bool playing_ = false;
  double speed_ = 1.0;
  QElapsedTimer play_clock_;
  std::int64_t play_origin_ns_ = 0;
  std::vector<std::int64_t> recorded_marks_ns_;
  std::vector<EpisodeMarker> catalog_markers_;
  std::vector<std::int64_t> markers_ns_;
  std::optional<std::size_t> shown_frame_;
  double last_seek_ms_ = 0.0;
  double last_open_ms_ = 0.0;

  QUndoStack* undo_ = nullptr;
  QTimer* play_timer_ = nullptr;
  QLabel* title_ = nullptr;
  QLabel* time_label_ = nullptr;
  QLabel* trim_label_ = nullptr;
  QLabel* message_ = nullptr;
  QToolButton* play_button_ = nullptr;
  QComboBox* speed_box_ = nullptr;
  QComboBox* replay_box_ = nullptr;
  TraceView* traces_ = nullptr;
  FisheyeView* frame_ = nullptr;
  DiscrepancyPlot* discrepancy_ = nullptr;
  ReviewTimeline* timeline_ = nullptr;
};

}  // namespace seedumi
