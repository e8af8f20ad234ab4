#include "core/review/review_catalog.hpp"

#include "core/errors.hpp"

namespace seedumi {

CatalogReview::CatalogReview(Catalog& catalog, std::filesystem::path data_root)
    : catalog_(catalog), root_(std::move(data_root)) {}

EpisodeRecord CatalogReview::record(const std::string& uid) const {
  auto r = catalog_.get_episode(uid);
  if (!r)
    throw ConfigError("episode " + uid + " is not in the catalog " + catalog_.path().string());
  return *r;
}

std::filesystem::path CatalogReview::episode_folder(const std::string& uid) const {
  const EpisodeRecord r = record(uid);
  if (r.relative_path.empty()) {
    throw ConfigError("episode " + uid + " has no files (status " +
                      std::string(episode_status_name(r.status)) + ")");
  }
  return root_ / r.relative_path;
}

EpisodeKind CatalogReview::kind(const std::string& uid) const {
  return record(uid).kind;
}

TrimSpan CatalogReview::trim(const std::string& uid) const {
  const EpisodeRecord r = record(uid);
  return {r.trim_in_ns, r.trim_out_ns};
}

void CatalogReview::set_trim(const std::string& uid, const TrimSpan& trim) {
  catalog_.set_trim(uid, trim.in_ns, trim.out_ns);
}

std::vector<std::string> CatalogReview::replays_of(const std::string& human_uid) const {
  std::vector<std::string> out;
  for (const ReplayLink& link : catalog_.replays_of(human_uid)) out.push_back(link.replay_uid);
  return out;
}

std::vector<EpisodeMarker> CatalogReview::markers(const std::string& uid) const {
  return catalog_.markers_of(uid);
}

std::int64_t CatalogReview::add_marker(const std::string& uid, TimeNs t_ns,
                                       const std::string& label) {
  return catalog_.add_marker(uid, t_ns, label);
}

void CatalogReview::remove_marker(const std::string& uid, std::int64_t marker_id) {
  catalog_.remove_marker(uid, marker_id);
}

std::vector<ReviewListing> CatalogReview::reviewable_episodes() const {
  EpisodeFilter filter;
  filter.sort_direction = SortDirection::Descending;
  std::vector<ReviewListing> out;
  for (const EpisodeRecord& r : catalog_.list_episodes(filter)) {
    if (r.relative_path.empty() || r.status == EpisodeStatus::Recording) continue;
    std::string what = r.task.empty() ? std::string("-") : r.task;
    if (!r.object.empty()) what += " / " + r.object;
    out.push_back(
        {r.uid, r.kind,
         format_utc(r.started_ns) + "  " + what + "  " + std::string(episode_kind_name(r.kind))});
  }
  return out;
}

}  // namespace seedumi
