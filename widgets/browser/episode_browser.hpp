#pragma once
// The episode browser: the catalog as a table with filters (task, kind,
// status, label, dates, free text, the bin), sorting, and the actions Open,
// label success / failure / clear, edit note, discard, restore and paired
// replay of the selected human demos on the robot (with progress and Cancel).
// Another process (seedumi record) may add episodes at any time, so the table
// refreshes itself every few seconds while visible, and on F5.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <QWidget>

#include "widgets/browser/episode_backend.hpp"
#include "widgets/browser/episode_filter_proxy.hpp"

class QAction;
class QCheckBox;
class QComboBox;
class QDateEdit;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QTimer;

namespace seedumi {

class EpisodeExportsLine;
class EpisodeTableModel;
class EpisodeTableView;

enum class BrowserAction : std::uint8_t {
  Open = 0,
  LabelSuccess,
  LabelFailure,
  ClearLabel,
  EditNote,
  Discard,
  Restore,
  Replay,
  Refresh,
};
inline constexpr std::size_t kBrowserActionCount = 9;

enum class MessageLevel : std::uint8_t { Info = 0, Error };

class EpisodeBrowser : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kDefaultRefreshIntervalMs = 2000;
  // Asked before the robot moves; returns whether to go ahead. Injectable so
  // tests answer without a modal dialog.
  using ConfirmFn = std::function<bool(const QString& question)>;

  explicit EpisodeBrowser(EpisodeCatalogBackend& backend, QWidget* parent = nullptr);
  ~EpisodeBrowser() override;

  // nullptr (the default): paired replay is unavailable and says so.
  void setReplayLauncher(ReplayLauncher* launcher);
  void setConfirmation(ConfirmFn confirm);
  // 0: refresh only on demand (F5, after this panel's own changes).
  void setRefreshIntervalMs(int interval_ms);

  QAction* action(BrowserAction which) const;
  EpisodeTableModel* model() const { return model_; }
  EpisodeFilterProxy* proxy() const { return proxy_; }
  EpisodeTableView* table() const { return table_; }
  // Uids of the selected rows, in the order shown.
  std::vector<std::string> selectedUids() const;
  // Selects these rows (the ones currently shown); the first becomes current.
  void selectUids(const std::vector<std::string>& uids);
  // Uids of the rows shown, in the order shown.
  std::vector<std::string> shownUids() const;
  QString messageText() const;
  MessageLevel messageLevel() const { return message_level_; }
  bool replayRunning() const { return replay_running_; }

 public slots:
  void refresh();
  void openCurrent();
  void labelSelected(std::optional<bool> success);
  void editNoteOfCurrent();
  void discardSelected();
  void restoreSelected();
  void replaySelected();
  void cancelReplay();

 signals:
  // The review panel opens the episode (connected by the main window).
  void openRequested(const QString& uid);
  // After this panel changed the catalog (label, note, bin).
  void episodesChanged();

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  void buildFilters();
  void buildActions();
  void applyFilter();
  void reloadTasks();
  void updateActions();
  void updateCount();
  void updateExportsLine();
  void showMessage(MessageLevel level, const QString& text);
  // Runs `change` for each uid, keeps going past failures, then refreshes and reports.
  void applyToSelected(const QString& verb, const std::function<void(const std::string&)>& change);
  void writeNote(const QString& uid, const QString& notes);
  void onReplayProgress(const ReplayProgress& progress);
  void onReplayFinished(const ReplayOutcome& outcome);

  EpisodeCatalogBackend& backend_;
  ReplayLauncher* launcher_ = nullptr;
  ConfirmFn confirm_;
  EpisodeTableModel* model_ = nullptr;
  EpisodeFilterProxy* proxy_ = nullptr;
  EpisodeTableView* table_ = nullptr;
  std::vector<QAction*> actions_;

  QLineEdit* search_ = nullptr;
  QComboBox* task_ = nullptr;
  QComboBox* kind_ = nullptr;
  QComboBox* status_ = nullptr;
  QComboBox* label_ = nullptr;
  QCheckBox* dates_ = nullptr;
  QDateEdit* date_from_ = nullptr;
  QDateEdit* date_to_ = nullptr;
  QCheckBox* show_discarded_ = nullptr;
  QLabel* count_ = nullptr;
  EpisodeExportsLine* exports_line_ = nullptr;
  QLabel* message_ = nullptr;
  MessageLevel message_level_ = MessageLevel::Info;

  QWidget* replay_row_ = nullptr;
  QLabel* replay_status_ = nullptr;
  QProgressBar* replay_progress_ = nullptr;
  QPushButton* replay_cancel_ = nullptr;
  bool replay_running_ = false;
  std::size_t replay_total_ = 0;

  QTimer* refresh_timer_ = nullptr;
  bool columns_fitted_ = false;
};

}  // namespace seedumi
