#pragma once
// The catalog's episodes as table rows, bin included (the proxy hides it).
// reload() updates the rows in place (insert, remove, change by uid) rather
// than resetting the model, so the user's selection, sort and scroll position
// survive the periodic refresh while another process records.
#include <cstddef>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <QAbstractTableModel>

#include "widgets/browser/episode_backend.hpp"

namespace seedumi {

class EpisodeTableModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column : int {
    kStarted = 0,
    kDuration,
    kKind,
    kTask,
    kObject,
    kOperator,
    kStatus,
    kLabel,
    kTrim,
    kNotes,
    kLink,
    kColumnCount
  };
  // SortRole: the raw value to order by (ns, not the formatted text). UidRole: the episode uid.
  enum Role : int { SortRole = Qt::UserRole + 1, UidRole };

  struct Row {
    EpisodeRecord record;
    std::optional<ReplayLink> source;  // robot replays: the human episode it replays
    std::vector<ReplayLink> replays;   // human demos: their robot replays, oldest first
  };
  struct ReloadCounts {
    std::size_t inserted = 0;
    std::size_t removed = 0;
    std::size_t changed = 0;
  };

  explicit EpisodeTableModel(QObject* parent = nullptr);

  // Reads every episode and the replay links. Throws what the backend throws;
  // the rows are then left as they were.
  ReloadCounts reload(const EpisodeCatalogBackend& backend);

  const Row& rowAt(int row) const { return rows_.at(static_cast<std::size_t>(row)); }
  const EpisodeRecord& recordAt(int row) const { return rowAt(row).record; }
  std::optional<int> rowOf(const std::string& uid) const;

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation,
                      int role = Qt::DisplayRole) const override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;
  // The notes cell is editable, but the model does not write the catalog: it
  // asks (noteEditRequested) and shows the new text after the next reload,
  // so a failed write never shows a note the catalog does not hold.
  bool setData(const QModelIndex& index, const QVariant& value, int role = Qt::EditRole) override;

  static QString kindText(EpisodeKind kind);
  static QString labelText(const std::optional<bool>& success);

 signals:
  void noteEditRequested(const QString& uid, const QString& notes);

 private:
  QVariant display(const Row& row, int column) const;
  QVariant sortValue(const Row& row, int column) const;
  QVariant toolTip(const Row& row, int column) const;
  QVariant foreground(const Row& row, int column) const;
  void rebuildIndex();

  std::vector<Row> rows_;
  std::unordered_map<std::string, std::size_t> index_;  // uid -> row
};

}  // namespace seedumi
