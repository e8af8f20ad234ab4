#include "widgets/browser/episode_table_model.hpp"

#include <algorithm>
#include <limits>
#include <unordered_set>

#include <QBrush>
#include <QDateTime>
#include <QFont>

#include "widgets/trace_colors.hpp"

namespace seedumi {
namespace {

QString q(const std::string& s) {
  return QString::fromStdString(s);
}

// Everything the table shows or sorts by; links are compared separately.
bool same_record(const EpisodeRecord& a, const EpisodeRecord& b) {
  return a.id == b.id && a.updated_ns == b.updated_ns && a.status == b.status &&
         a.success == b.success && a.notes == b.notes && a.trim_in_ns == b.trim_in_ns &&
         a.trim_out_ns == b.trim_out_ns && a.ended_ns == b.ended_ns && a.task == b.task &&
         a.object == b.object && a.operator_name == b.operator_name && a.kind == b.kind &&
         a.started_ns == b.started_ns && a.relative_path == b.relative_path &&
         a.mapping_uid == b.mapping_uid;
}

bool same_links(const EpisodeTableModel::Row& a, const EpisodeTableModel::Row& b) {
  if (a.source.has_value() != b.source.has_value()) return false;
  if (a.source && a.source->human_uid != b.source->human_uid) return false;
  if (a.replays.size() != b.replays.size()) return false;
  for (std::size_t i = 0; i < a.replays.size(); ++i) {
    if (a.replays[i].replay_uid != b.replays[i].replay_uid) return false;
  }
  return true;
}

std::optional<TimeNs> duration_ns(const EpisodeRecord& e) {
  if (!e.ended_ns) return std::nullopt;
  return *e.ended_ns - e.started_ns;
}

QString seconds_text(TimeNs ns) {
  return QString::number(double(ns) * 1e-9, 'f', 1);
}

QString started_text(TimeNs ns) {
  return QDateTime::fromMSecsSinceEpoch(ns / 1'000'000)
      .toLocalTime()
      .toString(QStringLiteral("yyyy-MM-dd HH:mm:ss"));
}

QString trim_text(const EpisodeRecord& e) {
  if (!e.trim_in_ns && !e.trim_out_ns) return {};
  const QString in = e.trim_in_ns ? seconds_text(*e.trim_in_ns) : QStringLiteral("0");
  const QString out = e.trim_out_ns ? seconds_text(*e.trim_out_ns) : QStringLiteral("end");
  return in + QStringLiteral("\u2013") + out + QStringLiteral(" s");
}

QString first_line(const std::string& s) {
  const QString text = q(s);
  const qsizetype nl = text.indexOf(QLatin1Char('\n'));
  return nl < 0 ? text : text.left(nl) + QStringLiteral(" \u2026");
}

}  // namespace

EpisodeTableModel::EpisodeTableModel(QObject* parent) : QAbstractTableModel(parent) {}

QString EpisodeTableModel::kindText(EpisodeKind kind) {
  switch (kind) {
    case EpisodeKind::HumanDemo:
      return tr("human demo");
    case EpisodeKind::RobotReplay:
      return tr("robot replay");
    case EpisodeKind::Babbling:
      return tr("babbling");
    case EpisodeKind::Teleoperation:
      return tr("teleoperation");
    case EpisodeKind::Rollout:
      return tr("rollout");
  }
  return {};
}

QString EpisodeTableModel::labelText(const std::optional<bool>& success) {
  if (!success) return {};
  return *success ? tr("success") : tr("failure");
}

EpisodeTableModel::ReloadCounts EpisodeTableModel::reload(const EpisodeCatalogBackend& backend) {
  EpisodeFilter all;
  all.discarded = DiscardedEpisodes::Include;
  std::vector<EpisodeRecord> records = backend.list(all);

  // Links: each replay has at most one source, so asking every replay for its
  // source gives every link, and a human's replays follow from those. A link
  // never changes once made, so only replays without a known source are asked
  // again (the launcher links a replay just after recording it).
  std::unordered_set<std::string> present;
  for (const EpisodeRecord& e : records) present.insert(e.uid);
  std::vector<Row> fresh;
  fresh.reserve(records.size());
  for (EpisodeRecord& e : records) {
    Row row;
    if (e.kind == EpisodeKind::RobotReplay) {
      const auto old = index_.find(e.uid);
      if (old != index_.end() && rows_[old->second].source &&
          present.count(rows_[old->second].source->human_uid) != 0) {
        row.source = rows_[old->second].source;
      } else {
        row.source = backend.source_of(e.uid);
      }
    }
    row.record = std::move(e);
    fresh.push_back(std::move(row));
  }
  std::unordered_map<std::string, std::size_t> fresh_index;
  for (std::size_t i = 0; i < fresh.size(); ++i) fresh_index.emplace(fresh[i].record.uid, i);
  for (const Row& r : fresh) {
    if (!r.source) continue;
    const auto human = fresh_index.find(r.source->human_uid);
    if (human != fresh_index.end()) fresh[human->second].replays.push_back(*r.source);
  }
  // The catalog lists by start time, so each human's replays are already oldest first.

  // Nothing below throws: the model is changed only once the backend has answered.
  ReloadCounts counts;
  for (int i = rowCount() - 1; i >= 0; --i) {
    if (fresh_index.count(rows_[static_cast<std::size_t>(i)].record.uid) != 0) continue;
    beginRemoveRows({}, i, i);
    rows_.erase(rows_.begin() + i);
    endRemoveRows();
    ++counts.removed;
  }
  rebuildIndex();
  std::vector<Row*> added;
  for (Row& r : fresh) {
    const auto old = index_.find(r.record.uid);
    if (old == index_.end()) {
      added.push_back(&r);
      continue;
    }
    Row& current = rows_[old->second];
    if (same_record(current.record, r.record) && same_links(current, r)) continue;
    current = std::move(r);
    const int row = static_cast<int>(old->second);
    emit dataChanged(index(row, 0), index(row, kColumnCount - 1));
    ++counts.changed;
  }
  if (!added.empty()) {
    const int first = rowCount();
    beginInsertRows({}, first, first + static_cast<int>(added.size()) - 1);
    for (Row* r : added) rows_.push_back(std::move(*r));
    rebuildIndex();
    endInsertRows();
    counts.inserted = added.size();
  }
  return counts;
}

void EpisodeTableModel::rebuildIndex() {
  index_.clear();
  for (std::size_t i = 0; i < rows_.size(); ++i) index_.emplace(rows_[i].record.uid, i);
}

std::optional<int> EpisodeTableModel::rowOf(const std::string& uid) const {
  const auto it = index_.find(uid);
  if (it == index_.end()) return std::nullopt;
  return static_cast<int>(it->second);
}

int EpisodeTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(rows_.size());
}

int EpisodeTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumnCount;
}

QVariant EpisodeTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  switch (section) {
    case kStarted:
      return tr("Started");
    case kDuration:
      return tr("Duration (s)");
    case kKind:
      return tr("Kind");
    case kTask:
      return tr("Task");
    case kObject:
      return tr("Object");
    case kOperator:
      return tr("Operator");
    case kStatus:
      return tr("Status");
    case kLabel:
      return tr("Label");
    case kTrim:
      return tr("Trim");
    case kNotes:
      return tr("Notes");
    case kLink:
      return tr("Replays / source");
    default:
      return {};
  }
}

Qt::ItemFlags EpisodeTableModel::flags(const QModelIndex& index) const {
  Qt::ItemFlags f = QAbstractTableModel::flags(index);
  if (index.isValid() && index.column() == kNotes) f |= Qt::ItemIsEditable;
  return f;
}

bool EpisodeTableModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (!index.isValid() || index.column() != kNotes || role != Qt::EditRole) return false;
  const Row& row = rowAt(index.row());
  const QString notes = value.toString();
  if (notes == q(row.record.notes)) return false;
  emit noteEditRequested(q(row.record.uid), notes);
  return false;
}

QVariant EpisodeTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount() || index.column() >= kColumnCount) return {};
  const Row& row = rowAt(index.row());
  switch (role) {
    case Qt::DisplayRole:
      return display(row, index.column());
    case Qt::EditRole:
      return index.column() == kNotes ? q(row.record.notes) : display(row, index.column());
    case SortRole:
      return sortValue(row, index.column());
    case UidRole:
      return q(row.record.uid);
    case Qt::ToolTipRole:
      return toolTip(row, index.column());
    case Qt::ForegroundRole:
      return foreground(row, index.column());
    case Qt::FontRole:
      if (row.record.status == EpisodeStatus::Discarded) {
        QFont italic;
        italic.setItalic(true);
        return italic;
      }
      return {};
    case Qt::TextAlignmentRole:
      if (index.column() == kDuration) return int(Qt::AlignRight | Qt::AlignVCenter);
      return {};
    default:
      return {};
  }
}

