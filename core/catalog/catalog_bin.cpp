// The bin (discard, restore, empty) and replay links between episodes.
#include "core/catalog/catalog_internal.hpp"
#include "core/errors.hpp"

namespace seedumi {
namespace {

using catalog_sql::Database;
using catalog_sql::Statement;
using catalog_sql::Transaction;
using namespace catalog_detail;

ReplayLink read_link(const Statement& row) {
  return {row.column_text(0), row.column_text(1), row.column_text(2), row.column_int64(3)};
}

void refuse_recording(const Database& db, const EpisodeRecord& episode, std::string_view action) {
  throw ConfigError("cannot " + std::string(action) + " episode '" + episode.uid + "' in catalog " +
                    db.name() + ": it is still recording");
}

}  // namespace

void Catalog::discard(const std::string& uid) {
  auto& db = impl_->db;
  Transaction tx(db);
  const auto episode = require_episode(db, uid);
  if (episode.status == EpisodeStatus::Discarded) return;
  if (episode.status == EpisodeStatus::Recording) refuse_recording(db, episode, "discard");
  Statement update(db,
                   "UPDATE episodes SET status = ?, status_before_discard = ?, updated_ns = ? "
                   "WHERE uid = ?");
  update.bind_text(1, episode_status_name(EpisodeStatus::Discarded))
      .bind_text(2, episode_status_name(episode.status))
      .bind_int64(3, realtime_now_ns())
      .bind_text(4, uid)
      .run();
  tx.commit();
}

void Catalog::restore(const std::string& uid) {
  auto& db = impl_->db;
  Transaction tx(db);
  const auto episode = require_episode(db, uid);
  if (episode.status == EpisodeStatus::Recording) refuse_recording(db, episode, "restore");
  if (episode.status != EpisodeStatus::Discarded) return;
  Statement update(db,
                   "UPDATE episodes SET status = ?, status_before_discard = NULL, updated_ns = ? "
                   "WHERE uid = ?");
  // The schema guarantees a discarded row has its previous status.
  update.bind_text(1, episode_status_name(episode.status_before_discard.value()))
      .bind_int64(2, realtime_now_ns())
      .bind_text(3, uid)
      .run();
  tx.commit();
}

std::vector<EpisodeRecord> Catalog::bin_contents() const {
  return episodes_in_status(EpisodeStatus::Discarded);
}

std::size_t Catalog::empty_bin(const std::function<void(const EpisodeRecord&)>& delete_files) {
  auto& db = impl_->db;
  std::size_t removed = 0;
  for (const auto& listed : bin_contents()) {
    Transaction tx(db);
    // Another process may have restored or removed it since the listing.
    const auto episode = find_episode(db, listed.uid);
    if (!episode || episode->status != EpisodeStatus::Discarded) continue;
    // Files first: a failure here leaves the rows, so the bin still shows them.
    delete_files(*episode);
    Statement unlink(db, "DELETE FROM episode_links WHERE human_uid = ? OR replay_uid = ?");
    unlink.bind_text(1, episode->uid).bind_text(2, episode->uid).run();
    // The datasets keep their copy of it (and their export rows their
    // counts); only the catalog's note of where it went goes with it.
    Statement unexport(db, "DELETE FROM dataset_export_episodes WHERE episode_uid = ?");
    unexport.bind_text(1, episode->uid).run();
    Statement remove(db, "DELETE FROM episodes WHERE uid = ?");
    remove.bind_text(1, episode->uid).run();
    tx.commit();
    ++removed;
  }
  return removed;
}

void Catalog::link_replay(const std::string& human_uid, const std::string& replay_uid,
                          const std::string& mapping_uid) {
  auto& db = impl_->db;
  if (!mapping_uid.empty()) check_uid("mapping uid", mapping_uid);
  Transaction tx(db);
  const auto human = require_episode(db, human_uid);
  const auto replay = require_episode(db, replay_uid);
  if (human.kind != EpisodeKind::HumanDemo) {
    throw ConfigError("cannot link a replay to episode '" + human_uid + "': it is a " +
                      std::string(episode_kind_name(human.kind)) + " episode, not human_demo");
  }
  if (replay.kind != EpisodeKind::RobotReplay) {
    throw ConfigError("cannot link episode '" + replay_uid + "' as a replay: it is a " +
                      std::string(episode_kind_name(replay.kind)) + " episode, not robot_replay");
  }
  Statement existing(db, "SELECT human_uid FROM episode_links WHERE replay_uid = ?");
  existing.bind_text(1, replay_uid);
  if (existing.step()) {
    throw ConfigError("replay episode '" + replay_uid + "' is already linked to human episode '" +
                      existing.column_text(0) + "'");
  }
  Statement insert(db,
                   "INSERT INTO episode_links (human_uid, replay_uid, mapping_uid, created_ns) "
                   "VALUES (?, ?, ?, ?)");
  insert.bind_text(1, human_uid)
      .bind_text(2, replay_uid)
      .bind_text_or_null(3, mapping_uid)
      .bind_int64(4, realtime_now_ns())
      .run();
  tx.commit();
}

std::vector<ReplayLink> Catalog::replays_of(const std::string& human_uid) const {
  auto& db = impl_->db;
  catalog_sql::ReadTransaction snapshot(db);
  require_episode(db, human_uid);
  Statement query(db,
                  "SELECT l.human_uid, l.replay_uid, l.mapping_uid, l.created_ns "
                  "FROM episode_links l JOIN episodes e ON e.uid = l.replay_uid "
                  "WHERE l.human_uid = ? ORDER BY e.started_ns, e.id");
  query.bind_text(1, human_uid);
  std::vector<ReplayLink> out;
  while (query.step()) out.push_back(read_link(query));
  return out;
}

std::optional<ReplayLink> Catalog::source_of(const std::string& replay_uid) const {
  auto& db = impl_->db;
  catalog_sql::ReadTransaction snapshot(db);
  require_episode(db, replay_uid);
  Statement query(db,
                  "SELECT human_uid, replay_uid, mapping_uid, created_ns FROM episode_links "
                  "WHERE replay_uid = ?");
  query.bind_text(1, replay_uid);
  if (!query.step()) return std::nullopt;
  return read_link(query);
}

}  // namespace seedumi
