#pragma once
// The operator's collection loop: pick task, object and operator; start
// (button, Space or a foot pedal that types Space) after an optional 3-2-1
// countdown; stop; label the episode success (S) or failure (F); discard the
// last one (Del) or re-record it. Shows the episode counter, the elapsed time
// of the episode in progress and the collection throughput: successful
// demonstrations per 30 minutes of session time (the paper's F3 measure).
// With a sim rig: the sim task (none / spray / ball / wipe) and the collection
// method (human demo / teleoperation through a validated P- or P+ mapping, the
// sim's ideal mapping only as a labelled debug choice); the task's randomised
// start; the detector's verdict after each episode (it labels the episode, S/F
// still override); a throughput counter per method; and in teleoperation an
// E-STOP (button and F12, always active) and a Resume that is enabled only
// after the human stream was lost.
#include <array>
#include <cstdint>
#include <exception>
#include <functional>
#include <optional>
#include <vector>

#include <QWidget>

#include "widgets/session_backend.hpp"

class QComboBox;
class QFormLayout;
class QVBoxLayout;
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
  static constexpr int kMethodCount = 2;

  explicit SessionPanel(SessionBackend& backend, QWidget* parent = nullptr);

  void setClock(Clock clock);
  void setCountdownSeconds(int seconds);  // 0: start at once
  int countdownSeconds() const;
  void setOperatorName(const QString& name);
  // Re-reads tasks and objects from the backend, keeping the current choice when it still exists.
  void reloadChoices();
  // Re-reads the sim tasks and mappings from the backend, and the setup it runs now.
  void reloadSetupChoices();
  // Selects and applies a setup as if the operator had picked it (scripts, tests).
  void chooseSetup(const SessionSetup& setup);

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

  // The setup chosen in the panel; applying it (on every change while idle) asks the backend to
  // rebuild the rig, and a refusal puts the previous choice back with the reason shown.
  SessionSetup setup() const { return applied_; }
  // Successes of episodes recorded with `method` per 30 min of the wall time during which that
  // method was selected (from the session's first start on); 0 before any such time.
  double methodThroughputPer30Min(CollectionMethod method) const;
  double methodElapsedS(CollectionMethod method) const;
  int methodSuccessCount(CollectionMethod method) const;
  QString methodThroughputText() const;
  QString taskStartText() const;
  QString verdictText() const;
  QString teleopStateText() const;
  bool resumeEnabled() const;
  // Polls the backend (task start, end of the task's script, teleop state); the panel does this
  // on its own timer, tests call it directly.
  void pollBackend();

 public slots:
  void toggleStartStop();  // Space
  void requestStart();     // begins the countdown (or starts when it is 0)
  void requestStop();      // stops the episode, or cancels a countdown
  void labelLast(bool success);
  void discardLast();    // Del; while recording: stop and discard
  void reRecord();       // discard the last episode and start a new one with the same choices
  void emergencyStop();  // F12 and the E-STOP button: the backend's estop(), at once
  void resumeTeleop();   // after a human-stream loss only

 signals:
  void stateChanged(seedumi::SessionPanel::State state);
  void episodeStarted(const QString& uid);
  void episodeStopped(const seedumi::SessionEpisodeResult& result);
  void episodeLabelled(const QString& uid, bool success);
  void episodeDiscarded(const QString& uid);
  void failed(const QString& message);
  // The backend took a new setup (the rig was rebuilt): what names the rig elsewhere (the
  // status line, the fisheye's lens) should be read again.
  void setupApplied(const seedumi::SessionSetup& setup);

 private:
  struct Episode {
    QString uid;
    double duration_s = 0.0;
    QString status;
    std::optional<bool> success;
    bool discarded = false;
    CollectionMethod method = CollectionMethod::HumanDemo;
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
  void buildSetupUi(QFormLayout* form);   // the sim task row
  void buildMethodUi(QFormLayout* form);  // method and mapping rows
  void buildTeleopUi(QVBoxLayout* layout);
  void applySetupFromCombos();
  void selectSetupInCombos(const SessionSetup& setup);
  void chargeMethodTime();  // adds the time since the last charge to the selected method
  void refreshTeleop();
  // The Task and Object pickers show what the sim task records as; on a sim task the catalog
  // Task row is hidden (the sim task is the one Task control), and shown as "Records as"
  // without one.
  void followSimTask();

  SessionBackend& backend_;
  Clock clock_;
  State state_ = State::Idle;
  int countdown_left_ = 0;
  std::int64_t episode_started_ns_ = 0;
  std::optional<std::int64_t> session_started_ns_;
  std::vector<Episode> episodes_;
  std::optional<SessionEpisodeResult> last_result_;
  SessionSetup applied_;
  std::array<double, kMethodCount> method_elapsed_s_{};
  std::int64_t method_charged_ns_ = 0;
  TeleopLinkState teleop_state_ = TeleopLinkState::Off;

  QFormLayout* form_ = nullptr;
  QLabel* task_label_ = nullptr;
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
  QTimer* poll_timer_ = nullptr;
  QComboBox* sim_task_ = nullptr;
  QComboBox* method_ = nullptr;
  QComboBox* mapping_ = nullptr;
  QLabel* mapping_label_ = nullptr;
  QLabel* task_start_ = nullptr;
  QLabel* verdict_ = nullptr;
  QLabel* method_throughput_ = nullptr;
  QWidget* teleop_box_ = nullptr;
  QPushButton* estop_ = nullptr;
  QPushButton* resume_ = nullptr;
  QLabel* teleop_state_label_ = nullptr;
  std::vector<SessionChoice> sim_task_choices_;
  bool applying_ = false;
};

// Inline so both of the panel's source files can use it.
template <typename F>
inline bool SessionPanel::attempt(const QString& what, F&& action) {
  try {
    action();
    return true;
  } catch (const std::exception& e) {
    const QString text = tr("%1 failed: %2").arg(what, QString::fromUtf8(e.what()));
    showMessage(text, true);
    emit failed(text);
    return false;
  }
}

}  // namespace seedumi
