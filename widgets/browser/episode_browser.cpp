#include "widgets/browser/episode_browser.hpp"

#include <algorithm>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QDateEdit>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMessageBox>
#include <QPointer>
#include <QProgressBar>
#include <QPushButton>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>

#include "core/errors.hpp"
#include "widgets/browser/episode_exports_line.hpp"
#include "widgets/browser/episode_table_model.hpp"
#include "widgets/browser/episode_table_view.hpp"

namespace seedumi {
namespace {

QString q(const std::string& s) {
  return QString::fromStdString(s);
}

// English plurals without a translator (tr's %n needs one to say "episodes").
QString count_of(std::size_t n, const char* one, const char* many) {
  return QStringLiteral("%1 %2").arg(n).arg(
      QCoreApplication::translate("seedumi::EpisodeBrowser", n == 1 ? one : many));
}

TimeNs start_of_local_day_ns(const QDate& date) {
  return TimeNs(date.startOfDay().toMSecsSinceEpoch()) * 1'000'000;
}

bool replayable(const EpisodeRecord& e) {
  return e.kind == EpisodeKind::HumanDemo &&
         (e.status == EpisodeStatus::Complete || e.status == EpisodeStatus::Recovered);
}

}  // namespace

EpisodeBrowser::EpisodeBrowser(EpisodeCatalogBackend& backend, QWidget* parent)
    : QWidget(parent), backend_(backend) {
  model_ = new EpisodeTableModel(this);
  proxy_ = new EpisodeFilterProxy(this);
  proxy_->setSourceModel(model_);
  connect(model_, &EpisodeTableModel::noteEditRequested, this, &EpisodeBrowser::writeNote);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(3);
  buildFilters();

  table_ = new EpisodeTableView(this);
  table_->setObjectName(QStringLiteral("episode_table"));
  table_->setModel(proxy_);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  // Double-click opens the episode; notes are edited with N or F2.
  table_->setEditTriggers(QAbstractItemView::EditKeyPressed);
  table_->setSortingEnabled(true);
  table_->sortByColumn(EpisodeTableModel::kStarted, Qt::DescendingOrder);
  table_->setAlternatingRowColors(true);
  table_->setWordWrap(false);
  table_->verticalHeader()->hide();
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Interactive);
  table_->setContextMenuPolicy(Qt::CustomContextMenu);
  layout->addWidget(table_, 1);

  buildActions();

  auto* buttons = new QHBoxLayout;
  buttons->setSpacing(2);
  const auto button = [&](BrowserAction which, const char* name) {
    auto* b = new QToolButton(this);
    b->setObjectName(QLatin1String(name));
    b->setDefaultAction(action(which));
    b->setToolButtonStyle(Qt::ToolButtonTextOnly);
    buttons->addWidget(b);
  };
  button(BrowserAction::Open, "button_open");
  button(BrowserAction::LabelSuccess, "button_success");
  button(BrowserAction::LabelFailure, "button_failure");
  button(BrowserAction::ClearLabel, "button_clear_label");
  button(BrowserAction::EditNote, "button_note");
  button(BrowserAction::Discard, "button_discard");
  button(BrowserAction::Restore, "button_restore");
  button(BrowserAction::Replay, "button_replay");
  buttons->addStretch(1);
  count_ = new QLabel(this);
  count_->setObjectName(QStringLiteral("episode_count"));
  buttons->addWidget(count_);
  button(BrowserAction::Refresh, "button_refresh");
  layout->addLayout(buttons);

  exports_line_ = new EpisodeExportsLine(this);
  layout->addWidget(exports_line_);

