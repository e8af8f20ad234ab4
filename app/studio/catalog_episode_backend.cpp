#include "app/studio/catalog_episode_backend.hpp"

namespace seedumi {

std::vector<EpisodeRecord> CatalogEpisodeBackend::list(const EpisodeFilter& filter) const {
  return catalog_.list_episodes(filter);
}

std::vector<TaskRecord> CatalogEpisodeBackend::tasks() const {
  return catalog_.tasks();
}

void CatalogEpisodeBackend::set_success(const std::string& uid, std::optional<bool> success) {
  catalog_.set_success(uid, success);
}

void CatalogEpisodeBackend::set_notes(const std::string& uid, const std::string& notes) {
  catalog_.set_notes(uid, notes);
}

void CatalogEpisodeBackend::discard(const std::string& uid) {
  catalog_.discard(uid);
}

void CatalogEpisodeBackend::restore(const std::string& uid) {
  catalog_.restore(uid);
}

std::optional<ReplayLink> CatalogEpisodeBackend::source_of(const std::string& replay_uid) const {
  return catalog_.source_of(replay_uid);
}

std::vector<EpisodeExport> CatalogEpisodeBackend::exports_of(const std::string& uid) const {
  return catalog_.exports_of_episode(uid);
}

}  // namespace seedumi
