#pragma once
// Filters and sorts the episode table on the client side: the model holds the
// whole catalog (bin included), so changing a filter never waits on SQLite and
// the free-text search can look at the uid too, which the catalog's text
// filter does not.
#include <optional>
#include <string>

#include <QSortFilterProxyModel>

#include "core/catalog/catalog_types.hpp"

namespace seedumi {

struct BrowserFilter {
  std::optional<std::string> task;
  std::optional<EpisodeKind> kind;
  // Discarded lists the bin whatever `discarded` says, as in the catalog.
  std::optional<EpisodeStatus> status;
  SuccessFilter label = SuccessFilter::Any;
  std::optional<TimeNs> since_ns;  // started_ns >= since_ns
  std::optional<TimeNs> until_ns;  // started_ns < until_ns
  // Case-insensitive substring of uid, notes, operator, task or object.
  std::string text;
  DiscardedEpisodes discarded = DiscardedEpisodes::Exclude;
};

bool browser_filter_accepts(const BrowserFilter& filter, const EpisodeRecord& episode);

class EpisodeFilterProxy : public QSortFilterProxyModel {
  Q_OBJECT
 public:
  explicit EpisodeFilterProxy(QObject* parent = nullptr);

  void setFilter(BrowserFilter filter);
  const BrowserFilter& filter() const { return filter_; }

 protected:
  bool filterAcceptsRow(int source_row, const QModelIndex& source_parent) const override;

 private:
  BrowserFilter filter_;
};

}  // namespace seedumi