  replay_row_ = new QWidget(this);
  auto* replay = new QHBoxLayout(replay_row_);
  replay->setContentsMargins(0, 0, 0, 0);
  replay_status_ = new QLabel(replay_row_);
  replay_status_->setObjectName(QStringLiteral("replay_status"));
  replay_progress_ = new QProgressBar(replay_row_);
  replay_progress_->setObjectName(QStringLiteral("replay_progress"));
  replay_progress_->setRange(0, 1000);
  replay_progress_->setTextVisible(false);
  replay_cancel_ = new QPushButton(tr("Cancel replay"), replay_row_);
  replay_cancel_->setObjectName(QStringLiteral("replay_cancel"));
  connect(replay_cancel_, &QPushButton::clicked, this, &EpisodeBrowser::cancelReplay);
  replay->addWidget(replay_status_, 2);
  replay->addWidget(replay_progress_, 3);
  replay->addWidget(replay_cancel_);
  replay_row_->hide();
  layout->addWidget(replay_row_);

  message_ = new QLabel(this);
  message_->setObjectName(QStringLiteral("browser_message"));
  message_->setWordWrap(true);
  message_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(message_);

  connect(table_, &QAbstractItemView::doubleClicked, this, [this] { openCurrent(); });
  connect(table_, &QWidget::customContextMenuRequested, this, [this](const QPoint& at) {
    QMenu menu(this);
    for (BrowserAction a :
         {BrowserAction::Open, BrowserAction::LabelSuccess, BrowserAction::LabelFailure,
          BrowserAction::ClearLabel, BrowserAction::EditNote, BrowserAction::Discard,
          BrowserAction::Restore, BrowserAction::Replay}) {
      menu.addAction(action(a));
      if (a == BrowserAction::Open || a == BrowserAction::EditNote) menu.addSeparator();
    }
    menu.exec(table_->viewport()->mapToGlobal(at));
  });
  connect(table_->selectionModel(), &QItemSelectionModel::selectionChanged, this,
          &EpisodeBrowser::updateActions);
  connect(table_->selectionModel(), &QItemSelectionModel::currentChanged, this,
          &EpisodeBrowser::updateActions);
  connect(table_->selectionModel(), &QItemSelectionModel::currentChanged, this,
          &EpisodeBrowser::updateExportsLine);
  connect(proxy_, &QAbstractItemModel::rowsInserted, this, &EpisodeBrowser::updateCount);
  connect(proxy_, &QAbstractItemModel::rowsRemoved, this, &EpisodeBrowser::updateCount);
  connect(proxy_, &QAbstractItemModel::modelReset, this, &EpisodeBrowser::updateCount);
  connect(proxy_, &QAbstractItemModel::layoutChanged, this, &EpisodeBrowser::updateCount);

  refresh_timer_ = new QTimer(this);
  connect(refresh_timer_, &QTimer::timeout, this, [this] {
    // Not while hidden (nobody looks) or while a note is being typed (a row
    // change under the editor would drop the text).
    if (isVisible() && !table_->editing()) refresh();
  });
  setRefreshIntervalMs(kDefaultRefreshIntervalMs);

  reloadTasks();
  refresh();
}

EpisodeBrowser::~EpisodeBrowser() {
  // The robot should not keep replaying for a panel that is gone.
  if (launcher_ != nullptr && replay_running_) launcher_->cancel();
}

