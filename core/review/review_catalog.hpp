#pragma once
// What the review needs from the catalog, as a small interface so the panel
// can be driven by the real catalog or by a test double: where an episode's
// folder is, its trim and its reviewers' markers (read and write), and its
// replays.
#include <filesystem>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/review/trim.hpp"

namespace seedumi {

struct ReviewListing {
  std::string uid;
  EpisodeKind kind = EpisodeKind::HumanDemo;
  std::string label;  // "2026-12-12T04:50:12Z  screw_driving / rigid_block  human_demo"
};

class ReviewCatalog {
 public:
  virtual ~ReviewCatalog() = default;
  // ConfigError naming the uid when unknown or without files.
  virtual std::filesystem::path episode_folder(const std::string& uid) const = 0;
  virtual EpisodeKind kind(const std::string& uid) const = 0;
  virtual TrimSpan trim(const std::string& uid) const = 0;
  virtual void set_trim(const std::string& uid, const TrimSpan& trim) = 0;
  virtual std::vector<std::string> replays_of(const std::string& human_uid) const = 0;
  // Catalog::add_marker / remove_marker / markers_of (ConfigError likewise).
  virtual std::vector<EpisodeMarker> markers(const std::string& uid) const = 0;
  virtual std::int64_t add_marker(const std::string& uid, TimeNs t_ns,
                                  const std::string& label) = 0;
  virtual void remove_marker(const std::string& uid, std::int64_t marker_id) = 0;
  // Episodes with files, newest first, for "Open episode…".
  virtual std::vector<ReviewListing> reviewable_episodes() const = 0;
};

// The catalog of a data root. Both references must outlive this object.
class CatalogReview final : public ReviewCatalog {
 public:
  CatalogReview(Catalog& catalog, std::filesystem::path data_root);
  std::filesystem::path episode_folder(const std::string& uid) const override;
  EpisodeKind kind(const std::string& uid) const override;
  TrimSpan trim(const std::string& uid) const override;
  void set_trim(const std::string& uid, const TrimSpan& trim) override;
  std::vector<std::string> replays_of(const std::string& human_uid) const override;
  std::vector<EpisodeMarker> markers(const std::string& uid) const override;
  std::int64_t add_marker(const std::string& uid, TimeNs t_ns, const std::string& label) override;
  void remove_marker(const std::string& uid, std::int64_t marker_id) override;
  std::vector<ReviewListing> reviewable_episodes() const override;

 private:
  EpisodeRecord record(const std::string& uid) const;
  Catalog& catalog_;
  std::filesystem::path root_;
};

}  // namespace seedumi
