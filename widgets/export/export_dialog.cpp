#include "widgets/export/export_dialog.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QStackedWidget>
#include <QVBoxLayout>

#include "core/errors.hpp"

namespace seedumi {
namespace {

QString qs(const std::string& s) {
  return QString::fromStdString(s);
}

QString megabytes(std::uint64_t bytes) {
  return QString::number(static_cast<double>(bytes) / 1e6, 'f', 1) + QStringLiteral(" MB");
}

QString duration_text(double s) {
  const int total = static_cast<int>(s + 0.5);
  return QStringLiteral("%1 min %2 s").arg(total / 60).arg(total % 60, 2, 10, QChar('0'));
}

}  // namespace

ExportDialog::ExportDialog(ExportBackend& backend, std::vector<std::string> uids, QWidget* parent)
    : QDialog(parent),
      backend_(backend),
      uids_(std::move(uids)),
      alive_(std::make_shared<bool>(true)) {
  setWindowTitle(tr("Export a training dataset"));
  setObjectName("export_dialog");
  auto* layout = new QVBoxLayout(this);
  pages_ = new QStackedWidget(this);
  pages_->addWidget(buildSettings());
  pages_->addWidget(buildSummary());
  pages_->addWidget(buildProgress());
  pages_->addWidget(buildResult());
  layout->addWidget(pages_);
  message_ = new QLabel(this);
  message_->setObjectName("export_message");
  message_->setWordWrap(true);
  message_->setStyleSheet(QStringLiteral("color: #b00000"));
  layout->addWidget(message_);
  resize(640, 460);
  refreshMappings();
}

ExportDialog::~ExportDialog() {
  *alive_ = false;
  if (backend_.busy()) backend_.cancel();
}

QWidget* ExportDialog::buildSettings() {
  auto* page = new QWidget(this);
  auto* layout = new QVBoxLayout(page);
  auto* intro = new QLabel(
      uids_.empty()
          ? tr("Every kept episode of the condition's kind goes in (trims applied).")
          : tr("%n selected episode(s) from the browser (trims applied).", "", int(uids_.size())),
      page);
  intro->setWordWrap(true);
  layout->addWidget(intro);
  auto* form = new QFormLayout;
  format_ = new QComboBox(page);
  format_->setObjectName("export_format");
  format_->addItem(tr("LeRobot v3.0 (pi0.5 / openpi)"), int(ExportFormat::LeRobot));
  format_->addItem(tr("ACT / ALOHA HDF5"), int(ExportFormat::Act));
  format_->addItem(tr("robomimic HDF5"), int(ExportFormat::Robomimic));
  format_->addItem(tr("Diffusion Policy zarr"), int(ExportFormat::Zarr));
  form->addRow(tr("Format:"), format_);
  condition_ = new QComboBox(page);
  condition_->setObjectName("export_condition");
  condition_->addItem(tr("P+: human demos through the fine-tuned mapping"),
                      int(ExportCondition::PPlus));
  condition_->addItem(tr("P\u2212: human demos through the babbling-only mapping"),
                      int(ExportCondition::PMinus));
  condition_->addItem(tr("T: teleoperation, recorded robot commands"), int(ExportCondition::T));
  form->addRow(tr("Condition:"), condition_);
  mapping_ = new QComboBox(page);
  mapping_->setObjectName("export_mapping");
  form->addRow(tr("Mapping:"), mapping_);
  fps_ = new QDoubleSpinBox(page);
  fps_->setRange(1.0, 200.0);
  fps_->setValue(30.0);
  fps_->setDecimals(0);
  form->addRow(tr("Frames per second:"), fps_);
  image_size_ = new QComboBox(page);
  for (const int side : {224, 256, 128, 96})
    image_size_->addItem(QStringLiteral("%1 \u00D7 %1").arg(side), side);
  form->addRow(tr("Image size:"), image_size_);
  rotation_ = new QComboBox(page);
  rotation_->addItem(tr("axis-angle (26-D actions)"), int(WristRotation::AxisAngle));
  rotation_->addItem(tr("6-D rotation (29-D actions)"), int(WristRotation::Rot6d));
  form->addRow(tr("Wrist rotation:"), rotation_);
  frame_ = new QComboBox(page);
  frame_->addItem(tr("relative to the episode's first pose"), int(WristFrame::RelativeToFirst));
  frame_->addItem(tr("absolute (tracker frame)"), int(WristFrame::Absolute));
  form->addRow(tr("Wrist frame:"), frame_);
  act_images_ = new QComboBox(page);
  act_images_->setObjectName("export_act_images");
  act_images_->addItem(tr("raw RGB (ACT and act-plus-plus)"), int(ActImageStorage::Raw));
  act_images_->addItem(tr("JPEG (act-plus-plus only, several times smaller)"),
                       int(ActImageStorage::Jpeg));
  form->addRow(tr("ACT images:"), act_images_);
  const auto show_act_row = [this, form] {
    form->setRowVisible(act_images_,
                        ExportFormat(format_->currentData().toInt()) == ExportFormat::Act);
  };
  show_act_row();
  auto* dest_row = new QHBoxLayout;
  destination_ = new QLineEdit(page);
  destination_->setObjectName("export_destination");
  destination_->setPlaceholderText(tr("a new folder"));
  auto* browse = new QPushButton(tr("Browse\u2026"), page);
  dest_row->addWidget(destination_, 1);
  dest_row->addWidget(browse);
  form->addRow(tr("Destination:"), dest_row);
  layout->addLayout(form);
  layout->addStretch(1);
  auto* buttons = new QHBoxLayout;
  buttons->addStretch(1);
  auto* next = new QPushButton(tr("Next \u2192 summary"), page);
  next->setObjectName("export_next");
  buttons->addWidget(next);
  layout->addLayout(buttons);
  connect(condition_, &QComboBox::currentIndexChanged, this, [this] {
    refreshMappings();
    message_->clear();  // a refusal belongs to the settings it was about
  });
  connect(format_, &QComboBox::currentIndexChanged, this, [this, show_act_row] {
    show_act_row();
    message_->clear();
  });
  connect(next, &QPushButton::clicked, this, [this] { showSummary(); });
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getSaveFileName(this, tr("New dataset folder"));
    if (!dir.isEmpty()) destination_->setText(dir);
  });
  return page;
}

