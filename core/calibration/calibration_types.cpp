#include "core/calibration/calibration_types.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "core/errors.hpp"

namespace seedumi {

std::string stage_name(CalibrationStage stage) {
  switch (stage) {
    case CalibrationStage::Babbling:
      return "babbling";
    case CalibrationStage::Recording:
      return "recording";
    case CalibrationStage::FitMapping:
      return "fit_f0";
    case CalibrationStage::Demonstrations:
      return "demonstrate";
    case CalibrationStage::PairedReplay:
      return "paired_replay";
    case CalibrationStage::FitForwardModel:
      return "fit_g";
    case CalibrationStage::FineTune:
      return "finetune";
    case CalibrationStage::Evaluate:
      return "evaluate";
  }
  return "unknown";
}

std::string describe(const CalibrationProgress& p) {
  std::string s = "[" + stage_name(p.stage) + "]";
  if (p.round > 0) s += " round " + std::to_string(p.round) + ":";
  if (!p.detail.empty()) s += " " + p.detail;
  s += " " + std::to_string(p.done) + "/" + std::to_string(p.total);
  char buf[64];
  if (!p.unit.empty()) s += " " + p.unit;
  if (p.train_loss) {
    std::snprintf(buf, sizeof buf, " loss %.3g", *p.train_loss);
    s += buf;
  }
  if (p.val_loss) {
    std::snprintf(buf, sizeof buf, " val %.3g", *p.val_loss);
    s += buf;
  }
  return s;
}

std::string scale_name(CalibrationScale scale) {
  switch (scale) {
    case CalibrationScale::Tiny:
      return "tiny";
    case CalibrationScale::Quick:
      return "quick";
    case CalibrationScale::Paper:
      return "paper";
  }
  return "unknown";
}

std::optional<CalibrationScale> scale_from_name(std::string_view name) {
  for (const CalibrationScale s :
       {CalibrationScale::Tiny, CalibrationScale::Quick, CalibrationScale::Paper})
    if (scale_name(s) == name) return s;
  return std::nullopt;
}

std::string split_name(DataSplit split) {
  switch (split) {
    case DataSplit::Train:
      return "train";
    case DataSplit::Validation:
      return "validation";
    case DataSplit::Test:
      return "test";
  }
  return "unknown";
}

SeedSplits seed_splits(const CalibrationOptions& o, std::size_t object_count) {
  const std::uint64_t max_seed = std::numeric_limits<std::uint64_t>::max() / (4 * kSplitSeedSpan);
  if (o.seed > max_seed)
    throw ConfigError("calibration: seed " + std::to_string(o.seed) + " is too large (at most " +
                      std::to_string(max_seed) + ")");
  const std::uint64_t base = o.seed * 3 * kSplitSeedSpan;
  SeedSplits s;
  s.train = {base, o.train_grasps_per_object * object_count};
  s.validation = {base + kSplitSeedSpan, o.heldout_grasps_per_object * object_count};
  s.test = {base + 2 * kSplitSeedSpan, o.test_grasps_per_object * object_count};
  for (const auto& [name, range] :
       {std::pair{"training", s.train}, {"validation", s.validation}, {"test", s.test}})
    if (range.count > kSplitSeedSpan)
      throw ConfigError(std::string("calibration: the ") + name + " split needs " +
                        std::to_string(range.count) + " grasps, more than the " +
                        std::to_string(kSplitSeedSpan) + " seeds a split owns");
  return s;
}

ExoUnitSeeds exo_unit_seeds(const CalibrationOptions& o) {
  ExoUnitSeeds u;
  u.human = o.human_exo_seed.value_or(2 * o.seed - 1);
  u.robot = o.robot_exo_seed.value_or(2 * o.seed);
  return u;
}

const MappingEvaluation* find_evaluation(const CalibrationReport& report, std::string_view name,
                                         DataSplit split) {
  const auto& list = split == DataSplit::Test ? report.test_mappings : report.mappings;
  for (const MappingEvaluation& m : list)
    if (m.name == name) return &m;
  return nullptr;
}

CalibrationOptions calibration_options(CalibrationScale scale) {
  CalibrationOptions o;
  switch (scale) {
    case CalibrationScale::Tiny:
      o.babbling_s = 200.0;  // the sweeps reach the last finger at ~190 s
      o.train_grasps_per_object = 1;
      o.heldout_grasps_per_object = 1;
      o.test_grasps_per_object = 1;
      o.f_hidden = {16};
      o.g_hidden = {16};
      o.f_epochs = 3;
      o.g_epochs = 3;
      o.finetune_epochs = 1;
      o.babbling_stride = 40;
      break;
    case CalibrationScale::Quick:
      // Measured (docs/RESULTS.md): a second round and 30 fine-tuning epochs per round took
      // P+ contact RMSE from 0.73x to 0.54x of P−.
      o.refine_rounds = 2;
      o.finetune_epochs = 30;
      break;
    case CalibrationScale::Paper:
      o.babbling_s = 600.0;
      o.train_grasps_per_object = 50;  // 5 objects x 50 = 250 paired episodes
      o.heldout_grasps_per_object = 5;
      o.test_grasps_per_object = 5;
      // Joint-local nets see 20x the rows of a dense one: 64-64 is as accurate on this rig and
      // keeps Eq. 1 at paper scale inside the 10-minute goal (bench/learn_bench.cpp).
      o.f_epochs = 100;
      o.g_epochs = 60;
      // Measured (docs/RESULTS.md): 2 rounds x 8 epochs reached 0.61x of P− under contact,
      // 3 rounds x 5 epochs 0.29x; 15 epochs of ~35 s over 875 000 rows is ~9 min of Eq. 1.
      o.refine_rounds = 3;
      o.finetune_epochs = 5;
      o.forward_model_stride = 10;  // g on ~90 000 paired rows per round, like babbling's stride
      break;
  }
  return o;
}

namespace {
nlohmann::json summary(const TrackingMetrics& m) {
  return {{"free_rmse_rad", m.free_space.overall_rmse_rad},
          {"free_max_abs_rad", m.free_space.overall_max_abs_rad},
          {"free_samples", m.free_space.overall_samples},
          {"contact_rmse_rad", m.contact.overall_rmse_rad},
          {"contact_max_abs_rad", m.contact.overall_max_abs_rad},
          {"contact_samples", m.contact.overall_samples},
          {"all_rmse_rad", m.all.overall_rmse_rad},
          {"all_max_abs_rad", m.all.overall_max_abs_rad},
          {"hold_rmse_rad", m.hold.overall_rmse_rad},
          {"hold_samples", m.hold.overall_samples},
          {"moving_rmse_rad", m.moving.overall_rmse_rad},
          {"moving_samples", m.moving.overall_samples},
          {"contact_excess_rad", m.contact_excess.overall_rad}};
}

// The summary plus the per-joint figures (HandLayout order), overall and per object.
nlohmann::json summary_with_joints(const TrackingMetrics& m) {
  nlohmann::json e = summary(m);
  e["joint_free_rmse_rad"] = m.free_space.rmse_rad;
  e["joint_contact_rmse_rad"] = m.contact.rmse_rad;
  e["joint_hold_rmse_rad"] = m.hold.rmse_rad;
  e["joint_moving_rmse_rad"] = m.moving.rmse_rad;
  e["joint_contact_excess_rad"] = m.contact_excess.rad;
  return e;
}
nlohmann::json mappings_json(const std::vector<MappingEvaluation>& list) {
  nlohmann::json maps = nlohmann::json::object();
  for (const auto& m : list) {
    // Per joint, HandLayout order: what the report's heatmap shows.
    nlohmann::json e = summary_with_joints(m.overall);
    e["joint_lag_s"] = m.overall.lag.lag_s;
    nlohmann::json per = nlohmann::json::object();
    for (const auto& [name, metrics] : m.per_object) per[name] = summary_with_joints(metrics);
    e["per_object"] = std::move(per);
    maps[m.name] = std::move(e);
  }
  return maps;
}

nlohmann::json to_json(const SeedRange& r) {
  return {{"first", r.first}, {"count", r.count}};
}

nlohmann::json to_json(const SeedSplits& s) {
  return {{"train", to_json(s.train)},
          {"validation", to_json(s.validation)},
          {"test", to_json(s.test)}};
}
}  // namespace

nlohmann::json to_json(const CalibrationOptions& o) {
  auto layout = [](learn::MlpLayout l) {
    return l == learn::MlpLayout::JointLocal ? "joint_local" : "dense";
  };
  auto context = [](PoseContext c) { return c == PoseContext::Pose ? "pose" : "none"; };
  return {{"babbling_s", o.babbling_s},
          {"train_grasps_per_object", o.train_grasps_per_object},
          {"heldout_grasps_per_object", o.heldout_grasps_per_object},
          {"test_grasps_per_object", o.test_grasps_per_object},
          {"history_length_k", o.history_length},
          {"history_memory", history_memory_name(o.history_memory)},
          {"f_layout", layout(o.f_layout)},
          {"g_layout", layout(o.g_layout)},
          {"f_context", context(o.f_context)},
          {"g_context", context(o.g_context)},
          {"f_hidden", o.f_hidden},
          {"g_hidden", o.g_hidden},
          {"f_epochs", o.f_epochs},
          {"g_epochs", o.g_epochs},
          {"finetune_epochs", o.finetune_epochs},
          {"finetune_beta", o.finetune_beta},
          {"finetune_lambda", o.finetune_lambda},
          {"finetune_learning_rate", o.finetune_learning_rate},
          {"babbling_stride", o.babbling_stride},
          {"forward_model_stride", o.forward_model_stride},
          {"polynomial_degree", o.polynomial_degree},
          {"seed", o.seed},
          {"human_exo_seed", o.human_exo_seed ? nlohmann::json(*o.human_exo_seed) : nullptr},
          {"robot_exo_seed", o.robot_exo_seed ? nlohmann::json(*o.robot_exo_seed) : nullptr},
          {"refine_rounds", o.refine_rounds},
          {"unseen_objects", o.unseen_objects}};
}

nlohmann::json to_json(const CalibrationReport& r) {
  nlohmann::json j{
      {"cancelled", r.cancelled},
      {"wall_s", r.wall_s},
      {"babbling_s", r.options.babbling_s},
      {"babbling_samples", r.babbling_samples},
      {"paired_episodes", r.train_seeds.size()},
      {"paired_rows", r.paired_rows},
      {"heldout_episodes", r.heldout_seeds.size()},
      {"train_seeds", r.train_seeds},
      {"heldout_seeds", r.heldout_seeds},
      {"test_episodes", r.test_seeds.size()},
      {"test_seeds", r.test_seeds},
      {"splits", to_json(r.splits)},
      {"exo_units", {{"human_seed", r.exo_units.human}, {"robot_seed", r.exo_units.robot}}},
      {"objects", r.objects},
      {"f0_val_loss", r.f0_val_loss},
      {"g_val_loss", r.g_val_loss},
      {"f0_loss", r.f0_loss},
      {"episodes",
       {{"babbling", r.babbling_uids},
        {"training", r.train_episode_uids},
        {"heldout", r.heldout_episode_uids},
        {"test", r.test_episode_uids},
        {"replays", r.replay_uids}}}};
  // "mappings" is the validation split (what the verdict judged), "test_mappings" the test
  // split; "mappings_split" says so for a reader of the JSON alone.
  j["mappings"] = mappings_json(r.mappings);
  j["mappings_split"] = split_name(DataSplit::Validation);
  j["test_mappings"] = mappings_json(r.test_mappings);
  j["test_mappings_split"] = split_name(DataSplit::Test);
  j["scoring"] = {{"contact_source", r.contact_source},
                  {"hold_rule", to_json(r.hold_rule)},
                  {"p_minus_offset_rad", r.free_space_offset_rad}};
  nlohmann::json rounds = nlohmann::json::array();
  for (const auto& rr : r.rounds) {
    nlohmann::json e{
        {"round", rr.round}, {"g_val_loss", rr.g_val_loss}, {"finetune_loss", rr.finetune_loss}};
    if (rr.p_plus) e["p_plus"] = summary(rr.p_plus->overall);
    e["g_loss"] = rr.g_loss;
    rounds.push_back(std::move(e));
  }
  j["rounds"] = std::move(rounds);
  j["unseen_objects"] = r.options.unseen_objects;
  nlohmann::json joints = nlohmann::json::array();
  for (const auto& joint : HandLayout::wuji().joints()) joints.push_back(std::string(joint.name));
  j["joint_names"] = std::move(joints);
  // What produced the figures, so a report can be reproduced from itself.
  j["options"] = to_json(r.options);
  return j;
}

}  // namespace seedumi
