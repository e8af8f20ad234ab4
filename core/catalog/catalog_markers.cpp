// Reviewers' timeline markers (schema version 2): episode-relative times,
// checked against the episode's length in the catalog.
#include <string>

#include "core/catalog/catalog_internal.hpp"
#include "core/errors.hpp"
#include "core/time/clock.hpp"

namespace seedumi {

using catalog_sql::Statement;
using catalog_sql::Transaction;
using namespace catalog_detail;

std::int64_t Catalog::add_marker(const std::string& uid, TimeNs t_ns, const std::string& label) {
  auto& db = impl_->db;
  if (label.size() > kMaxMarkerLabelBytes) {
    throw ConfigError("marker label for episode '" + uid + "' is " + std::to_string(label.size()) +
                      " bytes, more than " + std::to_string(kMaxMarkerLabelBytes));
  }
  Transaction tx(db);
  const EpisodeRecord episode = require_episode(db, uid);
  if (t_ns < 0) {
    throw ConfigError("marker at " + std::to_string(t_ns) + " ns is before the start of episode '" +
                      uid + "' (times are episode-relative, >= 0)");
  }
  if (episode.ended_ns) {
    const TimeNs length_ns = *episode.ended_ns - episode.started_ns;
    if (t_ns > length_ns) {
      throw ConfigError("marker at " + std::to_string(t_ns) + " ns is after the end of episode '" +
                        uid + "', which lasts " + std::to_string(length_ns) + " ns");
    }
  }
  Statement insert(db,
                   "INSERT INTO episode_markers (episode_uid, t_ns, label, created_ns) "
                   "VALUES (?, ?, ?, ?)");
  insert.bind_text(1, uid).bind_int64(2, t_ns).bind_text(3, label).bind_int64(4, realtime_now_ns());
  insert.run();
  const std::int64_t id = db.last_insert_id();
  tx.commit();
  return id;
}

void Catalog::remove_marker(const std::string& uid, std::int64_t marker_id) {
  auto& db = impl_->db;
  Transaction tx(db);
  require_episode(db, uid);
  Statement remove(db, "DELETE FROM episode_markers WHERE id = ? AND episode_uid = ?");
  remove.bind_int64(1, marker_id).bind_text(2, uid).run();
  if (db.changes() == 0) {
    throw ConfigError("episode '" + uid + "' has no marker with id " + std::to_string(marker_id));
  }
  tx.commit();
}

std::vector<EpisodeMarker> Catalog::markers_of(const std::string& uid) const {
  auto& db = impl_->db;
  catalog_sql::ReadTransaction snapshot(db);
  require_episode(db, uid);
  Statement query(db,
                  "SELECT id, episode_uid, t_ns, label, created_ns FROM episode_markers "
                  "WHERE episode_uid = ? ORDER BY t_ns, id");
  query.bind_text(1, uid);
  std::vector<EpisodeMarker> out;
  while (query.step()) {
    out.push_back({query.column_int64(0), query.column_text(1), query.column_int64(2),
                   query.column_text(3), query.column_int64(4)});
  }
  return out;
}

}  // namespace seedumi
