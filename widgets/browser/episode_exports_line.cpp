#include "widgets/browser/episode_exports_line.hpp"

#include <QDateTime>
#include <QFileInfo>
#include <QStringList>

namespace seedumi {
namespace {

QString format_label(ExportFormat format) {
  switch (format) {
    case ExportFormat::LeRobot:
      return QStringLiteral("LeRobot");
    case ExportFormat::Act:
      return QStringLiteral("ACT");
    case ExportFormat::Robomimic:
      return QStringLiteral("robomimic");
    case ExportFormat::Zarr:
      return QStringLiteral("zarr");
  }
  return QString::fromUtf8(export_format_name(format).data(),
                           static_cast<int>(export_format_name(format).size()));
}

QString folder_name(const std::string& path) {
  const QString p = QString::fromStdString(path);
  const QString name = QFileInfo(p).fileName();
  return name.isEmpty() ? p : name;
}

QString when(TimeNs realtime_ns) {
  return QDateTime::fromMSecsSinceEpoch(realtime_ns / 1'000'000).toString(Qt::ISODate);
}

}  // namespace

QString describe_exports(const std::vector<EpisodeExport>& exports) {
  if (exports.empty()) return EpisodeExportsLine::tr("Not in any dataset yet");
  QStringList parts;
  for (const EpisodeExport& e : exports) {
    const QString condition = QString::fromUtf8(export_condition_name(e.dataset.condition).data());
    QString part = EpisodeExportsLine::tr("%1 %2 %3 (episode %4, %5 frames)")
                       .arg(format_label(e.dataset.format), condition, folder_name(e.dataset.path))
                       .arg(e.entry.dataset_episode_index)
                       .arg(e.entry.frames);
    if (e.dataset.status != ExportStatus::Complete)
      part += QStringLiteral(" [%1]").arg(
          QString::fromUtf8(export_status_name(e.dataset.status).data()));
    parts << part;
  }
  return EpisodeExportsLine::tr("In %n dataset(s): ", nullptr, static_cast<int>(exports.size())) +
         parts.join(QStringLiteral(" \u00B7 "));
}

EpisodeExportsLine::EpisodeExportsLine(QWidget* parent) : QLabel(parent) {
  setObjectName(QStringLiteral("episode_exports"));
  setTextInteractionFlags(Qt::TextSelectableByMouse);
  setWordWrap(true);
  showNothing();
}

void EpisodeExportsLine::showExports(const std::vector<EpisodeExport>& exports) {
  setText(describe_exports(exports));
  QStringList lines;
  for (const EpisodeExport& e : exports)
    lines << tr("%1: %2, exported %3 (%4)")
                 .arg(QString::fromStdString(e.dataset.uid), QString::fromStdString(e.dataset.path),
                      when(e.dataset.started_ns),
                      QString::fromStdString(e.dataset.mapping_uid.empty()
                                                 ? std::string("no mapping")
                                                 : "mapping " + e.dataset.mapping_uid));
  setToolTip(lines.join(QLatin1Char('\n')));
}

void EpisodeExportsLine::showNothing() {
  setText(tr("Select an episode to see which datasets it went into"));
  setToolTip(QString());
}

}  // namespace seedumi
