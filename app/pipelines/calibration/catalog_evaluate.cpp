// The evaluate stage: held-out human episodes replayed through each mapping, then scored; and
// the paired baselines scored beside them.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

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

}  // namespace

std::optional<std::vector<std::pair<double, double>>> human_contact_intervals_s(
    const std::filesystem::path& human_file) {
  const EpisodeReader reader = EpisodeReader::open(human_file);
  const auto& extra = reader.header().header.extra;
  const auto it = extra.find(std::string(kOperatorContactExtra));
  if (it == extra.end()) return std::nullopt;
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
  return intervals;
}

std::vector<std::uint8_t> contact_in_intervals(
    const std::vector<double>& t_s, const std::vector<std::pair<double, double>>& intervals_s) {
  std::vector<std::uint8_t> contact(t_s.size(), 0);
  // Half a sample of slack: the intervals are whole ms on the human clock, t_s its samples.
  for (std::size_t r = 0; r < t_s.size(); ++r)
    for (const auto& [begin, end] : intervals_s)
      if (t_s[r] >= begin - 5e-4 && t_s[r] < end - 5e-4) contact[r] = 1U;
  return contact;
}

namespace {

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

// How one human episode's rows are split into free space and contact, fixed before any mapping
// is scored so that every mapping is judged on the same rows: the human side's ground truth where
// the demo carries it, else the effort rule on the FIRST mapping's replay of it (the reference),
// applied to every mapping at the same times.
struct ContactRule {
  std::optional<std::vector<std::pair<double, double>>> human_truth_s;
  std::filesystem::path reference_replay;  // set by the first scored replay when needed
};

// One replay's rows on the shared clock: human and robot encoders and the row flags.
struct ScoredRows {
  std::vector<JointVector> human, robot;
  std::vector<std::uint8_t> contact, hold;
  void append(const ScoredRows& other) {
    human.insert(human.end(), other.human.begin(), other.human.end());
    robot.insert(robot.end(), other.robot.begin(), other.robot.end());
    contact.insert(contact.end(), other.contact.begin(), other.contact.end());
    hold.insert(hold.end(), other.hold.begin(), other.hold.end());
  }
  TrackingMetrics metrics() const { return tracking_metrics(human, robot, contact, {}, hold); }
};

ScoredRows rows_of_replay(const DataRoot& root, const EpisodeRecord& human,
                          const std::filesystem::path& replay_folder, std::size_t k,
                          const ContactRule& rule, const EvaluateStageOptions& o) {
  PairingOptions po;
  po.history_length_k = k;
  const std::filesystem::path human_file = root.path() / human.relative_path / kEpisodeFile;
  const PairedDataset d = build_paired_dataset(human_file, replay_folder / kEpisodeFile, po);
  ScoredRows rows;
  rows.human = joint_rows(d.e_h);
  rows.robot = joint_rows(d.e_r);
  rows.contact = rule.human_truth_s ? contact_in_intervals(d.t_s, *rule.human_truth_s)
                                    : contact_from_effort(rule.reference_replay / kEpisodeFile,
                                                          d.t_s, o.contact_effort_fraction);
  rows.hold = hold_flags(d.t_s, rows.human, o.hold);
  return rows;
}

// Overall and per object from the batch's complete replays.
MappingScore score_batch(const DataRoot& root, const Catalog& catalog,
                         const PairedReplayBatch& batch, const MappingToScore& m,
                         std::map<std::string, ContactRule>& rules, const EvaluateStageOptions& o) {
  MappingScore score;
  score.name = m.name;
  score.mapping_uid = m.mapping_uid;
  ScoredRows all;
  std::map<std::string, ScoredRows> by_object;
  for (const ReplayedEpisode& r : batch.replays) {
    if (r.end != ReplayEnd::Complete) continue;
    const EpisodeRecord h = *catalog.get_episode(r.human_uid);
    ContactRule& rule = rules.at(r.human_uid);
    if (!rule.human_truth_s && rule.reference_replay.empty()) rule.reference_replay = r.folder;
    const ScoredRows rows =
        rows_of_replay(root, h, r.folder, m.mapping->history_length_k(), rule, o);
    all.append(rows);
    if (!h.object.empty()) by_object[h.object].append(rows);
    score.replay_uids.push_back(r.replay_uid);
  }
  score.rows = all.human.size();
  score.contact_rows =
      static_cast<std::size_t>(std::count(all.contact.begin(), all.contact.end(), 1));
  score.hold_rows = static_cast<std::size_t>(std::count(all.hold.begin(), all.hold.end(), 1));
  if (!all.human.empty()) score.metrics = all.metrics();
  for (const auto& [object, rows] : by_object)
    if (!rows.human.empty()) score.per_object.emplace(object, rows.metrics());
  return score;
}

std::string describe_contact_rules(const std::map<std::string, ContactRule>& rules,
                                   const EvaluateStageOptions& o) {
  std::size_t truth = 0;
  for (const auto& [uid, rule] : rules)
    if (rule.human_truth_s) ++truth;
  std::string out = "the human side's ground-truth contact (" + std::string(kOperatorContactExtra) +
                    ", the sim operator's demos) on " + std::to_string(truth) + " of " +
                    std::to_string(rules.size()) + " episodes";
  if (truth < rules.size())
    out += "; the others: robot_joint_state |effort| > " +
           std::to_string(o.contact_effort_fraction) +
           " x the joint's effort limit on some joint in the FIRST mapping's replay, applied to "
           "every mapping at the same times";
  return out;
}

}  // namespace