void EpisodeBrowser::buildFilters() {
  auto* row = new QHBoxLayout;
  row->setSpacing(4);
  search_ = new QLineEdit(this);
  search_->setObjectName(QStringLiteral("search"));
  search_->setPlaceholderText(tr("Search uid, notes, operator\u2026"));
  search_->setClearButtonEnabled(true);
  row->addWidget(search_, 2);

  const auto combo = [&](const char* name, const QString& tip) {
    auto* c = new QComboBox(this);
    c->setObjectName(QLatin1String(name));
    c->setToolTip(tip);
    c->setSizeAdjustPolicy(QComboBox::AdjustToContents);
    row->addWidget(c);
    return c;
  };
  task_ = combo("filter_task", tr("Task"));
  task_->addItem(tr("any task"));
  kind_ = combo("filter_kind", tr("Kind"));
  kind_->addItem(tr("any kind"), -1);
  for (std::size_t k = 0; k < kEpisodeKindCount; ++k) {
    kind_->addItem(EpisodeTableModel::kindText(static_cast<EpisodeKind>(k)), int(k));
  }
  status_ = combo("filter_status", tr("Status"));
  status_->addItem(tr("any status"), -1);
  for (EpisodeStatus s : {EpisodeStatus::Complete, EpisodeStatus::Recovered,
                          EpisodeStatus::Recording, EpisodeStatus::Discarded}) {
    status_->addItem(q(std::string(episode_status_name(s))), int(s));
  }
  label_ = combo("filter_label", tr("Success label"));
  label_->addItem(tr("any label"), int(SuccessFilter::Any));
  label_->addItem(tr("success"), int(SuccessFilter::Success));
  label_->addItem(tr("failure"), int(SuccessFilter::Failure));
  label_->addItem(tr("unlabelled"), int(SuccessFilter::Unlabelled));

  dates_ = new QCheckBox(tr("From"), this);
  dates_->setObjectName(QStringLiteral("filter_dates"));
  date_from_ = new QDateEdit(QDate::currentDate().addDays(-7), this);
  date_from_->setObjectName(QStringLiteral("date_from"));
  date_to_ = new QDateEdit(QDate::currentDate(), this);
  date_to_->setObjectName(QStringLiteral("date_to"));
  for (QDateEdit* d : {date_from_, date_to_}) {
    d->setCalendarPopup(true);
    d->setDisplayFormat(QStringLiteral("yyyy-MM-dd"));
    d->setEnabled(false);
  }
  row->addWidget(dates_);
  row->addWidget(date_from_);
  row->addWidget(new QLabel(tr("to"), this));
  row->addWidget(date_to_);
  show_discarded_ = new QCheckBox(tr("Bin"), this);
  show_discarded_->setObjectName(QStringLiteral("show_discarded"));
  show_discarded_->setToolTip(tr("Show discarded episodes too"));
  row->addWidget(show_discarded_);
  static_cast<QVBoxLayout*>(layout())->addLayout(row);

  connect(search_, &QLineEdit::textChanged, this, &EpisodeBrowser::applyFilter);
  for (QComboBox* c : {task_, kind_, status_, label_}) {
    connect(c, &QComboBox::currentIndexChanged, this, &EpisodeBrowser::applyFilter);
  }
  connect(dates_, &QCheckBox::toggled, this, [this](bool on) {
    date_from_->setEnabled(on);
    date_to_->setEnabled(on);
    applyFilter();
  });
  connect(date_from_, &QDateEdit::dateChanged, this, &EpisodeBrowser::applyFilter);
  connect(date_to_, &QDateEdit::dateChanged, this, &EpisodeBrowser::applyFilter);
  connect(show_discarded_, &QCheckBox::toggled, this, &EpisodeBrowser::applyFilter);
}

