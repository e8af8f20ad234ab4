#pragma once
// The operator's collection loop: pick task, object and operator; start
// (button, Space or a foot pedal that types Space) after an optional 3-2-1
// countdown; stop; label the episode success (S) or failure (F); discard the
// last one (Del) or re-record it. Shows the episode counter, the elapsed time
// of the episode in progress and the collection throughput: successful
// demonstrations per 30 minutes of session time (the paper's F3 measure).
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <QWidget>

#include "widgets/session_backend.hpp"

class QComboBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTimer;

namespace seedumi {

class SessionPanel : public QWidget {
  Q_OBJECT
 public:
  enum class State : std::uint8_t { Idle = 0, CountingDown, Recording };
  // Monotonic nanoseconds; injectable so tests control session time.
  using Clock = std::function<std::int64_t()>;
  static constexpr double kThroughputWindowS = 30.0 * 60.0;

  explicit SessionPanel(SessionBackend& backend, QWidget* parent = nullptr);

  void setClock(Clock clock);
  void setCountdownSeconds(int seconds);  // 0: start at once
  int countdownSeconds() const;
  void setOperatorName(const QString& name);
  // Re-reads tasks and objects from the backend, keeping the current choice when it still exists.
  void reloadChoices();

  State state() const { return state_; }
  int episodeCount() const;  // recorded this session and not discarded
  int successCount() const;
  int failureCount() const;
  // Successful demonstrations per 30 minutes of session time, extrapolated
  // from the time since the session's first start; 0 before that.
  double throughputPer30Min() const;
  double sessionElapsedS() const;
  std::optional<QString> lastEpisodeUid() const;
  std::optional<bool> lastEpisodeSuccess() const;
  std::optional<SessionEpisodeResult> lastResult() const { return last_result_; }
  QString statusText() const;
  QString messageText() const;
  QString throughputText() const;

 public slots:
  void toggleStartStop();  // Space
  void requestStart();     // begins the countdown (or starts when it is 0)
  void requestStop();      // stops the episode, or cancels a countdown
  void labelLast(bool success);
  void discardLast();  // Del; while recording: stop and discard
  void reRecord();     // discard the last episode and start a new one with the same choices

 signals:
  void stateChanged(seedumi::SessionPanel::State state);
  void episodeStarted(const QString& uid);
  void episodeStopped(const seedumi::SessionEpisodeResult& result);
  void episodeLabelled(const QString& uid, bool success);
  void episodeDiscarded(const QString& uid);
  void failed(const QString& message);

 private:
  struct Episode {
    QString uid;
    double duration_s = 0.0;
    QString status;
    std::optional<bool> success;
    bool discarded = false;
  };

  void buildUi();
  void countdownTick();
  void startNow();
  void setState(State state);
  void refreshDisplay();
  void showMessage(const QString& text, bool is_error);
  Episode* lastEpisode();
  const Episode* lastEpisode() const;
  std::int64_t now_ns() const { return clock_(); }
  template <typename F>
  bool attempt(const QString& what, F&& action);

  SessionBackend& backend_;
  Clock clock_;
  State state_ = State::Idle;
  int countdown_left_ = 0;
  std::int64_t episode_started_ns_ = 0;
  std::optional<std::int64_t> session_started_ns_;
  std::vector<Episode> episodes_;
  std::optional<SessionEpisodeResult> last_result_;

  QComboBox* task_ = nullptr;
  QComboBox* object_ = nullptr;
  QLineEdit* operator_ = nullptr;
  QSpinBox* countdown_ = nullptr;
  QLabel* status_ = nullptr;
  QPushButton* start_ = nullptr;
  QPushButton* stop_ = nullptr;
  QPushButton* discard_ = nullptr;
  QPushButton* rerecord_ = nullptr;
  QPushButton* success_ = nullptr;
  QPushButton* failure_ = nullptr;
  QLabel* last_ = nullptr;
  QLabel* counters_ = nullptr;
  QLabel* throughput_ = nullptr;
  QLabel* message_ = nullptr;
  QTimer* countdown_timer_ = nullptr;
  QTimer* elapsed_timer_ = nullptr;
};

}  // namespace seedumi