QWidget* ExportDialog::buildSummary() {
  auto* page = new QWidget(this);
  auto* layout = new QVBoxLayout(page);
  summary_ = new QLabel(page);
  summary_->setObjectName("export_summary");
  summary_->setWordWrap(true);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  summary_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  layout->addWidget(summary_, 1);
  auto* buttons = new QHBoxLayout;
  auto* back = new QPushButton(tr("\u2190 Back"), page);
  auto* start = new QPushButton(tr("Export"), page);
  start->setObjectName("export_start");
  buttons->addWidget(back);
  buttons->addStretch(1);
  buttons->addWidget(start);
  layout->addLayout(buttons);
  connect(back, &QPushButton::clicked, this, [this] { showPage(Page::Settings); });
  connect(start, &QPushButton::clicked, this, [this] { startExport(); });
  return page;
}

QWidget* ExportDialog::buildProgress() {
  auto* page = new QWidget(this);
  auto* layout = new QVBoxLayout(page);
  progress_text_ = new QLabel(page);
  progress_text_->setObjectName("export_progress_text");
  layout->addWidget(progress_text_);
  progress_ = new QProgressBar(page);
  progress_->setObjectName("export_progress");
  layout->addWidget(progress_);
  layout->addStretch(1);
  auto* buttons = new QHBoxLayout;
  buttons->addStretch(1);
  cancel_ = new QPushButton(tr("Cancel"), page);
  cancel_->setObjectName("export_cancel");
  buttons->addWidget(cancel_);
  layout->addLayout(buttons);
  connect(cancel_, &QPushButton::clicked, this, [this] { cancelExport(); });
  return page;
}

QWidget* ExportDialog::buildResult() {
  auto* page = new QWidget(this);
  auto* layout = new QVBoxLayout(page);
  result_ = new QLabel(page);
  result_->setObjectName("export_result");
  result_->setWordWrap(true);
  result_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  result_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  layout->addWidget(result_, 1);
  auto* buttons = new QHBoxLayout;
  buttons->addStretch(1);
  auto* close = new QPushButton(tr("Close"), page);
  buttons->addWidget(close);
  layout->addLayout(buttons);
  connect(close, &QPushButton::clicked, this, &QDialog::accept);
  return page;
}

void ExportDialog::refreshMappings() {
  mapping_->clear();
  const auto condition = ExportCondition(condition_->currentData().toInt());
  for (const ExportMappingChoice& m : backend_.mappings(condition))
    mapping_->addItem(qs(m.uid + "  \u2014  " + m.summary), qs(m.uid));
  mapping_->setEnabled(condition != ExportCondition::T);
  if (condition != ExportCondition::T && mapping_->count() == 0)
    mapping_->addItem(tr("no validated mapping of this kind; calibrate one first"), QString());
}

ExportDialog::Page ExportDialog::page() const {
  return Page(pages_->currentIndex());
}

