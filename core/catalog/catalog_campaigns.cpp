// Evaluation campaigns (schema version 5): definitions, cells, and the
// rollout episodes filed for each cell (core/eval reads them back to resume
// and to report).
#include <string>

#include "core/catalog/catalog_internal.hpp"
#include "core/errors.hpp"
#include "core/time/clock.hpp"

namespace seedumi {

using catalog_sql::Database;
using catalog_sql::Statement;
using catalog_sql::Transaction;
using namespace catalog_detail;

namespace {

std::string cell_name(const std::string& campaign, const std::string& task,
                      const std::string& backbone, ExportCondition condition) {
  return "campaign '" + campaign + "' cell " + task + " / " + backbone + " / " +
         std::string(export_condition_name(condition));
}

bool campaign_exists(Database& db, const std::string& name) {
  Statement q(db, "SELECT 1 FROM eval_campaigns WHERE name = ?");
  q.bind_text(1, name);
  return q.step();
}

void require_campaign(Database& db, const std::string& name) {
  if (!campaign_exists(db, name))
    throw ConfigError("catalog " + db.name() + " has no campaign '" + name + "'");
}

ExportCondition condition_column(const Database& db, const Statement& q, int column) {
  const std::string text = q.column_text(column);
  const auto c = export_condition_from_name(text);
  if (!c) throw FormatError("catalog " + db.name() + ": unknown campaign condition '" + text + "'");
  return *c;
}

void insert_cell(Database& db, const EvalCellRecord& cell) {
  if (cell.rollouts < 1)
    throw ConfigError(cell_name(cell.campaign, cell.task, cell.backbone, cell.condition) +
                      ": rollouts must be >= 1, not " + std::to_string(cell.rollouts));
  Statement exists(db,
                   "SELECT 1 FROM eval_cells WHERE campaign = ? AND task = ? AND backbone = ? "
                   "AND condition = ?");
  exists.bind_text(1, cell.campaign)
      .bind_text(2, cell.task)
      .bind_text(3, cell.backbone)
      .bind_text(4, export_condition_name(cell.condition));
  if (exists.step())
    throw ConfigError(cell_name(cell.campaign, cell.task, cell.backbone, cell.condition) +
                      " is given twice");
  Statement insert(db,
                   "INSERT INTO eval_cells (campaign, task, backbone, condition, policy, rollouts) "
                   "VALUES (?, ?, ?, ?, ?, ?)");
  insert.bind_text(1, cell.campaign)
      .bind_text(2, cell.task)
      .bind_text(3, cell.backbone)
      .bind_text(4, export_condition_name(cell.condition))
      .bind_text(5, cell.policy)
      .bind_int64(6, cell.rollouts)
      .run();
}

}  // namespace

void Catalog::register_campaign(const EvalCampaignRecord& campaign,
                                const std::vector<EvalCellRecord>& cells) {
  auto& db = impl_->db;
  check_uid("campaign name", campaign.name);
  if (cells.empty()) throw ConfigError("campaign '" + campaign.name + "' has no cells");
  Transaction tx(db);
  if (const auto existing = get_campaign(campaign.name)) {
    if (existing->definition_json != campaign.definition_json)
      throw ConfigError("catalog " + db.name() + " already has a campaign '" + campaign.name +
                        "' with a different definition; give the new one another name");
    return;  // the same campaign again: a resumed run
  }
  Statement insert(
      db, "INSERT INTO eval_campaigns (name, definition_json, created_ns) VALUES (?, ?, ?)");
  insert.bind_text(1, campaign.name)
      .bind_text(2, campaign.definition_json)
      .bind_int64(3, realtime_now_ns())
      .run();
  for (EvalCellRecord cell : cells) {
    cell.campaign = campaign.name;
    insert_cell(db, cell);
  }
  tx.commit();
}

std::optional<EvalCampaignRecord> Catalog::get_campaign(const std::string& name) const {
  Statement q(impl_->db,
              "SELECT name, definition_json, created_ns FROM eval_campaigns WHERE name = ?");
  q.bind_text(1, name);
  if (!q.step()) return std::nullopt;
  return EvalCampaignRecord{q.column_text(0), q.column_text(1), q.column_int64(2)};
}

std::vector<EvalCampaignRecord> Catalog::campaigns() const {
  Statement q(impl_->db,
              "SELECT name, definition_json, created_ns FROM eval_campaigns "
              "ORDER BY created_ns, name");
  std::vector<EvalCampaignRecord> out;
  while (q.step()) out.push_back({q.column_text(0), q.column_text(1), q.column_int64(2)});
  return out;
}

std::vector<EvalCellRecord> Catalog::campaign_cells(const std::string& name) const {
  auto& db = impl_->db;
  catalog_sql::ReadTransaction snapshot(db);
  require_campaign(db, name);
  Statement q(db,
              "SELECT campaign, task, backbone, condition, policy, rollouts FROM eval_cells "
              "WHERE campaign = ? ORDER BY id");
  q.bind_text(1, name);
  std::vector<EvalCellRecord> out;
  while (q.step()) {
    out.push_back({q.column_text(0), q.column_text(1), q.column_text(2), condition_column(db, q, 3),
                   q.column_text(4), static_cast<int>(q.column_int64(5))});
  }
  return out;
}

void Catalog::add_campaign_rollout(const EvalRolloutRecord& rollout) {
  auto& db = impl_->db;
  Transaction tx(db);
  const std::string where =
      cell_name(rollout.campaign, rollout.task, rollout.backbone, rollout.condition);
  Statement cell(db,
                 "SELECT id FROM eval_cells WHERE campaign = ? AND task = ? AND backbone = ? "
                 "AND condition = ?");
  cell.bind_text(1, rollout.campaign)
      .bind_text(2, rollout.task)
      .bind_text(3, rollout.backbone)
      .bind_text(4, export_condition_name(rollout.condition));
  if (!cell.step()) throw ConfigError("catalog " + db.name() + " has no " + where);
  const std::int64_t cell_id = cell.column_int64(0);
  const EpisodeRecord episode = require_episode(db, rollout.episode_uid);
  if (episode.kind != EpisodeKind::Rollout)
    throw ConfigError(where + ": episode '" + rollout.episode_uid + "' is a " +
                      std::string(episode_kind_name(episode.kind)) + ", not a rollout");
  Statement filed(db, "SELECT 1 FROM eval_rollouts WHERE episode_uid = ?");
  filed.bind_text(1, rollout.episode_uid);
  if (filed.step())
    throw ConfigError("episode '" + rollout.episode_uid + "' is already filed in a campaign");
  Statement insert(db,
                   "INSERT INTO eval_rollouts (cell_id, episode_uid, end_reason, filed_ns) "
                   "VALUES (?, ?, ?, ?)");
  insert.bind_int64(1, cell_id)
      .bind_text(2, rollout.episode_uid)
      .bind_text(3, rollout.end)
      .bind_int64(4, realtime_now_ns())
      .run();
  tx.commit();
}

std::vector<EvalRolloutRecord> Catalog::campaign_rollouts(const std::string& name) const {
  auto& db = impl_->db;
  catalog_sql::ReadTransaction snapshot(db);
  require_campaign(db, name);
  Statement q(db,
              "SELECT c.campaign, c.task, c.backbone, c.condition, r.episode_uid, r.end_reason, "
              "r.filed_ns FROM eval_rollouts r JOIN eval_cells c ON c.id = r.cell_id "
              "WHERE c.campaign = ? ORDER BY r.filed_ns, r.rowid");
  q.bind_text(1, name);
  std::vector<EvalRolloutRecord> out;
  while (q.step()) {
    out.push_back({q.column_text(0), q.column_text(1), q.column_text(2), condition_column(db, q, 3),
                   q.column_text(4), q.column_text(5), q.column_int64(6)});
  }
  return out;
}

}  // namespace seedumi