void EpisodeBrowser::buildActions() {
  actions_.resize(kBrowserActionCount);
  const auto make = [&](BrowserAction which, const QString& text, const QString& tip,
                        QList<QKeySequence> keys, auto slot) {
    auto* a = new QAction(text, this);
    a->setToolTip(tip);
    a->setShortcuts(keys);
    // Widget context on the table: see EpisodeTableView for why plain letters are safe here.
    a->setShortcutContext(Qt::WidgetShortcut);
    connect(a, &QAction::triggered, this, slot);
    table_->addAction(a);
    actions_[static_cast<std::size_t>(which)] = a;
  };
  make(BrowserAction::Open, tr("Open"), tr("Open the episode in the review panel (Enter)"),
       {QKeySequence(Qt::Key_Return), QKeySequence(Qt::Key_Enter)}, [this] { openCurrent(); });
  make(BrowserAction::LabelSuccess, tr("Success"), tr("Label the selected episodes a success (S)"),
       {QKeySequence(Qt::Key_S)}, [this] { labelSelected(true); });
  make(BrowserAction::LabelFailure, tr("Failure"), tr("Label the selected episodes a failure (F)"),
       {QKeySequence(Qt::Key_F)}, [this] { labelSelected(false); });
  make(BrowserAction::ClearLabel, tr("Unlabel"), tr("Clear the success label (U)"),
       {QKeySequence(Qt::Key_U)}, [this] { labelSelected(std::nullopt); });
  make(BrowserAction::EditNote, tr("Note\u2026"), tr("Edit the note of the current episode (N)"),
       {QKeySequence(Qt::Key_N)}, [this] { editNoteOfCurrent(); });
  make(BrowserAction::Discard, tr("Discard"),
       tr("Move the selected episodes to the bin; files are kept until the bin is emptied (Del)"),
       {QKeySequence(Qt::Key_Delete)}, [this] { discardSelected(); });
  make(BrowserAction::Restore, tr("Restore"), tr("Take the selected episodes out of the bin (R)"),
       {QKeySequence(Qt::Key_R)}, [this] { restoreSelected(); });
  make(BrowserAction::Replay, tr("Replay on robot\u2026"),
       tr("Replay the selected human demos on the robot through the active mapping (P)"),
       {QKeySequence(Qt::Key_P)}, [this] { replaySelected(); });
  make(BrowserAction::Refresh, tr("Refresh"), tr("Re-read the catalog (F5)"),
       {QKeySequence(Qt::Key_F5)}, [this] { refresh(); });
  // F5 anywhere in the panel, not only on the table.
  action(BrowserAction::Refresh)->setShortcutContext(Qt::WidgetWithChildrenShortcut);
  addAction(action(BrowserAction::Refresh));
}

QAction* EpisodeBrowser::action(BrowserAction which) const {
  return actions_.at(static_cast<std::size_t>(which));
}

void EpisodeBrowser::setReplayLauncher(ReplayLauncher* launcher) {
  launcher_ = launcher;
  updateActions();
}

void EpisodeBrowser::setConfirmation(ConfirmFn confirm) {
  confirm_ = std::move(confirm);
}

void EpisodeBrowser::setRefreshIntervalMs(int interval_ms) {
  if (interval_ms <= 0) {
    refresh_timer_->stop();
    return;
  }
  refresh_timer_->start(interval_ms);
}

void EpisodeBrowser::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  refresh();  // the timer skips hidden panels, so catch up when shown
}

void EpisodeBrowser::applyFilter() {
  BrowserFilter f;
  if (task_->currentIndex() > 0) f.task = task_->currentData().toString().toStdString();
  if (const int k = kind_->currentData().toInt(); k >= 0) f.kind = static_cast<EpisodeKind>(k);
  if (const int s = status_->currentData().toInt(); s >= 0) {
    f.status = static_cast<EpisodeStatus>(s);
  }
  f.label = static_cast<SuccessFilter>(label_->currentData().toInt());
  if (dates_->isChecked()) {
    f.since_ns = start_of_local_day_ns(date_from_->date());
    f.until_ns = start_of_local_day_ns(date_to_->date().addDays(1));  // "to" is inclusive
  }
  f.text = search_->text().trimmed().toStdString();
  f.discarded =
      show_discarded_->isChecked() ? DiscardedEpisodes::Include : DiscardedEpisodes::Exclude;
  proxy_->setFilter(std::move(f));
  updateCount();
  updateActions();
}

void EpisodeBrowser::reloadTasks() {
  std::vector<TaskRecord> tasks;
  try {
    tasks = backend_.tasks();
  } catch (const std::exception& e) {
    showMessage(MessageLevel::Error, tr("Cannot read the task list: %1").arg(e.what()));
    return;
  }
  const QString current = task_->currentData().toString();
  QSignalBlocker block(task_);
  while (task_->count() > 1) task_->removeItem(1);
  for (const TaskRecord& t : tasks) {
    task_->addItem(t.title.empty() ? q(t.name) : q(t.title), q(t.name));
  }
  const int keep = task_->findData(current);
  task_->setCurrentIndex(keep > 0 ? keep : 0);
}

