#pragma once
// A real catalog in a temporary folder with a known set of episodes, shared
// by the browser tests. Times are local (the browser's date filter is in the
// user's days): 2026-03-10 .. 2026-03-12.
#include <optional>
#include <string>
#include <vector>

#include <QDate>
#include <QDateTime>
#include <QTime>

#include "app/studio/catalog_episode_backend.hpp"
#include "core/catalog/catalog.hpp"
#include "tests/core/temp_dir.hpp"

namespace seedumi::test {

inline TimeNs local_ns(int day, int hour, int minute = 0) {
  const QDateTime t(QDate(2026, 3, day), QTime(hour, minute));
  return TimeNs(t.toMSecsSinceEpoch()) * 1'000'000;
}

struct EpisodeSpec {
  std::string uid;
  EpisodeKind kind = EpisodeKind::HumanDemo;
  std::string task;
  std::string object;
  std::string operator_name;
  TimeNs started_ns = 0;
  double duration_s = 1.0;
  // nullopt: still recording
  std::optional<EpisodeStatus> status = EpisodeStatus::Complete;
  std::optional<bool> success;
  std::string notes;
};

inline void add_episode(Catalog& catalog, const EpisodeSpec& s) {
  EpisodeRecord e;
  e.uid = s.uid;
  e.kind = s.kind;
  e.task = s.task;
  e.object = s.object;
  e.operator_name = s.operator_name;
  e.started_ns = s.started_ns;
  e.success = s.success;
  e.notes = s.notes;
  catalog.begin_episode(e);
  if (!s.status) return;
  const EpisodeStatus finished =
      *s.status == EpisodeStatus::Discarded ? EpisodeStatus::Complete : *s.status;
  catalog.finish_episode(s.uid, finished, s.started_ns + TimeNs(s.duration_s * 1e9),
                         "episodes/" + s.uid);
  if (*s.status == EpisodeStatus::Discarded) catalog.discard(s.uid);
}

// h1..h3 human demos, b1 babbling, d1 in the bin.
class BrowserTestCatalog {
 public:
  BrowserTestCatalog() : catalog_(dir_ / "catalog.sqlite"), backend_(catalog_) {
    add_episode(catalog_,
                {"ep-h1", EpisodeKind::HumanDemo, "screw_driving", "rigid_block", "alice",
                 local_ns(10, 9), 5.0, EpisodeStatus::Complete, true, "grip slipped at the end"});
    add_episode(catalog_, {"ep-h2", EpisodeKind::HumanDemo, "airpods_insertion", "marker_pen",
                           "bob", local_ns(11, 9), 3.0, EpisodeStatus::Complete, std::nullopt, ""});
    add_episode(catalog_, {"ep-h3", EpisodeKind::HumanDemo, "screw_driving", "", "alice",
                           local_ns(12, 9), 8.0, EpisodeStatus::Recovered, false, ""});
    add_episode(catalog_, {"ep-b1", EpisodeKind::Babbling, "", "", "bob", local_ns(12, 10), 10.0,
                           EpisodeStatus::Complete, std::nullopt, ""});
    add_episode(catalog_, {"ep-d1", EpisodeKind::HumanDemo, "ball_throwing", "rubber_ball", "carol",
                           local_ns(12, 11), 2.0, EpisodeStatus::Discarded, std::nullopt,
                           "dropped the ball"});
  }

  const std::filesystem::path& dir() const { return dir_.path(); }
  Catalog& catalog() { return catalog_; }
  CatalogEpisodeBackend& backend() { return backend_; }
  EpisodeRecord get(const std::string& uid) const { return *catalog_.get_episode(uid); }

 private:
  TempDir dir_{"seedumi-browser"};
  Catalog catalog_;
  CatalogEpisodeBackend backend_;
};

}  // namespace seedumi::test