EvaluateStageResult score_mappings(const DataRoot& root, Catalog& catalog,
                                   const std::vector<std::string>& human_uids,
                                   const std::vector<MappingToScore>& mappings,
                                   const EvaluateStageOptions& o, const StageControl& control) {
  check_evaluate_options(o);
  check_replay_sources(catalog, human_uids);
  EvaluateStageResult out;
  std::map<std::string, ContactRule> rules;
  for (const std::string& uid : human_uids) {
    const EpisodeRecord h = *catalog.get_episode(uid);
    rules[uid].human_truth_s =
        human_contact_intervals_s(root.path() / h.relative_path / kEpisodeFile);
  }
  out.contact_source = describe_contact_rules(rules, o);
  out.hold_rule = o.hold;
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
    ro.robot_exo_seed = o.robot_exo_seed;
    ro.progress = [&](const PairedReplayProgress& p) {
      if (p.replay_uid.empty()) return;
      const auto h = catalog.get_episode(human_uids[p.episodes_done - 1]);
      control.report(stage_event(CalibrationStage::Evaluate,
                                 m * human_uids.size() + p.episodes_done, total, "episodes",
                                 c.name + " " + (h ? h->object : std::string())));
    };
    const PairedReplayBatch batch =
        replay_human_episodes(root, catalog, human_uids, *c.mapping, ro);
    MappingScore score = score_batch(root, catalog, batch, c, rules, o);
    if (!score.replay_uids.empty()) out.scores.push_back(std::move(score));
    if (batch.cancelled) out.cancelled = true;
    if (!batch.error.empty()) out.error = c.name + ": " + batch.error;
    if (out.cancelled || !out.error.empty()) break;
  }
  return out;
}

namespace {

// Every scored P+ whose parent mapping was scored too is judged against it.
void add_verdicts(const Catalog& catalog, EvaluateStageResult& r) {
  for (const MappingScore& plus : r.scores) {
    const std::optional<MappingRecord> m = catalog.get_mapping(plus.mapping_uid);
    if (!m || m->kind != "p_plus" || plus.name != plus.mapping_uid) continue;
    for (const MappingScore& minus : r.scores)
      if (minus.name == m->parent_uid)
        r.verdicts.push_back(
            {plus.name, minus.name,
             judge_fine_tuned(MappingEvaluation{minus.name, minus.metrics, minus.per_object},
                              MappingEvaluation{plus.name, plus.metrics, plus.per_object})});
  }
}

}  // namespace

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
  EvaluateStageResult out = score_mappings(root, catalog, o.human_uids, mappings, o, control);
  add_verdicts(catalog, out);
  return out;
}

nlohmann::json per_object_json(const std::map<std::string, TrackingMetrics>& per_object) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [object, m] : per_object) out[object] = to_json(m);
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
                      {"hold_rows", s.hold_rows},
                      {"metrics", to_json(s.metrics)},
                      {"per_object", per_object_json(s.per_object)}});
  nlohmann::json verdicts = nlohmann::json::array();
  for (const auto& v : r.verdicts)
    verdicts.push_back({{"p_plus", v.p_plus},
                        {"p_minus", v.p_minus},
                        {"passed", v.verdict.passed()},
                        {"why", v.verdict.why},
                        {"failed_objects", v.verdict.failed_objects}});
  return {{"scores", scores},
          {"verdicts", verdicts},
          {"contact_source", r.contact_source},
          {"hold_rule", to_json(r.hold_rule)},
          {"cancelled", r.cancelled},
          {"error", r.error}};
}

