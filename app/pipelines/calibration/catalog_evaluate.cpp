// The evaluate stage: held-out human episodes replayed through each mapping, then scored.
#include <algorithm>
#include <cmath>
#include <map>

#include "app/pipelines/calibration/catalog_stages.hpp"
#include "app/pipelines/calibration/mapping_store.hpp"
#include "app/pipelines/calibration/paired_dataset.hpp"
#include "app/pipelines/calibration/paired_replay_catalog.hpp"
#include "core/episode/episode_reader.hpp"
#include "core/errors.hpp"
#include "core/storage/episode_store.hpp"
#include "drivers/sim/sim_params.hpp"

namespace seedumi {
namespace {

struct Candidate {
  std::string name;
  std::string mapping_uid;
  ReplayMappingSource source;
  std::size_t k = 0;
};

// Per paired row: in contact when some joint pushes harder than `fraction` of its effort limit.
// The recorded robot_joint_state is stamped like robot_encoders (replay_origin_host_ns + t), so
// the row in effect at the human sample's time t is the last one at or before it.
std::vector<std::uint8_t> contact_from_effort(const std::filesystem::path& replay_file,
                                              const std::vector<double>& t_s, double fraction) {
  const EpisodeReader reader = EpisodeReader::open(replay_file);
  const auto& extra = reader.header().header.extra;
  const auto origin = extra.find("replay_origin_host_ns");
  if (origin == extra.end() || !reader.has_stream("robot_joint_state"))
    throw FormatError(replay_file.string() +
                      ": no replay_origin_host_ns or robot_joint_state; not a paired replay");
  const TimeNs origin_ns = std::stoll(origin->second);
  const std::vector<JointStateSample> state =
      reader.read_joint_state("robot_joint_state", 0, reader.stream("robot_joint_state").rows);
  std::vector<TimeNs> t_rel(state.size());
  for (std::size_t i = 0; i < state.size(); ++i) t_rel[i] = state[i].t.host_ns - origin_ns;
  std::vector<std::uint8_t> contact(t_s.size(), 0);
  for (std::size_t r = 0; r < t_s.size(); ++r) {
    const auto at = static_cast<TimeNs>(std::llround(t_s[r] * 1e9));
    const auto later = std::upper_bound(t_rel.begin(), t_rel.end(), at);
    if (later == t_rel.begin()) continue;
    const JointStateSample& s = state[static_cast<std::size_t>(later - t_rel.begin()) - 1];
    contact[r] = effort_says_contact(s.effort_nm, fraction) ? 1U : 0U;
  }
  return contact;
}

// Rows whose time falls in the human episode's recorded operator contact (kOperatorContactExtra)
// are contact too; a demo without it leaves the flags as the effort rule set them.
void add_operator_contact(const std::filesystem::path& human_file, const std::vector<double>& t_s,
                          std::vector<std::uint8_t>& contact) {
  const EpisodeReader reader = EpisodeReader::open(human_file);
  const auto& extra = reader.header().header.extra;
  const auto it = extra.find(std::string(kOperatorContactExtra));
  if (it == extra.end() || it->second.empty()) return;
  std::vector<std::pair<double, double>> intervals;  // seconds, [start, end)
  std::size_t at = 0;
  const std::string& text = it->second;
  while (at < text.size()) {
    std::size_t comma = text.find(',', at);
    if (comma == std::string::npos) comma = text.size();
    const std::string item = text.substr(at, comma - at);
    const std::size_t dash = item.find('-');
    if (dash == std::string::npos)
      throw FormatError(human_file.string() + ": bad " + std::string(kOperatorContactExtra) +
                        " interval '" + item + "'");
    intervals.emplace_back(std::stod(item.substr(0, dash)) * 1e-3,
                           std::stod(item.substr(dash + 1)) * 1e-3);
    at = comma + 1;
  }
  for (std::size_t r = 0; r < t_s.size(); ++r)
    for (const auto& [begin, end] : intervals)
      if (t_s[r] >= begin - 5e-4 && t_s[r] < end - 5e-4) contact[r] = 1U;
}

std::vector<JointVector> joint_rows(const learn::Matrix& m) {
  std::vector<JointVector> out(m.rows);
  for (std::size_t r = 0; r < m.rows; ++r)
    for (std::size_t j = 0; j < kJointCount; ++j) out[r][j] = static_cast<double>(m.at(r, j));
  return out;
}

}  // namespace

bool effort_says_contact(const JointVector& effort_nm, double fraction) {
  static const HandDynamics dyn = robot_dynamics();
  for (std::size_t j = 0; j < kJointCount; ++j)
    if (std::abs(effort_nm[j]) > fraction * dyn.joints[j].effort_limit_nm) return true;
  return false;
}

namespace {

void check_evaluate_options(const EvaluateStageOptions& o) {
  if (!(o.contact_effort_fraction > 0.0 && o.contact_effort_fraction < 1.0))
    throw ConfigError("evaluate: the contact effort fraction must be in (0, 1)");
}

// One replay's rows on the shared clock: human and robot encoders and the contact flags.
struct ScoredRows {
  std::vector<JointVector> human, robot;
  std::vector<std::uint8_t> contact;
  void append(const ScoredRows& other) {
    human.insert(human.end(), other.human.begin(), other.human.end());
    robot.insert(robot.end(), other.robot.begin(), other.robot.end());
    contact.insert(contact.end(), other.contact.begin(), other.contact.end());
  }
};

ScoredRows rows_of_replay(const DataRoot& root, const EpisodeRecord& human,
                          const std::filesystem::path& replay_folder, std::size_t k,
                          double fraction) {
  PairingOptions po;
  po.history_length_k = k;
  const std::filesystem::path human_file = root.path() / human.relative_path / kEpisodeFile;
  const std::filesystem::path replay_file = replay_folder / kEpisodeFile;
  const PairedDataset d = build_paired_dataset(human_file, replay_file, po);
  ScoredRows rows;
  rows.human = joint_rows(d.e_h);
  rows.robot = joint_rows(d.e_r);
  rows.contact = contact_from_effort(replay_file, d.t_s, fraction);
  add_operator_contact(human_file, d.t_s, rows.contact);
  return rows;
}

// Overall and per object from the batch's complete replays.
MappingScore score_batch(const DataRoot& root, const Catalog& catalog,
                         const PairedReplayBatch& batch, const MappingToScore& m, double fraction) {
  MappingScore score;
  score.name = m.name;
  score.mapping_uid = m.mapping_uid;
  ScoredRows all;
  std::map<std::string, ScoredRows> by_object;
  for (const ReplayedEpisode& r : batch.replays) {
    if (r.end != ReplayEnd::Complete) continue;
    const EpisodeRecord h = *catalog.get_episode(r.human_uid);
    const ScoredRows rows =
        rows_of_replay(root, h, r.folder, m.mapping->history_length_k(), fraction);
    all.append(rows);
    if (!h.object.empty()) by_object[h.object].append(rows);
    score.replay_uids.push_back(r.replay_uid);
  }
  score.rows = all.human.size();
  score.contact_rows =
      static_cast<std::size_t>(std::count(all.contact.begin(), all.contact.end(), 1));
  if (!all.human.empty()) score.metrics = tracking_metrics(all.human, all.robot, all.contact);
  for (const auto& [object, rows] : by_object)
    if (!rows.human.empty())
      score.per_object.emplace(object, tracking_metrics(rows.human, rows.robot, rows.contact));
  return score;
}

}  // namespace

EvaluateStageResult score_mappings(const DataRoot& root, Catalog& catalog,
                                   const std::vector<std::string>& human_uids,
                                   const std::vector<MappingToScore>& mappings,
                                   const EvaluateStageOptions& o, const StageControl& control) {
  check_evaluate_options(o);
  check_replay_sources(catalog, human_uids);
  EvaluateStageResult out;
  out.contact_source =
      "robot_joint_state effort: |effort| > " + std::to_string(o.contact_effort_fraction) +
      " x the joint's effort limit on some joint, or the operator touching the object where the "
      "demo records it (" +
      std::string(kOperatorContactExtra) + ", the sim operator's demos)";
  const std::size_t total = mappings.size() * human_uids.size();
  for (std::size_t m = 0; m < mappings.size(); ++m) {
    if (control.cancelled()) {
      out.cancelled = true;
      break;
    }
    const MappingToScore& c = mappings[m];
    PairedReplayOptions ro;
    ro.rig = o.rig;
    ro.history_length_k = c.mapping->history_length_k();
    ro.cancel = control.cancel;
    ro.progress_every_ticks = 1000;
    ro.progress = [&](const PairedReplayProgress& p) {
      if (p.replay_uid.empty()) return;
      const auto h = catalog.get_episode(human_uids[p.episodes_done - 1]);
      control.report(stage_event(CalibrationStage::Evaluate,
                                 m * human_uids.size() + p.episodes_done, total, "episodes",
                                 c.name + " " + (h ? h->object : std::string())));
    };
    const PairedReplayBatch batch =
        replay_human_episodes(root, catalog, human_uids, *c.mapping, ro);
    MappingScore score = score_batch(root, catalog, batch, c, o.contact_effort_fraction);
    if (!score.replay_uids.empty()) out.scores.push_back(std::move(score));
    if (batch.cancelled) out.cancelled = true;
    if (!batch.error.empty()) out.error = c.name + ": " + batch.error;
    if (out.cancelled || !out.error.empty()) break;
  }
  return out;
}

EvaluateStageResult evaluate_mappings(const DataRoot& root, Catalog& catalog,
                                      const EvaluateStageOptions& o, const StageControl& control) {
  if (o.mapping_uids.empty() && o.polynomial_of.empty())
    throw ConfigError("evaluate: give at least one --mapping UID (or --polynomial-of UID)");
  check_evaluate_options(o);
  check_replay_sources(catalog, o.human_uids);
  // Every mapping is resolved and loaded before the robot moves, so a bad uid records nothing.
  std::vector<Candidate> candidates;
  for (const std::string& uid : o.mapping_uids) {
    const StoredMapping m = find_stored_mapping(root, catalog, uid);
    const std::size_t k = stored_history_length(m.folder);
    candidates.push_back({uid, uid, {ReplayMappingKind::Learned, m.folder}, k});
  }
  if (!o.polynomial_of.empty()) {
    const StoredMapping m = find_stored_mapping(root, catalog, o.polynomial_of);
    const std::filesystem::path file = m.folder / kPolynomialFileName;
    if (!std::filesystem::is_regular_file(file))
      throw ConfigError("evaluate: mapping '" + o.polynomial_of + "' has no " +
                        std::string(kPolynomialFileName) + " in " + m.folder.string());
    // The polynomial reads e_t only; K just has to match the replay's history builder.
    candidates.push_back({o.polynomial_of + ".polynomial",
                          o.polynomial_of,
                          {ReplayMappingKind::Polynomial, file},
                          kDefaultReplayHistoryK});
  }
  std::vector<ReplayMapping> loaded;
  for (const Candidate& c : candidates)
    loaded.push_back(ReplayMapping::load(c.source, c.k, c.name));
  std::vector<MappingToScore> mappings;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    mappings.push_back({candidates[i].name, candidates[i].mapping_uid, &loaded[i]});
  return score_mappings(root, catalog, o.human_uids, mappings, o, control);
}

nlohmann::json to_json(const EvaluateStageResult& r) {
  nlohmann::json scores = nlohmann::json::array();
  for (const MappingScore& s : r.scores)
    scores.push_back({{"name", s.name},
                      {"mapping_uid", s.mapping_uid},
                      {"replay_uids", s.replay_uids},
                      {"rows", s.rows},
                      {"contact_rows", s.contact_rows},
                      {"metrics", to_json(s.metrics)}});
  return {{"scores", scores},
          {"contact_source", r.contact_source},
          {"cancelled", r.cancelled},
          {"error", r.error}};
}

}  // namespace seedumi
