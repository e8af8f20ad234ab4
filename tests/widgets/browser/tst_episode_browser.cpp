// The episode browser over a real catalog: every filter, sorting, search, and
// label / note / discard / restore driven through the buttons, keys and
// actions, then checked in the catalog rows. Also the periodic refresh while
// "another process" adds episodes, and errors shown in words.
#include <algorithm>
#include <memory>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDateEdit>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QShortcut>
#include <QSignalSpy>
#include <QToolButton>
#include <QtTest>

#include "core/errors.hpp"
#include "tests/widgets/browser/browser_test_catalog.hpp"
#include "widgets/browser/episode_browser.hpp"
#include "widgets/browser/episode_table_model.hpp"
#include "widgets/browser/episode_table_view.hpp"

using namespace seedumi;
using namespace seedumi::test;

namespace {

using Uids = std::vector<std::string>;

Uids sorted(Uids v) {
  std::sort(v.begin(), v.end());
  return v;
}

template <typename T>
T* child(const QWidget& w, const char* name) {
  T* found = w.findChild<T*>(QLatin1String(name));
  if (found == nullptr) qFatal("no child widget named %s", name);
  return found;
}

void choose(QComboBox* combo, const QVariant& data) {
  const int i = combo->findData(data);
  QVERIFY2(i >= 0, qPrintable(data.toString()));
  combo->setCurrentIndex(i);
}

void click(const QWidget& browser, const char* button) {
  QTest::mouseClick(child<QToolButton>(browser, button), Qt::LeftButton);
}

// The backend the browser sees, able to fail on demand like a busy or vanished catalog.
class FailingBackend final : public EpisodeCatalogBackend {
 public:
  explicit FailingBackend(EpisodeCatalogBackend& real) : real_(real) {}
  std::string failure;  // non-empty: every call throws IoError with it

  std::vector<EpisodeRecord> list(const EpisodeFilter& f) const override {
    check();
    return real_.list(f);
  }
  std::vector<TaskRecord> tasks() const override {
    check();
    return real_.tasks();
  }
  void set_success(const std::string& uid, std::optional<bool> s) override {
    check();
    real_.set_success(uid, s);
  }
  void set_notes(const std::string& uid, const std::string& n) override {
    check();
    real_.set_notes(uid, n);
  }
  void discard(const std::string& uid) override {
    check();
    real_.discard(uid);
  }
  void restore(const std::string& uid) override {
    check();
    real_.restore(uid);
  }
  std::optional<ReplayLink> source_of(const std::string& uid) const override {
    check();
    return real_.source_of(uid);
  }
  std::vector<EpisodeExport> exports_of(const std::string& uid) const override {
    check();
    return real_.exports_of(uid);
  }

 private:
  void check() const {
    if (!failure.empty()) throw IoError(failure);
  }
  EpisodeCatalogBackend& real_;
};

}  // namespace

class TstEpisodeBrowser : public QObject {
  Q_OBJECT
 private slots:
  void init() {
    data_ = std::make_unique<BrowserTestCatalog>();
    browser_ = std::make_unique<EpisodeBrowser>(data_->backend());
    browser_->setRefreshIntervalMs(0);  // tests refresh on purpose, except the refresh test
    browser_->resize(1100, 500);
    browser_->show();
    QVERIFY(QTest::qWaitForWindowExposed(browser_.get()));
  }
  void cleanup() {
    browser_.reset();
    data_.reset();
  }