void EpisodeBrowser::refresh() {
  try {
    model_->reload(backend_);
    if (!columns_fitted_ && model_->rowCount() > 0) {
      // Once, on the first rows: later the widths are the user's.
      table_->resizeColumnsToContents();
      const int notes_px = table_->fontMetrics().horizontalAdvance(QLatin1Char('m')) * 12;
      table_->setColumnWidth(EpisodeTableModel::kNotes,
                             std::min(table_->columnWidth(EpisodeTableModel::kNotes), notes_px));
      columns_fitted_ = true;
    }
    if (message_level_ == MessageLevel::Error && message_->property("from_refresh").toBool()) {
      showMessage(MessageLevel::Info, QString());  // the catalog reads again
    }
  } catch (const std::exception& e) {
    showMessage(MessageLevel::Error, tr("Cannot read the catalog: %1").arg(e.what()));
    message_->setProperty("from_refresh", true);
  }
  updateCount();
  updateActions();
}

void EpisodeBrowser::updateCount() {
  if (count_ == nullptr) return;
  count_->setText(tr("%1 of %2 episodes").arg(proxy_->rowCount()).arg(model_->rowCount()));
}

std::vector<std::string> EpisodeBrowser::selectedUids() const {
  std::vector<std::string> out;
  QModelIndexList rows = table_->selectionModel()->selectedRows();
  std::sort(rows.begin(), rows.end(),
            [](const QModelIndex& a, const QModelIndex& b) { return a.row() < b.row(); });
  for (const QModelIndex& i : rows)
    out.push_back(i.data(EpisodeTableModel::UidRole).toString().toStdString());
  return out;
}

std::vector<std::string> EpisodeBrowser::shownUids() const {
  std::vector<std::string> out;
  for (int r = 0; r < proxy_->rowCount(); ++r) {
    out.push_back(proxy_->index(r, 0).data(EpisodeTableModel::UidRole).toString().toStdString());
  }
  return out;
}