void ExportDialog::showPage(Page page) {
  pages_->setCurrentIndex(int(page));
}

ExportRequest ExportDialog::request() const {
  ExportRequest r;
  r.format = ExportFormat(format_->currentData().toInt());
  r.condition = ExportCondition(condition_->currentData().toInt());
  if (r.condition != ExportCondition::T)
    r.mapping_uid = mapping_->currentData().toString().toStdString();
  r.uids = uids_;
  r.sample.fps = fps_->value();
  r.sample.image_width = r.sample.image_height = image_size_->currentData().toInt();
  r.sample.wrist_rotation = WristRotation(rotation_->currentData().toInt());
  r.sample.wrist_frame = WristFrame(frame_->currentData().toInt());
  if (r.format == ExportFormat::Act)
    r.act_images = ActImageStorage(act_images_->currentData().toInt());
  r.out = destination_->text().toStdString();
  return r;
}

bool ExportDialog::showSummary() {
  message_->clear();
  const ExportRequest r = request();
  if (r.out.empty()) {
    message_->setText(tr("Choose a destination folder first."));
    return false;
  }
  try {
    const ExportSummary s = backend_.summarize(r);
    QString text = tr("<b>%1 episodes, %2 frames, %3 of demonstrations</b> at %4 fps into<br>%5"
                      "<br>Estimated size: %6")
                       .arg(s.episodes)
                       .arg(s.frames)
                       .arg(duration_text(s.duration_s))
                       .arg(r.sample.fps, 0, 'f', 0)
                       .arg(qs(r.out.string()).toHtmlEscaped())
                       .arg(megabytes(s.estimated_bytes));
    if (!s.skipped.empty()) {
      text += tr("<br><br>Left out (missing a stream):");
      for (const auto& k : s.skipped) text += QStringLiteral("<br>\u2022 ") + qs(k).toHtmlEscaped();
    }
    summary_->setText(text);
  } catch (const Error& e) {
    message_->setText(tr("Cannot export: %1").arg(qs(e.what())));
    return false;
  }
  showPage(Page::Summary);
  return true;
}

bool ExportDialog::startExport() {
  message_->clear();
  std::weak_ptr<bool> alive = alive_;
  const bool started = backend_.start(
      request(),
      [this, alive](const ExportRunProgress& p) {
        if (alive.expired() || !*alive.lock()) return;
        progress_->setRange(0, int(p.frames_total));
        progress_->setValue(int(p.frames_done));
        progress_text_->setText(tr("Episode %1 of %2, frame %3 of %4, about %5 left")
                                    .arg(p.episodes_done + 1 > p.episodes_total
                                             ? p.episodes_total
                                             : p.episodes_done + 1)
                                    .arg(p.episodes_total)
                                    .arg(p.frames_done)
                                    .arg(p.frames_total)
                                    .arg(duration_text(p.eta_s)));
      },
      [this, alive](const ExportResult& result) {
        if (alive.expired() || !*alive.lock()) return;
        finished(result);
      });
  if (!started) {
    message_->setText(tr("An export is already running."));
    return false;
  }
  progress_->setRange(0, 0);
  progress_text_->setText(tr("Starting\u2026"));
  cancel_->setEnabled(true);
  showPage(Page::Progress);
  return true;
}

void ExportDialog::cancelExport() {
  cancel_->setEnabled(false);
  progress_text_->setText(tr("Cancelling: nothing will be left under the destination\u2026"));
  backend_.cancel();
}

void ExportDialog::finished(const ExportResult& r) {
  QString text;
  switch (r.outcome) {
    case ExportOutcome::Written:
      text = tr("<b>\u2713 Written</b>: %1 episodes, %2 frames, %3<br>%4")
                 .arg(r.episodes)
                 .arg(r.frames)
                 .arg(megabytes(r.bytes))
                 .arg(qs(r.path.string()).toHtmlEscaped());
      break;
    case ExportOutcome::Cancelled:
      text = tr("<b>Cancelled</b>: nothing was written under %1")
                 .arg(qs(r.path.string()).toHtmlEscaped());
      break;
    case ExportOutcome::Failed:
      text = tr("<b><font color='#b00000'>\u2717 Failed</font></b>: %1<br>Nothing was left under "
                "the destination.")
                 .arg(qs(r.error).toHtmlEscaped());
      break;
  }
  if (!r.skipped.empty()) {
    text += tr("<br><br>Skipped:");
    for (const auto& k : r.skipped) text += QStringLiteral("<br>\u2022 ") + qs(k).toHtmlEscaped();
  }
  result_->setText(text);
  showPage(Page::Result);
}

}  // namespace seedumi