  void listsEverythingButTheBinNewestFirst() {
    QCOMPARE(browser_->shownUids(), (Uids{"ep-b1", "ep-h3", "ep-h2", "ep-h1"}));
    QCOMPARE(child<QLabel>(*browser_, "episode_count")->text(), QStringLiteral("4 of 5 episodes"));
    child<QCheckBox>(*browser_, "show_discarded")->setChecked(true);
    QCOMPARE(browser_->shownUids(), (Uids{"ep-d1", "ep-b1", "ep-h3", "ep-h2", "ep-h1"}));

    // What a row says, column by column.
    const EpisodeTableModel& m = *browser_->model();
    const int h1 = *m.rowOf("ep-h1");
    const auto text = [&](int column) { return m.index(h1, column).data().toString(); };
    QCOMPARE(text(EpisodeTableModel::kStarted), QStringLiteral("2026-03-10 09:00:00"));
    QCOMPARE(text(EpisodeTableModel::kDuration), QStringLiteral("5.0"));
    QCOMPARE(text(EpisodeTableModel::kKind), QStringLiteral("human demo"));
    QCOMPARE(text(EpisodeTableModel::kTask), QStringLiteral("screw_driving"));
    QCOMPARE(text(EpisodeTableModel::kObject), QStringLiteral("rigid_block"));
    QCOMPARE(text(EpisodeTableModel::kOperator), QStringLiteral("alice"));
    QCOMPARE(text(EpisodeTableModel::kStatus), QStringLiteral("complete"));
    QCOMPARE(text(EpisodeTableModel::kLabel), QStringLiteral("success"));
    QCOMPARE(text(EpisodeTableModel::kTrim), QString());
    QCOMPARE(text(EpisodeTableModel::kNotes), QStringLiteral("grip slipped at the end"));
    data_->catalog().set_trim("ep-h1", 500'000'000, 4'200'000'000);
    browser_->refresh();
    QCOMPARE(text(EpisodeTableModel::kTrim), QStringLiteral("0.5\u20134.2 s"));
  }

  // The line under the table says which datasets the current episode went into.
  void showsTheDatasetsTheCurrentEpisodeWentInto() {
    Catalog& c = data_->catalog();
    DatasetExportRecord x;
    x.uid = make_export_uid(0, 7);
    x.format = ExportFormat::LeRobot;
    x.condition = ExportCondition::T;
    x.path = "/data/datasets/screw_v1";
    c.begin_export(x);
    c.add_exported_episode(x.uid, "ep-h1", 3, 90);
    c.finish_export(x.uid, ExportStatus::Complete, 1, 90, 1000, std::string(),
                    c.get_export(x.uid)->started_ns + 1);
    browser_->selectUids({"ep-h1"});
    auto* line = child<QLabel>(*browser_, "episode_exports");
    QCOMPARE(line->text(),
             QStringLiteral("In 1 dataset(s): LeRobot T screw_v1 (episode 3, 90 frames)"));
    QVERIFY(line->toolTip().contains(QStringLiteral("/data/datasets/screw_v1")));
    browser_->selectUids({"ep-h2"});
    QCOMPARE(line->text(), QStringLiteral("Not in any dataset yet"));
  }

  void filtersByEachFilter() {
    EpisodeBrowser& b = *browser_;
    auto* task = child<QComboBox>(b, "filter_task");
    auto* kind = child<QComboBox>(b, "filter_kind");
    auto* status = child<QComboBox>(b, "filter_status");
    auto* label = child<QComboBox>(b, "filter_label");

    choose(task, QStringLiteral("screw_driving"));
    QCOMPARE(sorted(b.shownUids()), (Uids{"ep-h1", "ep-h3"}));
    task->setCurrentIndex(0);

    choose(kind, int(EpisodeKind::Babbling));
    QCOMPARE(b.shownUids(), (Uids{"ep-b1"}));
    choose(kind, int(EpisodeKind::RobotReplay));
    QCOMPARE(b.shownUids(), Uids{});
    kind->setCurrentIndex(0);

    choose(status, int(EpisodeStatus::Recovered));
    QCOMPARE(b.shownUids(), (Uids{"ep-h3"}));
    // The bin shows when asked for by status, bin box or not (as in the catalog).
    choose(status, int(EpisodeStatus::Discarded));
    QCOMPARE(b.shownUids(), (Uids{"ep-d1"}));
    status->setCurrentIndex(0);

    choose(label, int(SuccessFilter::Success));
    QCOMPARE(b.shownUids(), (Uids{"ep-h1"}));
    choose(label, int(SuccessFilter::Failure));
    QCOMPARE(b.shownUids(), (Uids{"ep-h3"}));
    choose(label, int(SuccessFilter::Unlabelled));
    QCOMPARE(sorted(b.shownUids()), (Uids{"ep-b1", "ep-h2"}));
    label->setCurrentIndex(0);

    // Dates are whole local days, both ends included; off means any date.
    child<QDateEdit>(b, "date_from")->setDate(QDate(2026, 3, 11));
    child<QDateEdit>(b, "date_to")->setDate(QDate(2026, 3, 11));
    QCOMPARE(b.shownUids().size(), std::size_t(4));
    child<QCheckBox>(b, "filter_dates")->setChecked(true);
    QCOMPARE(b.shownUids(), (Uids{"ep-h2"}));
    child<QDateEdit>(b, "date_to")->setDate(QDate(2026, 3, 12));
    QCOMPARE(sorted(b.shownUids()), (Uids{"ep-b1", "ep-h2", "ep-h3"}));
    child<QCheckBox>(b, "filter_dates")->setChecked(false);

    // Filters combine.
    choose(task, QStringLiteral("screw_driving"));
    choose(label, int(SuccessFilter::Failure));
    QCOMPARE(b.shownUids(), (Uids{"ep-h3"}));
    QCOMPARE(child<QLabel>(b, "episode_count")->text(), QStringLiteral("1 of 5 episodes"));
  }

  void searchesUidNotesAndOperatorIgnoringCase() {
    EpisodeBrowser& b = *browser_;
    auto* search = child<QLineEdit>(b, "search");
    QTest::keyClicks(search, QStringLiteral("SLIPPED"));
    QCOMPARE(b.shownUids(), (Uids{"ep-h1"}));
    search->setText(QStringLiteral("bob"));
    QCOMPARE(sorted(b.shownUids()), (Uids{"ep-b1", "ep-h2"}));
    search->setText(QStringLiteral("ep-h"));  // uids, which the catalog's own text filter skips
    QCOMPARE(b.shownUids().size(), std::size_t(3));
    search->setText(QStringLiteral("dropped"));
    QCOMPARE(b.shownUids(), Uids{});  // in the bin
    child<QCheckBox>(b, "show_discarded")->setChecked(true);
    QCOMPARE(b.shownUids(), (Uids{"ep-d1"}));
    search->clear();
    QCOMPARE(b.shownUids().size(), std::size_t(5));
  }

  void sortsByClickingTheHeaders() {
    EpisodeBrowser& b = *browser_;
    QHeaderView* header = b.table()->horizontalHeader();
    const auto click_header = [&](int column) {
      const int x = header->sectionViewportPosition(column) + header->sectionSize(column) / 2;
      QTest::mouseClick(header->viewport(), Qt::LeftButton, {}, QPoint(x, header->height() / 2));
    };
    click_header(EpisodeTableModel::kDuration);
    QCOMPARE(header->sortIndicatorSection(), int(EpisodeTableModel::kDuration));
    const Uids ascending{"ep-h2", "ep-h1", "ep-h3", "ep-b1"};  // 3, 5, 8, 10 s
    const Uids descending(ascending.rbegin(), ascending.rend());
    QVERIFY(b.shownUids() == ascending || b.shownUids() == descending);
    const Uids first = b.shownUids();
    click_header(EpisodeTableModel::kDuration);
    QCOMPARE(b.shownUids(), Uids(first.rbegin(), first.rend()));

    b.table()->sortByColumn(EpisodeTableModel::kOperator, Qt::AscendingOrder);
    const Uids by_operator = b.shownUids();
    QCOMPARE(data_->get(by_operator.front()).operator_name, std::string("alice"));
    QCOMPARE(data_->get(by_operator.back()).operator_name, std::string("bob"));
    b.table()->sortByColumn(EpisodeTableModel::kLabel, Qt::DescendingOrder);
    QCOMPARE(b.shownUids().front(), std::string("ep-h1"));  // success, failure, unlabelled
    QCOMPARE(b.shownUids().at(1), std::string("ep-h3"));
    b.table()->sortByColumn(EpisodeTableModel::kStarted, Qt::AscendingOrder);
    QCOMPARE(b.shownUids(), (Uids{"ep-h1", "ep-h2", "ep-h3", "ep-b1"}));
  }

  void labelsThroughButtonsKeysAndActions() {
    EpisodeBrowser& b = *browser_;
    // The session panel's application-wide S must not fire while the table has focus.
    QShortcut session_s(QKeySequence(Qt::Key_S), &b);
    session_s.setContext(Qt::ApplicationShortcut);
    QSignalSpy session_spy(&session_s, &QShortcut::activated);

    b.selectUids({"ep-h2", "ep-b1"});
    QCOMPARE(sorted(b.selectedUids()), (Uids{"ep-b1", "ep-h2"}));
    click(b, "button_success");
    QCOMPARE(data_->get("ep-h2").success, std::optional<bool>(true));
    QCOMPARE(data_->get("ep-b1").success, std::optional<bool>(true));
    QCOMPARE(b.messageLevel(), MessageLevel::Info);
    QVERIFY2(b.messageText().contains(QStringLiteral("2 episodes")), qPrintable(b.messageText()));

    b.table()->setFocus();
    QTest::keyClick(b.table(), Qt::Key_F);
    QCOMPARE(data_->get("ep-h2").success, std::optional<bool>(false));
    QTest::keyClick(b.table(), Qt::Key_S);
    QCOMPARE(data_->get("ep-h2").success, std::optional<bool>(true));
    QCOMPARE(session_spy.count(), 0);
    // The selection survives the refresh that follows each change.
    QCOMPARE(sorted(b.selectedUids()), (Uids{"ep-b1", "ep-h2"}));
    const int h2 = *b.model()->rowOf("ep-h2");
    QCOMPARE(b.model()->index(h2, EpisodeTableModel::kLabel).data().toString(),
             QStringLiteral("success"));

    b.action(BrowserAction::ClearLabel)->trigger();  // as the context menu does
    QCOMPARE(data_->get("ep-h2").success, std::nullopt);
    QCOMPARE(data_->get("ep-b1").success, std::nullopt);
    QCOMPARE(data_->get("ep-h1").success, std::optional<bool>(true));  // not selected: untouched

    // In a text field the letters are text, not labels.
    QTest::keyClick(child<QLineEdit>(b, "search"), Qt::Key_F);
    QCOMPARE(data_->get("ep-h2").success, std::nullopt);
  }

  void editsTheNoteInPlace() {
    EpisodeBrowser& b = *browser_;
    b.selectUids({"ep-h2"});
    b.table()->setFocus();
    QTest::keyClick(b.table(), Qt::Key_N);
    auto* editor = b.table()->viewport()->findChild<QLineEdit*>();
    QVERIFY(editor != nullptr);
    editor->selectAll();
    QTest::keyClicks(editor, QStringLiteral("thumb lost contact"));
    QTest::keyClick(editor, Qt::Key_Return);
    QTRY_COMPARE(data_->get("ep-h2").notes, std::string("thumb lost contact"));
    const int h2 = *b.model()->rowOf("ep-h2");
    QTRY_COMPARE(b.model()->index(h2, EpisodeTableModel::kNotes).data().toString(),
                 QStringLiteral("thumb lost contact"));
    QVERIFY(b.messageText().contains(QStringLiteral("Note saved")));
  }

  void discardsAndRestoresThroughTheBin() {
    EpisodeBrowser& b = *browser_;
    QSignalSpy changed(&b, &EpisodeBrowser::episodesChanged);
    b.selectUids({"ep-h2"});
    QVERIFY(b.action(BrowserAction::Discard)->isEnabled());
    QVERIFY(!b.action(BrowserAction::Restore)->isEnabled());
    b.table()->setFocus();
    QTest::keyClick(b.table(), Qt::Key_Delete);
    QCOMPARE(data_->get("ep-h2").status, EpisodeStatus::Discarded);
    QCOMPARE(changed.count(), 1);
    QCOMPARE(b.shownUids(), (Uids{"ep-b1", "ep-h3", "ep-h1"}));

    child<QCheckBox>(b, "show_discarded")->setChecked(true);
    b.selectUids({"ep-h2", "ep-d1"});
    QVERIFY(b.action(BrowserAction::Restore)->isEnabled());
    click(b, "button_restore");
    QCOMPARE(data_->get("ep-h2").status, EpisodeStatus::Complete);
    QCOMPARE(data_->get("ep-d1").status, EpisodeStatus::Complete);
    child<QCheckBox>(b, "show_discarded")->setChecked(false);
    QCOMPARE(b.shownUids().size(), std::size_t(5));
  }

  void opensTheCurrentEpisode() {
    EpisodeBrowser& b = *browser_;
    QSignalSpy open(&b, &EpisodeBrowser::openRequested);
    b.selectUids({"ep-h3"});
    b.table()->setFocus();
    QTest::keyClick(b.table(), Qt::Key_Return);
    QCOMPARE(open.count(), 1);
    QCOMPARE(open.at(0).at(0).toString(), QStringLiteral("ep-h3"));
    const QModelIndex h1 =
        b.proxy()->mapFromSource(b.model()->index(*b.model()->rowOf("ep-h1"), 0));
    const QRect cell = b.table()->visualRect(h1);
    QTest::mouseClick(b.table()->viewport(), Qt::LeftButton, {}, cell.center());
    QTest::mouseDClick(b.table()->viewport(), Qt::LeftButton, {}, cell.center());
    QCOMPARE(open.count(), 2);
    QCOMPARE(open.at(1).at(0).toString(), QStringLiteral("ep-h1"));
  }

  void catalogErrorsAreShownInWords() {
    EpisodeBrowser& b = *browser_;
    add_episode(data_->catalog(), {"ep-rec", EpisodeKind::HumanDemo, "screw_driving", "", "dave",
                                   local_ns(12, 12), 1.0, std::nullopt, std::nullopt, ""});
    b.refresh();
    b.selectUids({"ep-rec", "ep-h1"});
    click(b, "button_discard");
    // The finished one went to the bin; the one still recording says why it did not.
    QCOMPARE(data_->get("ep-h1").status, EpisodeStatus::Discarded);
    QCOMPARE(data_->get("ep-rec").status, EpisodeStatus::Recording);
    QCOMPARE(b.messageLevel(), MessageLevel::Error);
    QVERIFY2(b.messageText().contains(QStringLiteral("ep-rec")), qPrintable(b.messageText()));
    QVERIFY2(b.messageText().contains(QStringLiteral("recording")), qPrintable(b.messageText()));
    QVERIFY(child<QLabel>(b, "browser_message")->isVisible());

    // A catalog that cannot be read: the rows stay, the message says so, no crash.
    FailingBackend failing(data_->backend());
    EpisodeBrowser flaky(failing);
    flaky.setRefreshIntervalMs(0);
    const std::size_t before = flaky.shownUids().size();
    failing.failure = "catalog '/data/catalog.sqlite' is busy";
    flaky.refresh();
    QCOMPARE(flaky.messageLevel(), MessageLevel::Error);
    QVERIFY(flaky.messageText().contains(QStringLiteral("is busy")));
    QCOMPARE(flaky.shownUids().size(), before);
    failing.failure.clear();
    flaky.refresh();  // it reads again: the message goes
    QCOMPARE(flaky.messageLevel(), MessageLevel::Info);
    QVERIFY(flaky.messageText().isEmpty());

    flaky.selectUids({"ep-h2"});
    failing.failure = "catalog '/data/catalog.sqlite' is busy";
    flaky.action(BrowserAction::LabelSuccess)->trigger();
    QCOMPARE(flaky.messageLevel(), MessageLevel::Error);
    QVERIFY(flaky.messageText().contains(QStringLiteral("ep-h2")));
    QVERIFY(flaky.messageText().contains(QStringLiteral("is busy")));
    failing.failure.clear();
    QCOMPARE(data_->get("ep-h2").success, std::nullopt);
  }

  void refreshesWhileAnotherProcessRecords() {
    EpisodeBrowser& b = *browser_;
    b.selectUids({"ep-h1"});
    // A second connection to the same file, as `seedumi record` in another process has.
    Catalog other(data_->dir() / "catalog.sqlite");
    add_episode(other, {"ep-new", EpisodeKind::HumanDemo, "table_cleaning", "", "erin",
                        local_ns(12, 13), 4.0, EpisodeStatus::Complete, std::nullopt, ""});
    other.set_success("ep-h3", true);
    QCOMPARE(b.shownUids().size(), std::size_t(4));  // not yet: the timer is off
    b.setRefreshIntervalMs(50);
    QTRY_COMPARE(b.shownUids().size(), std::size_t(5));
    QCOMPARE(b.shownUids().front(), std::string("ep-new"));
    QCOMPARE(b.model()->index(*b.model()->rowOf("ep-h3"), EpisodeTableModel::kLabel).data(),
             QVariant(QStringLiteral("success")));
    QCOMPARE(b.selectedUids(), (Uids{"ep-h1"}));

    // A reload with nothing new changes no row (so views do not flicker).
    b.setRefreshIntervalMs(0);
    const EpisodeTableModel::ReloadCounts none = b.model()->reload(data_->backend());
    QCOMPARE(none.inserted + none.removed + none.changed, std::size_t(0));
    other.set_notes("ep-h2", "x");
    const EpisodeTableModel::ReloadCounts one = b.model()->reload(data_->backend());
    QCOMPARE(one.changed, std::size_t(1));
    QCOMPARE(one.inserted + one.removed, std::size_t(0));
  }

 private:
  std::unique_ptr<BrowserTestCatalog> data_;
  std::unique_ptr<EpisodeBrowser> browser_;
};

QTEST_MAIN(TstEpisodeBrowser)
#include "tst_episode_browser.moc"
