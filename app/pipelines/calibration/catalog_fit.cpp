// The fit and finetune stages: f_θ0 from recorded babbling, g_φ and Eq. 1 from recorded replays.
#include <algorithm>
#include <cmath>

#include "app/pipelines/calibration/calibration_data.hpp"
#include "app/pipelines/calibration/catalog_stages.hpp"
#include "app/pipelines/calibration/mapping_store.hpp"
#include "app/pipelines/calibration/paired_dataset.hpp"
#include "core/episode/episode_header.hpp"
#include "core/errors.hpp"
#include "core/learn/artifact_regressor.hpp"
#include "core/learn/mapping_finetune.hpp"
#include "core/storage/episode_store.hpp"

namespace seedumi {
namespace {

using learn::Matrix;
using learn::MlpRegressor;

// [a | b] row by row.
Matrix hcat(const Matrix& a, const Matrix& b) {
  Matrix out(a.rows, a.cols + b.cols);
  for (std::size_t r = 0; r < a.rows; ++r) {
    std::copy(a.row(r), a.row(r) + a.cols, out.row(r));
    std::copy(b.row(r), b.row(r) + b.cols, out.row(r) + a.cols);
  }
  return out;
}

void append_rows(Matrix& to, const Matrix& from) {
  if (to.cols == 0) to.cols = from.cols;
  to.data.insert(to.data.end(), from.data.begin(), from.data.end());
  to.rows += from.rows;
}

Matrix every_nth(const Matrix& m, std::size_t stride) {
  Matrix out;
  for (std::size_t r = 0; r < m.rows; r += stride)
    calibration_detail::append_row(out, m.row(r), m.cols);
  out.cols = m.cols;
  return out;
}

std::vector<JointVector> joint_rows(const Matrix& m) {
  std::vector<JointVector> out(m.rows);
  for (std::size_t r = 0; r < m.rows; ++r)
    for (std::size_t j = 0; j < kJointCount; ++j) out[r][j] = static_cast<double>(m.at(r, j));
  return out;
}

std::filesystem::path episode_file(const DataRoot& root, const EpisodeRecord& e) {
  return root.path() / e.relative_path / kEpisodeFile;
}

// A finished (complete or recovered, not discarded) episode of `kind`, or a ConfigError that
// names the uid and says what to run instead.
EpisodeRecord require_episode(const Catalog& catalog, const std::string& uid, EpisodeKind kind,
                              const std::string& stage, const std::string& hint) {
  const std::optional<EpisodeRecord> e = catalog.get_episode(uid);
  if (!e) throw ConfigError(stage + ": no episode '" + uid + "' in " + catalog.path().string());
  if (e->kind != kind)
    throw ConfigError(stage + ": episode '" + uid + "' is a " +
                      std::string(episode_kind_name(e->kind)) + " episode, not " +
                      std::string(episode_kind_name(kind)) + "; " + hint);
  if (e->status != EpisodeStatus::Complete && e->status != EpisodeStatus::Recovered)
    throw ConfigError(stage + ": episode '" + uid + "' is " +
                      std::string(episode_status_name(e->status)) +
                      "; only finished (complete or recovered) episodes are used" +
                      (e->status == EpisodeStatus::Discarded ? " (restore it from the bin)" : ""));
  if (e->relative_path.empty())
    throw ConfigError(stage + ": episode '" + uid + "' has no files on disk");
  return *e;
}

// The babbling episodes' rows on their recorded clock: e ⊕ h (the history of the robot-side
// encoders, build_history with the recorded times) and the command in effect at each reading.
// Commands and encoders are stamped alike, so pair_streams matches them one to one.
struct BabblingRows {
  Matrix e, h, q;
};
BabblingRows read_babbling_rows(const DataRoot& root, const Catalog& catalog,
                                const std::vector<std::string>& uids, std::size_t k,
                                HistoryMemory memory, const std::string& stage) {
  if (uids.empty()) throw ConfigError(stage + ": no babbling episodes given");
  BabblingRows rows;
  for (std::size_t i = 0; i < uids.size(); ++i) {
    if (std::find(uids.begin(), uids.begin() + static_cast<std::ptrdiff_t>(i), uids[i]) !=
        uids.begin() + static_cast<std::ptrdiff_t>(i))
      throw ConfigError(stage + ": babbling episode '" + uids[i] + "' is listed twice");
    const EpisodeRecord e = require_episode(catalog, uids[i], EpisodeKind::Babbling, stage,
                                            "record one with `seedumi calibrate babble`");
    const std::filesystem::path file = episode_file(root, e);
    const TimedJointStream enc = read_encoder_stream(file, "robot_encoders");
    // The commands on the encoders' clock: read as a paired stream of the same episode.
    const TimedJointStream cmd = read_command_stream(file, enc.origin_host_ns);
    PairingOptions po;
    po.history_length_k = k;
    po.history_memory = memory;
    const PairedDataset d = pair_streams(enc, cmd, enc, po);
    append_rows(rows.e, d.e_h);
    append_rows(rows.h, d.h_h);
    append_rows(rows.q, d.q_r);
  }
  return rows;
}

bool cancelled(const StageControl& c) {
  return c.cancelled();
}

}  // namespace

FitStageResult fit_initial_models(const DataRoot& root, const Catalog& catalog,
                                  const FitStageOptions& o, const StageControl& control) {
  if (o.history_length_k == 0) throw ConfigError("fit: --history-k must be >= 1");
  if (o.epochs == 0) throw ConfigError("fit: --epochs must be >= 1");
  if (o.stride == 0) throw ConfigError("fit: the row stride must be >= 1");
  if (o.polynomial_degree < 1 || o.polynomial_degree > kMaxPolynomialDegree)
    throw ConfigError("fit: --polynomial-degree " + std::to_string(o.polynomial_degree) +
                      " is out of range (1.." + std::to_string(kMaxPolynomialDegree) + ")");
  const BabblingRows all = read_babbling_rows(root, catalog, o.babbling_uids, o.history_length_k,
                                              o.history_memory, "fit");
  const Matrix x = every_nth(hcat(all.e, all.h), o.stride);
  const Matrix y = every_nth(all.q, o.stride);
  if (x.rows < o.min_rows)
    throw ConfigError("fit: the babbling episodes give " + std::to_string(x.rows) +
                      " training rows (one in " + std::to_string(o.stride) + " of " +
                      std::to_string(all.e.rows) + " readings); at least " +
                      std::to_string(o.min_rows) +
                      " are needed: record a longer run with `seedumi calibrate babble`");
  FitStageResult out;
  out.rows = x.rows;
  learn::TrainReport report;
  MlpRegressor f0 = MlpRegressor::train(
      x, y,
      calibration_detail::mlp_config(o.layout, o.context, learn::ContextTraining::Frozen, o.hidden,
                                     o.epochs, o.seed),
      [&](const learn::TrainProgress& p) {
        CalibrationProgress e = stage_event(CalibrationStage::FitMapping, p.epoch, o.epochs,
                                            "epochs", "f0", p.val_loss);
        e.train_loss = p.train_loss;
        control.report(e);
      },
      control.cancel.flag(), &report);
  if (report.stop == learn::TrainStop::Cancelled || cancelled(control)) {
    out.cancelled = true;
    return out;
  }
  out.val_loss = report.best_val_loss;
  out.epochs_run = report.epochs_run;
  for (const auto& h : report.history) out.val_loss_history.push_back(h.val_loss);
  PolynomialFitOptions popt;
  popt.degree = o.polynomial_degree;
  out.polynomial = PolynomialBaseline::fit(joint_rows(all.e), joint_rows(all.q), popt);
  out.model = std::move(f0);
  return out;
}

namespace {

// The fit's p_minus mapping as store_mapping writes it.
MappingToStore fit_mapping_to_store(const FitStageOptions& o, const FitStageResult& r) {
  MappingToStore m;
  m.rig = o.rig;
  m.kind = "p_minus";
  m.origin = MappingOrigin::StageFit;
  m.options = {{"babbling_uids", o.babbling_uids},
               {"history_length_k", o.history_length_k},
               {"history_memory", history_memory_name(o.history_memory)},
               {"epochs", o.epochs},
               {"hidden", o.hidden},
               {"stride", o.stride},
               {"polynomial_degree", o.polynomial_degree},
               {"seed", o.seed},
               {"min_rows", o.min_rows}};
  m.model = &*r.model;
  m.polynomial = &*r.polynomial;
  m.metadata = mapping_metadata(o.history_length_k, o.babbling_uids, o.history_memory);
  m.metadata.metrics = {{"f0_val_loss", r.val_loss},
                        {"training_rows", static_cast<double>(r.rows)}};
  // Judged only on the babbling validation split so far: `calibrate evaluate` scores it on
  // held-out human episodes.
  const bool finite = std::isfinite(r.val_loss);
  m.validation = finite ? MappingValidation::Passed : MappingValidation::Failed;
  m.notes = finite ? "f_θ0 from babbling; validated on the babbling split only"
                   : "f_θ0 training gave a non-finite validation loss";
  m.metrics = {{"f0_val_loss", r.val_loss},
               {"training_rows", r.rows},
               {"epochs_run", r.epochs_run},
               {"babbling_episodes", o.babbling_uids}};
  m.report = nlohmann::json{{"stage", "fit"},
                            {"babbling_episodes", o.babbling_uids},
                            {"history_length_k", o.history_length_k},
                            {"metrics", m.metrics}};
  return m;
}

}  // namespace

FitStageResult fit_from_babbling(const DataRoot& root, Catalog& catalog, const FitStageOptions& o,
                                 const StageControl& control) {
  FitStageResult out = fit_initial_models(root, catalog, o, control);
  if (out.cancelled) return out;
  out.mapping = store_mapping(root, catalog, fit_mapping_to_store(o, out));
  out.folder = root.path() / out.mapping.relative_path;
  return out;
}

PairedReplayRows read_paired_replays(const DataRoot& root, const Catalog& catalog,
                                     const std::vector<std::string>& replay_uids, std::size_t k,
                                     std::size_t g_stride, HistoryMemory memory) {
  PairedReplayRows out;
  PairingOptions po;
  po.history_length_k = k;
  po.history_memory = memory;
  std::uint32_t episode_id = 0;
  for (const std::string& uid : replay_uids) {
    const EpisodeRecord replay = require_episode(catalog, uid, EpisodeKind::RobotReplay, "finetune",
                                                 "only paired replays pair");
    if (replay.status != EpisodeStatus::Complete)
      throw ConfigError("finetune: replay '" + uid + "' is not complete");
    const std::optional<ReplayLink> link = catalog.source_of(replay.uid);
    if (!link) throw ConfigError("finetune: replay '" + uid + "' has no human source");
    const EpisodeRecord human = require_episode(catalog, link->human_uid, EpisodeKind::HumanDemo,
                                                "finetune", "its replays cannot be paired");
    const PairedDataset d =
        build_paired_dataset(episode_file(root, human), episode_file(root, replay), po);
    if (d.rows() == 0) continue;
    append_rows(out.ft.x_human, hcat(d.e_h, d.h_h));
    append_rows(out.ft.g_context, d.h_h);
    append_rows(out.ft.e_human, d.e_h);
    append_rows(out.ft.q_replay, d.q_r);
    out.ft.episode.insert(out.ft.episode.end(), d.rows(), episode_id++);
    // g_φ: [q_r | h_h] -> e_r (the human-side history, as Eq. 1 feeds g).
    append_rows(out.gx, every_nth(hcat(d.q_r, d.h_h), g_stride));
    append_rows(out.gy, every_nth(d.e_r, g_stride));
    out.replay_uids.push_back(replay.uid);
    out.human_uids.push_back(human.uid);
  }
  return out;
}

void append_babbling_forward_rows(const DataRoot& root, const Catalog& catalog,
                                  const std::vector<std::string>& babbling_uids, std::size_t k,
                                  std::size_t stride, Matrix& gx, Matrix& gy,
                                  HistoryMemory memory) {
  const BabblingRows b = read_babbling_rows(root, catalog, babbling_uids, k, memory, "finetune");
  append_rows(gx, every_nth(hcat(b.q, b.h), stride));
  append_rows(gy, every_nth(b.e, stride));
}

std::optional<FinetunedModels> finetune_models(const MlpRegressor& f, const learn::FineTuneData& ft,
                                               const Matrix& gx, const Matrix& gy,
                                               const FinetuneTraining& t,
                                               const StageControl& control) {
  learn::TrainReport g_report;
  const MlpRegressor g = MlpRegressor::train(
      gx, gy,
      calibration_detail::mlp_config(t.g_layout, t.g_context, learn::ContextTraining::Learned,
                                     t.g_hidden, t.g_epochs, t.g_seed),
      [&](const learn::TrainProgress& p) {
        CalibrationProgress e = stage_event(CalibrationStage::FitForwardModel, p.epoch, t.g_epochs,
                                            "epochs", "g", p.val_loss, t.round);
        e.train_loss = p.train_loss;
        control.report(e);
      },
      control.cancel.flag(), &g_report);
  if (g_report.stop == learn::TrainStop::Cancelled || cancelled(control)) return std::nullopt;

  learn::FineTuneConfig cfg;
  cfg.epochs = t.epochs;
  cfg.beta = t.beta;
  cfg.lambda = t.lambda;
  cfg.learning_rate = t.learning_rate;
  cfg.seed = t.seed;
  learn::FineTuneReport ft_report;
  MlpRegressor f_plus = learn::fine_tune_mapping(
      f, g, ft, cfg,
      [&](const learn::FineTuneProgress& p) {
        // train_loss: Eq. 1's total; val_loss: its forward term (as the wizard plots them).
        CalibrationProgress e = stage_event(CalibrationStage::FineTune, p.epoch, t.epochs, "epochs",
                                            "f", p.forward_term, t.round);
        e.train_loss = p.total;
        control.report(e);
      },
      control.cancel.flag(), &ft_report);
  if (ft_report.cancelled || cancelled(control)) return std::nullopt;
  FinetunedModels out{std::move(f_plus), g_report.best_val_loss, {}, {}};
  for (const auto& h : g_report.history) out.g_loss.push_back(h.val_loss);
  for (const auto& h : ft_report.history) out.finetune_loss.push_back(h.total);
  return out;
}

namespace {

// The complete replays `mapping_uid` drove that have a human source, oldest first.
std::vector<std::string> replays_driven_by(const Catalog& catalog, const std::string& mapping_uid) {
  EpisodeFilter filter;
  filter.kind = EpisodeKind::RobotReplay;
  filter.status = EpisodeStatus::Complete;
  std::vector<std::string> uids;
  for (const EpisodeRecord& replay : catalog.list_episodes(filter))
    if (replay.mapping_uid == mapping_uid && catalog.source_of(replay.uid))
      uids.push_back(replay.uid);
  return uids;
}

MappingToStore finetune_mapping_to_store(const FinetuneStageOptions& o, const StoredMapping& parent,
                                         std::size_t k, HistoryMemory memory,
                                         const FinetuneStageResult& out,
                                         const MlpRegressor& f_plus) {
  std::vector<std::string> provenance = out.human_uids;
  provenance.insert(provenance.end(), out.replay_uids.begin(), out.replay_uids.end());
  provenance.insert(provenance.end(), o.babbling_uids.begin(), o.babbling_uids.end());
  MappingToStore m;
  m.rig = parent.record.rig;
  m.kind = "p_plus";
  m.origin = MappingOrigin::StageFinetune;
  m.options = {{"mapping_uid", o.mapping_uid},
               {"babbling_uids", o.babbling_uids},
               {"beta", o.beta},
               {"lambda", o.lambda},
               {"learning_rate", o.learning_rate},
               {"epochs", o.epochs},
               {"g_epochs", o.g_epochs},
               {"g_hidden", o.g_hidden},
               {"babbling_stride", o.babbling_stride},
               {"seed", o.seed}};
  m.parent_uid = parent.record.uid;
  m.model = &f_plus;
  m.metadata = mapping_metadata(k, provenance, memory);
  const double last = out.finetune_loss.empty() ? 0.0 : out.finetune_loss.back();
  m.metadata.metrics = {{"g_val_loss", out.g_val_loss},
                        {"finetune_loss", last},
                        {"paired_rows", static_cast<double>(out.paired_rows)}};
  const bool finite = std::isfinite(last) && std::isfinite(out.g_val_loss);
  m.validation = finite ? MappingValidation::Passed : MappingValidation::Failed;
  m.notes = finite ? "P+ fine-tuned (Eq. 1) from " + parent.record.uid +
                         "; not yet evaluated on held-out episodes"
                   : "Eq. 1 gave a non-finite loss";
  m.metrics = {{"g_val_loss", out.g_val_loss},        {"finetune_loss", out.finetune_loss},
               {"paired_rows", out.paired_rows},      {"parent_uid", parent.record.uid},
               {"replay_uids", out.replay_uids},      {"human_uids", out.human_uids},
               {"babbling_episodes", o.babbling_uids}};
  m.report = nlohmann::json{{"stage", "finetune"},   {"parent_uid", parent.record.uid},
                            {"history_length_k", k}, {"beta", o.beta},
                            {"lambda", o.lambda},    {"learning_rate", o.learning_rate},
                            {"metrics", m.metrics}};
  return m;
}

}  // namespace

FinetuneStageResult finetune_from_replays(const DataRoot& root, Catalog& catalog,
                                          const FinetuneStageOptions& o,
                                          const StageControl& control) {
  const StoredMapping parent = find_stored_mapping(root, catalog, o.mapping_uid);
  const std::size_t k = stored_history_length(parent.folder);
  const HistoryMemory memory = stored_history_memory(parent.folder);  // f+ keeps f's features
  const MlpRegressor f = learn::load_mlp_regressor(parent.folder, {wuji_joint_names(), k});

  // D_map: every complete replay the mapping drove, with its human source.
  FinetuneStageResult out;
  PairedReplayRows rows =
      read_paired_replays(root, catalog, replays_driven_by(catalog, o.mapping_uid), k, 1, memory);
  out.replay_uids = rows.replay_uids;
  out.human_uids = rows.human_uids;
  if (out.replay_uids.empty())
    throw ConfigError("finetune: mapping '" + o.mapping_uid +
                      "' drove no complete robot_replay episodes with a human source; replay "
                      "human demos through it first: seedumi calibrate replay --mapping " +
                      parent.folder.string() + " HUMAN_UID...");
  out.paired_rows = rows.ft.episode.size();
  if (!o.babbling_uids.empty())
    append_babbling_forward_rows(root, catalog, o.babbling_uids, k, o.babbling_stride, rows.gx,
                                 rows.gy, memory);
  // The baseline travels with the mapping family, so `evaluate --polynomial-of` finds it here.
  if (!std::filesystem::is_regular_file(parent.folder / kPolynomialFileName))
    throw ConfigError("finetune: mapping '" + parent.record.uid + "' has no " +
                      kPolynomialFileName + " in " + parent.folder.string());

  FinetuneTraining t;
  t.beta = o.beta;
  t.lambda = o.lambda;
  t.learning_rate = o.learning_rate;
  t.epochs = o.epochs;
  t.g_epochs = o.g_epochs;
  t.g_hidden = o.g_hidden;
  t.g_context = o.g_context;
  t.seed = o.seed;
  t.g_seed = o.seed + 1;
  std::optional<FinetunedModels> models = finetune_models(f, rows.ft, rows.gx, rows.gy, t, control);
  if (!models) {
    out.cancelled = true;
    return out;
  }
  out.g_val_loss = models->g_val_loss;
  out.finetune_loss = models->finetune_loss;

  MappingToStore m = finetune_mapping_to_store(o, parent, k, memory, out, models->f_plus);
  const PolynomialBaseline polynomial =
      PolynomialBaseline::load(parent.folder / kPolynomialFileName);
  m.polynomial = &polynomial;
  out.mapping = store_mapping(root, catalog, m);
  out.folder = root.path() / out.mapping.relative_path;
  return out;
}

}  // namespace seedumi