QVariant EpisodeTableModel::display(const Row& row, int column) const {
  const EpisodeRecord& e = row.record;
  switch (column) {
    case kStarted:
      return started_text(e.started_ns);
    case kDuration:
      if (e.status == EpisodeStatus::Recording) return tr("recording");
      if (const auto d = duration_ns(e)) return seconds_text(*d);
      return {};
    case kKind:
      return kindText(e.kind);
    case kTask:
      return q(e.task);
    case kObject:
      return q(e.object);
    case kOperator:
      return q(e.operator_name);
    case kStatus:
      return q(std::string(episode_status_name(e.status)));
    case kLabel:
      return labelText(e.success);
    case kTrim:
      return trim_text(e);
    case kNotes:
      return first_line(e.notes);
    case kLink:
      if (row.source) return QStringLiteral("\u2190 ") + q(row.source->human_uid);
      if (row.replays.size() == 1) return tr("\u2192 1 replay");
      if (!row.replays.empty()) return tr("\u2192 %1 replays").arg(row.replays.size());
      return {};
    default:
      return {};
  }
}

QVariant EpisodeTableModel::sortValue(const Row& row, int column) const {
  const EpisodeRecord& e = row.record;
  switch (column) {
    case kStarted:
      return qlonglong(e.started_ns);
    case kDuration: {
      // Still recording sorts as the longest: it is the one growing.
      if (e.status == EpisodeStatus::Recording)
        return qlonglong(std::numeric_limits<TimeNs>::max());
      const auto d = duration_ns(e);
      return qlonglong(d ? *d : -1);
    }
    case kLabel:
      return !e.success ? 0 : *e.success ? 2 : 1;
    case kTrim: {
      if (!e.trim_in_ns && !e.trim_out_ns) return qlonglong(-1);
      return qlonglong(e.trim_in_ns.value_or(0));
    }
    case kLink:
      if (row.source) return QStringLiteral("0 ") + q(row.source->human_uid);
      return QStringLiteral("1 %1").arg(row.replays.size(), 6, 10, QLatin1Char('0'));
    default:
      return display(row, column).toString().toLower();
  }
}

QVariant EpisodeTableModel::toolTip(const Row& row, int column) const {
  const EpisodeRecord& e = row.record;
  switch (column) {
    case kNotes:
      return e.notes.empty() ? QVariant() : QVariant(q(e.notes));
    case kStatus:
      if (e.status == EpisodeStatus::Discarded && e.status_before_discard) {
        return tr("In the bin; restore puts it back as %1")
            .arg(q(std::string(episode_status_name(*e.status_before_discard))));
      }
      return {};
    case kLink: {
      QStringList lines;
      if (row.source) {
        lines << tr("Replay of %1 through mapping %2")
                     .arg(q(row.source->human_uid), q(row.source->mapping_uid));
      }
      for (const ReplayLink& r : row.replays) {
        lines << tr("Replayed as %1 through mapping %2").arg(q(r.replay_uid), q(r.mapping_uid));
      }
      return lines.isEmpty() ? QVariant() : QVariant(lines.join(QLatin1Char('\n')));
    }
    default:
      return tr("%1\n%2").arg(q(e.uid), q(e.relative_path));
  }
}

QVariant EpisodeTableModel::foreground(const Row& row, int column) const {
  const EpisodeRecord& e = row.record;
  if (e.status == EpisodeStatus::Discarded) return QBrush(QColor(0x90, 0x90, 0x90));
  if (column == kKind || column == kLink) {
    // The human / robot palette of every other view.
    if (e.kind == EpisodeKind::HumanDemo) return QBrush(trace_colors::human());
    if (e.kind == EpisodeKind::RobotReplay) return QBrush(trace_colors::robot().darker(115));
  }
  if (column == kLabel && e.success) {
    return QBrush(*e.success ? QColor(0x2c, 0x8a, 0x2c) : QColor(0xc6, 0x28, 0x28));
  }
  return {};
}

}  // namespace seedumi
