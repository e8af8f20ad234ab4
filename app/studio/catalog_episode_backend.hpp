#pragma once
// The browser's backend over a real catalog. The catalog is borrowed: in the
// studio it is the recording session's, used on the same (GUI) thread.
#include "core/catalog/catalog.hpp"
#include "widgets/browser/episode_backend.hpp"

namespace seedumi {

class CatalogEpisodeBackend final : public EpisodeCatalogBackend {
 public:
  explicit CatalogEpisodeBackend(Catalog& catalog) : catalog_(catalog) {}

  std::vector<EpisodeRecord> list(const EpisodeFilter& filter) const override;
  std::vector<TaskRecord> tasks() const override;
  void set_success(const std::string& uid, std::optional<bool> success) override;
  void set_notes(const std::string& uid, const std::string& notes) override;
  void discard(const std::string& uid) override;
  void restore(const std::string& uid) override;
  std::optional<ReplayLink> source_of(const std::string& replay_uid) const override;
  std::vector<EpisodeExport> exports_of(const std::string& uid) const override;

 private:
  Catalog& catalog_;
};

}  // namespace seedumi