// ---- the paired baselines (fitted on the TRAIN split's paired replays only) ----
namespace {

using learn::Matrix;

// [a | b] row by row.
Matrix hcat(const Matrix& a, const Matrix& b) {
  Matrix out(a.rows, a.cols + b.cols);
  for (std::size_t r = 0; r < a.rows; ++r) {
    std::copy(a.row(r), a.row(r) + a.cols, out.row(r));
    std::copy(b.row(r), b.row(r) + b.cols, out.row(r) + a.cols);
  }
  return out;
}

JointVector joint_row(const Matrix& m, std::size_t r) {
  JointVector v{};
  for (std::size_t j = 0; j < kJointCount; ++j) v[j] = static_cast<double>(m.at(r, j));
  return v;
}

// One training replay and its human source, paired on one clock.
struct PairedReplayFiles {
  std::filesystem::path human, replay;
  std::string human_uid;
};

PairedReplayFiles files_of_replay(const DataRoot& root, const Catalog& catalog,
                                  const std::string& uid) {
  const std::optional<EpisodeRecord> replay = catalog.get_episode(uid);
  if (!replay || replay->kind != EpisodeKind::RobotReplay ||
      replay->status != EpisodeStatus::Complete)
    throw ConfigError("paired baselines: '" + uid + "' is not a complete robot_replay episode");
  const std::optional<ReplayLink> link = catalog.source_of(uid);
  const std::optional<EpisodeRecord> human =
      link ? catalog.get_episode(link->human_uid) : std::nullopt;
  if (!human) throw ConfigError("paired baselines: replay '" + uid + "' has no human source");
  return {root.path() / human->relative_path / kEpisodeFile,
          root.path() / replay->relative_path / kEpisodeFile, human->uid};
}

}  // namespace

PairedBaselines fit_paired_baselines(const DataRoot& root, const Catalog& catalog,
                                     const std::vector<std::string>& train_replay_uids,
                                     const learn::MlpRegressor& f0, std::size_t k,
                                     int polynomial_degree, HistoryMemory memory) {
  if (train_replay_uids.empty())
    throw ConfigError("paired baselines: no training replays to fit them on");
  PairingOptions po;
  po.history_length_k = k;
  po.history_memory = memory;  // f0 reads the features it was trained on
  PairedBaselines out;
  JointVector residual_sum{};
  std::array<std::size_t, kJointCount> residual_n{};
  std::vector<JointVector> encoders, commands;
  for (const std::string& uid : train_replay_uids) {
    const PairedReplayFiles f = files_of_replay(root, catalog, uid);
    const PairedDataset d = build_paired_dataset(f.human, f.replay, po);
    if (d.rows() == 0) continue;
    const auto truth = human_contact_intervals_s(f.human);
    if (!truth)
      throw ConfigError("paired baselines: human demo '" + f.human_uid + "' records no " +
                        std::string(kOperatorContactExtra) +
                        ", so its free-space segments are unknown");
    const std::vector<std::uint8_t> contact = contact_in_intervals(d.t_s, *truth);
    // f0 reads the robot's own encoder history, as it did on babbling: q ≈ f0(e_r ⊕ h_r).
    const Matrix predicted = f0.predict(hcat(d.e_r, d.h_r));
    for (std::size_t r = 0; r < d.rows(); ++r) {
      const JointVector e = joint_row(d.e_r, r);
      const JointVector q = joint_row(d.q_r, r);
      encoders.push_back(e);
      commands.push_back(q);
      if (contact[r] != 0) continue;
      ++out.free_rows;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        const double v = q[j] - static_cast<double>(predicted.at(r, j));
        if (!std::isfinite(v)) continue;
        residual_sum[j] += v;
        ++residual_n[j];
      }
    }
    out.replay_uids.push_back(uid);
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (residual_n[j] == 0)
      throw ConfigError("paired baselines: joint " + std::string(HandLayout::wuji().joint(j).name) +
                        " has no free-space row in the training replays");
    out.free_space_offset_rad[j] = residual_sum[j] / static_cast<double>(residual_n[j]);
  }
  out.rows = encoders.size();
  out.polynomial = PolynomialBaseline::fit(encoders, commands, {polynomial_degree});
  return out;
}

}  // namespace seedumi
