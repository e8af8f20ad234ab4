#include "widgets/browser/episode_filter_proxy.hpp"

#include <algorithm>
#include <cctype>

#include "widgets/browser/episode_table_model.hpp"

namespace seedumi {
namespace {

bool contains_ascii_ci(const std::string& haystack, const std::string& needle) {
  const auto it = std::search(haystack.begin(), haystack.end(), needle.begin(), needle.end(),
                              [](char a, char b) {
                                return std::tolower(static_cast<unsigned char>(a)) ==
                                       std::tolower(static_cast<unsigned char>(b));
                              });
  return it != haystack.end();
}

}  // namespace

bool browser_filter_accepts(const BrowserFilter& f, const EpisodeRecord& e) {
  if (f.status) {
    if (e.status != *f.status) return false;
  } else if (f.discarded == DiscardedEpisodes::Exclude && e.status == EpisodeStatus::Discarded) {
    return false;
  }
  if (f.kind && e.kind != *f.kind) return false;
  if (f.task && e.task != *f.task) return false;
  switch (f.label) {
    case SuccessFilter::Any:
      break;
    case SuccessFilter::Success:
      if (e.success != std::optional<bool>(true)) return false;
      break;
    case SuccessFilter::Failure:
      if (e.success != std::optional<bool>(false)) return false;
      break;
    case SuccessFilter::Unlabelled:
      if (e.success) return false;
      break;
  }
  if (f.since_ns && e.started_ns < *f.since_ns) return false;
  if (f.until_ns && e.started_ns >= *f.until_ns) return false;
  if (!f.text.empty()) {
    const bool hit = contains_ascii_ci(e.uid, f.text) || contains_ascii_ci(e.notes, f.text) ||
                     contains_ascii_ci(e.operator_name, f.text) ||
                     contains_ascii_ci(e.task, f.text) || contains_ascii_ci(e.object, f.text);
    if (!hit) return false;
  }
  return true;
}

EpisodeFilterProxy::EpisodeFilterProxy(QObject* parent) : QSortFilterProxyModel(parent) {
  setSortRole(EpisodeTableModel::SortRole);
  // Rows that change (a label set, a replay linked) move to their sorted place at once.
  setDynamicSortFilter(true);
}

void EpisodeFilterProxy::setFilter(BrowserFilter filter) {
  filter_ = std::move(filter);
  invalidateFilter();
}

bool EpisodeFilterProxy::filterAcceptsRow(int source_row, const QModelIndex&) const {
  const auto* model = qobject_cast<const EpisodeTableModel*>(sourceModel());
  if (model == nullptr || source_row >= model->rowCount()) return false;
  return browser_filter_accepts(filter_, model->recordAt(source_row));
}

}  // namespace seedumi