void EpisodeBrowser::selectUids(const std::vector<std::string>& uids) {
  QItemSelection selection;
  QModelIndex first;
  for (const std::string& uid : uids) {
    const auto row = model_->rowOf(uid);
    if (!row) continue;
    const QModelIndex shown = proxy_->mapFromSource(model_->index(*row, 0));
    if (!shown.isValid()) continue;
    if (!first.isValid()) first = shown;
    selection.select(shown, shown);
  }
  auto* sel = table_->selectionModel();
  sel->select(selection, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
  if (first.isValid()) sel->setCurrentIndex(first, QItemSelectionModel::NoUpdate);
  updateActions();
}

QString EpisodeBrowser::messageText() const {
  return message_->text();
}

void EpisodeBrowser::showMessage(MessageLevel level, const QString& text) {
  message_level_ = level;
  message_->setProperty("from_refresh", false);
  message_->setText(text);
  message_->setStyleSheet(level == MessageLevel::Error ? QStringLiteral("color: #c62828;")
                                                       : QString());
}

void EpisodeBrowser::updateActions() {
  if (actions_.empty() || actions_.front() == nullptr) return;
  bool any_discarded = false;
  bool any_kept = false;
  bool any_replayable = false;
  for (const std::string& uid : selectedUids()) {
    const auto row = model_->rowOf(uid);
    if (!row) continue;
    const EpisodeRecord& e = model_->recordAt(*row);
    (e.status == EpisodeStatus::Discarded ? any_discarded : any_kept) = true;
    any_replayable = any_replayable || replayable(e);
  }
  const bool any = any_discarded || any_kept;
  const bool current = table_->currentIndex().isValid();
  action(BrowserAction::Open)->setEnabled(current);
  action(BrowserAction::LabelSuccess)->setEnabled(any);
  action(BrowserAction::LabelFailure)->setEnabled(any);
  action(BrowserAction::ClearLabel)->setEnabled(any);
  action(BrowserAction::EditNote)->setEnabled(current);
  action(BrowserAction::Discard)->setEnabled(any_kept);
  action(BrowserAction::Restore)->setEnabled(any_discarded);
  // Enabled without a launcher so pressing it says why nothing can replay yet.
  action(BrowserAction::Replay)->setEnabled(any_replayable && !replay_running_);
}

// Asked on every change of the current row only (not on the refresh timer): one indexed query.
void EpisodeBrowser::updateExportsLine() {
  const QModelIndex current = table_->currentIndex();
  if (!current.isValid()) {
    exports_line_->showNothing();
    return;
  }
  const std::string uid = current.data(EpisodeTableModel::UidRole).toString().toStdString();
  try {
    exports_line_->showExports(backend_.exports_of(uid));
  } catch (const Error& e) {
    exports_line_->showNothing();
    showMessage(MessageLevel::Error,
                tr("Cannot read the exports of %1: %2")
                    .arg(QString::fromStdString(uid), QString::fromUtf8(e.what())));
  }
}

void EpisodeBrowser::openCurrent() {
  const QModelIndex current = table_->currentIndex();
  if (!current.isValid()) return;
  const QString uid = current.data(EpisodeTableModel::UidRole).toString();
  showMessage(MessageLevel::Info, tr("Opening %1").arg(uid));
  emit openRequested(uid);
}

void EpisodeBrowser::applyToSelected(const QString& verb,
                                     const std::function<void(const std::string&)>& change) {
  const std::vector<std::string> uids = selectedUids();
  if (uids.empty()) return;
  QStringList errors;
  std::size_t done = 0;
  for (const std::string& uid : uids) {
    try {
      change(uid);
      ++done;
    } catch (const std::exception& e) {
      errors << tr("%1: %2").arg(q(uid), QString::fromUtf8(e.what()));
    }
  }
  refresh();
  if (done > 0) emit episodesChanged();
  if (!errors.isEmpty()) {
    showMessage(MessageLevel::Error,
                tr("Could not %1 %2:\n")
                        .arg(verb, count_of(std::size_t(errors.size()), "episode", "episodes")) +
                    errors.join(QLatin1Char('\n')));
  } else {
    showMessage(MessageLevel::Info,
                tr("Done (%1): %2").arg(verb, count_of(done, "episode", "episodes")));
  }
}

void EpisodeBrowser::labelSelected(std::optional<bool> success) {
  const QString verb = !success   ? tr("clear the label of")
                       : *success ? tr("label success")
                                  : tr("label failure");
  applyToSelected(verb,
                  [this, success](const std::string& uid) { backend_.set_success(uid, success); });
}

void EpisodeBrowser::discardSelected() {
  applyToSelected(tr("discard"), [this](const std::string& uid) { backend_.discard(uid); });
}

void EpisodeBrowser::restoreSelected() {
  applyToSelected(tr("restore"), [this](const std::string& uid) { backend_.restore(uid); });
}

void EpisodeBrowser::editNoteOfCurrent() {
  const QModelIndex current = table_->currentIndex();
  if (!current.isValid()) return;
  const QModelIndex note = current.siblingAtColumn(EpisodeTableModel::kNotes);
  table_->setCurrentIndex(note);
  table_->edit(note);
}

void EpisodeBrowser::writeNote(const QString& uid, const QString& notes) {
  try {
    backend_.set_notes(uid.toStdString(), notes.toStdString());
  } catch (const std::exception& e) {
    showMessage(MessageLevel::Error, tr("Could not save the note of %1: %2").arg(uid, e.what()));
    return;
  }
  // After the editor has closed: a reload under an open editor would fight it.
  QTimer::singleShot(0, this, [this, uid] {
    refresh();
    showMessage(MessageLevel::Info, tr("Note saved for %1").arg(uid));
    emit episodesChanged();
  });
}

void EpisodeBrowser::replaySelected() {
  if (replay_running_) return;
  std::vector<std::string> humans;
  std::size_t skipped = 0;
  for (const std::string& uid : selectedUids()) {
    const auto row = model_->rowOf(uid);
    if (row && replayable(model_->recordAt(*row))) {
      humans.push_back(uid);
    } else {
      ++skipped;
    }
  }
  if (humans.empty()) {
    showMessage(MessageLevel::Error,
                tr("Select finished human demos to replay (robot replays, babbling and "
                   "discarded or recording episodes cannot be replayed)."));
    return;
  }
  if (launcher_ == nullptr) {
    showMessage(MessageLevel::Error,
                tr("Paired replay is not available in this build: no replay launcher is "
                   "connected to the browser."));
    return;
  }
  const std::string mapping = launcher_->active_mapping();
  if (mapping.empty()) {
    showMessage(MessageLevel::Error,
                tr("No active mapping: fit or load a mapping before replaying on the robot."));
    return;
  }
  QString question =
      tr("Replay %1 on the robot through mapping %2?")
          .arg(count_of(humans.size(), "human episode", "human episodes"), q(mapping));
  if (skipped > 0) {
    question +=
        QLatin1Char('\n') + tr("Skipped: %1 that are not finished human demos.")
                                .arg(count_of(skipped, "selected episode", "selected episodes"));
  }
  const bool go =
      confirm_ ? confirm_(question)
               : QMessageBox::question(this, tr("Paired replay"), question) == QMessageBox::Yes;
  if (!go) return;

  QPointer<EpisodeBrowser> self(this);
  try {
    launcher_->start(
        humans,
        [self](const ReplayProgress& p) {
          if (self) self->onReplayProgress(p);
        },
        [self](const ReplayOutcome& o) {
          if (self) self->onReplayFinished(o);
        });
  } catch (const std::exception& e) {
    showMessage(MessageLevel::Error, tr("Paired replay did not start: %1").arg(e.what()));
    return;
  }
  replay_running_ = true;
  replay_total_ = humans.size();
  replay_progress_->setValue(0);
  replay_status_->setText(tr("Replaying 0 of %1 through %2").arg(humans.size()).arg(q(mapping)));
  replay_cancel_->setEnabled(true);
  replay_row_->show();
  showMessage(MessageLevel::Info, QString());
  updateActions();
}

void EpisodeBrowser::cancelReplay() {
  if (!replay_running_ || launcher_ == nullptr) return;
  launcher_->cancel();
  replay_cancel_->setEnabled(false);
  replay_status_->setText(tr("Cancelling: the robot stops after the episode in progress\u2026"));
}

void EpisodeBrowser::onReplayProgress(const ReplayProgress& p) {
  replay_progress_->setValue(int(std::clamp(p.fraction, 0.0, 1.0) * 1000.0 + 0.5));
  if (replay_cancel_->isEnabled()) {
    const QString now = p.current_uid.empty() ? QString() : QStringLiteral(": ") + q(p.current_uid);
    replay_status_->setText(tr("Replaying %1 of %2%3")
                                .arg(std::min(p.episodes_done + 1, p.episodes_total))
                                .arg(p.episodes_total)
                                .arg(now));
  }
  if (!p.replay_uid.empty()) refresh();  // the new replay and its link show up at once
}

void EpisodeBrowser::onReplayFinished(const ReplayOutcome& o) {
  replay_running_ = false;
  replay_row_->hide();
  refresh();
  const std::size_t n = o.replay_uids.size();
  switch (o.result) {
    case ReplayResult::Finished:
      showMessage(MessageLevel::Info,
                  tr("Paired replay finished: %1 of %2 replays recorded and linked")
                      .arg(n)
                      .arg(replay_total_));
      break;
    case ReplayResult::Cancelled:
      showMessage(MessageLevel::Info,
                  tr("Paired replay cancelled after %1 of %2 replays").arg(n).arg(replay_total_));
      break;
    case ReplayResult::Failed:
      showMessage(MessageLevel::Error, tr("Paired replay failed after %1 of %2 replays: %3")
                                           .arg(n)
                                           .arg(replay_total_)
                                           .arg(q(o.error)));
      break;
  }
  updateActions();
}

}  // namespace seedumi
