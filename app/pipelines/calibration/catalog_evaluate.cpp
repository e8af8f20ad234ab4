// The evaluate stage: held-out human episodes replayed through each mapping, then scored.
#include <algorithm>
#include <cmath>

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

EvaluateStageResult evaluate_mappings(const DataRoot& root, Catalog& catalog,
                                      const EvaluateStageOptions& o, const StageControl& control) {
  if (o.mapping_uids.empty() && o.polynomial_of.empty())
    throw ConfigError("evaluate: give at least one --mapping UID (or --polynomial-of UID)");
  if (!(o.contact_effort_fraction > 0.0 && o.contact_effort_fraction < 1.0))
    throw ConfigError("evaluate: the contact effort fraction must be in (0, 1)");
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
  std::vector<ReplayMapping> mappings;
  for (const Candidate& c : candidates)
    mappings.push_back(ReplayMapping::load(c.source, c.k, c.name));

  EvaluateStageResult out;
  out.contact_source =
      "robot_joint_state effort: |effort| > " + std::to_string(o.contact_effort_fraction) +
      " x the joint's effort limit on some joint (the recordings carry no contact ground truth)";
  for (std::size_t m = 0; m < candidates.size(); ++m) {
    if (control.cancelled()) {
      out.cancelled = true;
      break;
    }
    const Candidate& c = candidates[m];
    PairedReplayOptions ro;
    ro.rig = o.rig;
    ro.history_length_k = c.k;
    ro.cancel = control.cancel;
    ro.progress_every_ticks = 1000;
    ro.progress = [&](const PairedReplayProgress& p) {
      if (!p.replay_uid.empty())
        control.report(stage_event(CalibrationStage::PairedReplay, p.episodes_done,
                                   p.episodes_total, "episodes", c.name));
    };
    const PairedReplayBatch batch =
        replay_human_episodes(root, catalog, o.human_uids, mappings[m], ro);
    MappingScore score;
    score.name = c.name;
    score.mapping_uid = c.mapping_uid;
    std::vector<JointVector> human, robot;
    std::vector<std::uint8_t> contact;
    PairingOptions po;
    po.history_length_k = c.k;
    for (const ReplayedEpisode& r : batch.replays) {
      if (r.end != ReplayEnd::Complete) continue;
      const EpisodeRecord h = *catalog.get_episode(r.human_uid);
      const std::filesystem::path human_file = root.path() / h.relative_path / kEpisodeFile;
      const std::filesystem::path replay_file = r.folder / kEpisodeFile;
      const PairedDataset d = build_paired_dataset(human_file, replay_file, po);
      const auto e_h = joint_rows(d.e_h);
      const auto e_r = joint_rows(d.e_r);
      const auto flags = contact_from_effort(replay_file, d.t_s, o.contact_effort_fraction);
      human.insert(human.end(), e_h.begin(), e_h.end());
      robot.insert(robot.end(), e_r.begin(), e_r.end());
      contact.insert(contact.end(), flags.begin(), flags.end());
      score.replay_uids.push_back(r.replay_uid);
    }
    score.rows = human.size();
    score.contact_rows = static_cast<std::size_t>(std::count(contact.begin(), contact.end(), 1));
    if (!human.empty()) score.metrics = tracking_metrics(human, robot, contact);
    if (!score.replay_uids.empty()) out.scores.push_back(std::move(score));
    if (batch.cancelled) out.cancelled = true;
    if (!batch.error.empty()) out.error = c.name + ": " + batch.error;
    if (out.cancelled || !out.error.empty()) break;
    control.report(
        stage_event(CalibrationStage::Evaluate, m + 1, candidates.size(), "mappings", c.name));
  }
  return out;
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
