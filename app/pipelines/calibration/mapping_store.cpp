// Mapping artifact folders and their catalog rows (see mapping_store.hpp).
#include "app/pipelines/calibration/mapping_store.hpp"

#include <fstream>
#include <random>
#include <system_error>

#include "core/build_info.hpp"
#include "core/errors.hpp"
#include "core/hand/hand_layout.hpp"
#include "core/time/clock.hpp"

namespace seedumi {

std::string_view origin_name(MappingOrigin origin) {
  switch (origin) {
    case MappingOrigin::CalibrateAll:
      return "calibrate all";
    case MappingOrigin::StageFit:
      return "calibrate fit";
    case MappingOrigin::StageFinetune:
      return "calibrate finetune";
    case MappingOrigin::StudioWizard:
      return "studio wizard";
  }
  return "unknown";
}

namespace {

nlohmann::json provenance(const MappingRecord& r, const MappingToStore& m) {
  return {{"uid", r.uid},
          {"rig", r.rig},
          {"kind", r.kind},
          {"parent_uid", r.parent_uid},
          {"created_utc", format_utc(r.created_ns)},
          {"made_by", origin_name(m.origin)},
          {"studio_version", studio_version()},
          {"git_revision", git_revision()},
          {"validation", r.validation == MappingValidation::Passed ? "passed" : "failed"},
          {"notes", r.notes},
          {"history_length_k", m.metadata.history_length_k},
          {"training_episodes", m.metadata.training_episodes},
          {"options", m.options},
          {"metrics", m.metrics},
          {"report", m.report}};
}

void write_json(const std::filesystem::path& file, const nlohmann::json& j) {
  std::ofstream out(file, std::ios::trunc);
  out << j.dump(2) << '\n';
  out.flush();
  if (!out) throw IoError("cannot write " + file.string());
}

}  // namespace

learn::ArtifactMetadata mapping_metadata(std::size_t k, std::vector<std::string> episodes,
                                         HistoryMemory memory) {
  learn::ArtifactMetadata meta;
  for (const auto& joint : HandLayout::wuji().joints()) meta.joint_order.emplace_back(joint.name);
  meta.history_length_k = k;
  meta.input_layout = learn::standard_input_layout(kJointCount, k, memory);
  meta.training_episodes = std::move(episodes);
  return meta;
}

MappingRecord store_mapping(const DataRoot& root, Catalog& catalog, const MappingToStore& m) {
  if (m.model == nullptr) throw ConfigError("store_mapping: no model");
  if (m.polynomial == nullptr)
    throw ConfigError("store_mapping: no polynomial baseline (every mapping folder carries one)");
  const TimeNs now = realtime_now_ns();
  MappingRecord r;
  r.uid = make_mapping_uid(now, static_cast<std::uint32_t>(std::random_device{}()));
  r.rig = m.rig;
  r.kind = m.kind;
  r.relative_path = "mappings/" + r.uid;
  r.created_ns = now;
  r.validation = m.validation;
  r.notes = m.notes;
  r.parent_uid = m.parent_uid;
  r.metrics_json = m.metrics.dump();
  root.ensure_writable();
  const std::filesystem::path folder = root.path() / r.relative_path;
  try {
    learn::save_artifact(*m.model, m.metadata, folder);
    m.polynomial->save(folder / kPolynomialFileName);
    write_json(folder / kReportFileName, provenance(r, m));
    catalog.register_mapping(r);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(folder, ec);  // a folder no catalog row knows is clutter
    throw;
  }
  return r;
}

StoredCalibration store_calibration(const DataRoot& root, Catalog& catalog, const std::string& rig,
                                    const CalibrationReport& report, CalibrationScale scale,
                                    MappingOrigin origin) {
  if (!report.f_plus_model || !report.polynomial_model)
    throw ConfigError("the calibration has no fine-tuned (P+) model yet");
  const MappingVerdict verdict = judge_report(report);  // ConfigError before any evaluation
  const nlohmann::json report_json = to_json(report);
  // The row's metrics: the report without its per-object detail (report.json keeps that), the
  // same shape whoever made the mapping, so the Mapping panel and `mapping list` read any row.
  nlohmann::json metrics = report_json;
  for (auto& [name, e] : metrics["mappings"].items()) e.erase("per_object");
  metrics["scale"] = scale_name(scale);
  // The catalog episodes P+ was trained on: babbling, the training demos and their replays.
  std::vector<std::string> episodes = report.babbling_uids;
  episodes.insert(episodes.end(), report.train_episode_uids.begin(),
                  report.train_episode_uids.end());
  episodes.insert(episodes.end(), report.replay_uids.begin(), report.replay_uids.end());
  MappingToStore m;
  m.rig = rig;
  m.kind = "p_plus";
  m.origin = origin;
  m.validation = verdict.validation;
  m.notes = verdict.why;
  m.metrics = metrics;
  m.options = to_json(report.options);
  m.model = &*report.f_plus_model;
  m.metadata = mapping_metadata(report.options.history_length, std::move(episodes),
                                report.options.history_memory);
  for (const auto& [name, e] : metrics["mappings"].items()) {
    m.metadata.metrics.emplace_back(name + "_free_rmse_rad", e["free_rmse_rad"].get<double>());
    m.metadata.metrics.emplace_back(name + "_contact_rmse_rad",
                                    e["contact_rmse_rad"].get<double>());
  }
  m.polynomial = &*report.polynomial_model;
  m.report = report_json;
  StoredCalibration out;
  out.record = store_mapping(root, catalog, m);
  out.folder = root.path() / out.record.relative_path;
  out.verdict = verdict;
  return out;
}

StoredMapping find_stored_mapping(const DataRoot& root, const Catalog& catalog,
                                  const std::string& uid) {
  const std::optional<MappingRecord> r = catalog.get_mapping(uid);
  if (!r)
    throw ConfigError("no mapping '" + uid + "' in " + catalog.path().string() +
                      " (see `seedumi mapping list`)");
  StoredMapping s{*r, root.path() / r->relative_path};
  if (!std::filesystem::is_regular_file(s.folder / learn::kMetadataFileName))
    throw ConfigError("mapping '" + uid + "': its folder " + s.folder.string() +
                      " holds no artifact (metadata.json missing)");
  return s;
}

std::size_t stored_history_length(const std::filesystem::path& folder) {
  const std::filesystem::path file = folder / learn::kMetadataFileName;
  std::ifstream in(file);
  if (!in) throw IoError("cannot read " + file.string());
  try {
    return nlohmann::json::parse(in).at("history_length_k").get<std::size_t>();
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(file.string() + ": no readable history_length_k (" + e.what() + ")");
  }
}

HistoryMemory stored_history_memory(const std::filesystem::path& folder) {
  const std::filesystem::path file = folder / learn::kMetadataFileName;
  std::ifstream in(file);
  if (!in) throw IoError("cannot read " + file.string());
  std::vector<learn::InputSegment> layout;
  std::size_t k = 0;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    k = j.at("history_length_k").get<std::size_t>();
    for (const auto& seg : j.at("input_layout"))
      layout.push_back({seg.at("name").get<std::string>(), seg.at("width").get<std::size_t>()});
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(file.string() + ": no readable input_layout (" + e.what() + ")");
  }
  return learn::history_memory_of_layout(layout, kJointCount, k, file.string());
}

}  // namespace seedumi
