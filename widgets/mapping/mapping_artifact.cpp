#include "widgets/mapping/mapping_artifact.hpp"

#include <cstdio>
#include <ctime>
#include <fstream>
#include <system_error>

#include "core/episode/episode_header.hpp"
#include "core/errors.hpp"
#include "core/learn/mapping_model.hpp"

namespace seedumi {

std::string new_mapping_uid(TimeNs realtime_ns, std::uint64_t salt) {
  const std::time_t t = static_cast<std::time_t>(realtime_ns / kNsPerSecond);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char text[64];
  std::snprintf(text, sizeof text, "map-%04d%02d%02d-%02d%02d%02d-%04x", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                static_cast<unsigned>(salt & 0xffffu));
  return text;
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

nlohmann::json mapping_metrics_json(const CalibrationReport& report, CalibrationScale scale) {
  nlohmann::json j = to_json(report);
  j["scale"] = scale_name(scale);  // the options are in to_json(report) already
  return j;
}

WrittenArtifact write_mapping_artifact(const CalibrationReport& report, CalibrationScale scale,
                                       const std::string& rig, const std::string& uid,
                                       const std::filesystem::path& folder) {
  if (!report.f_plus_model)
    throw ConfigError("mapping artifact: the calibration has no fine-tuned (P+) model yet");
  const MappingEvaluation* p_plus = find_evaluation(report, "p_plus");
  if (p_plus == nullptr)
    throw ConfigError("mapping artifact: the calibration has not been evaluated yet");
  std::error_code ec;
  if (std::filesystem::exists(folder, ec))
    throw ConfigError("mapping artifact: " + folder.string() + " exists already");

  learn::ArtifactMetadata meta;
  meta.joint_order = wuji_joint_names();
  meta.history_length_k = report.options.history_length;
  meta.input_layout = learn::standard_input_layout(kJointCount, report.options.history_length);
  // The sim rig's human grasps are named by their seeds (no catalog episodes behind them).
  for (const std::uint64_t seed : report.train_seeds)
    meta.training_episodes.push_back("sim-grasp-seed-" + std::to_string(seed));
  for (const auto& m : report.mappings) {
    meta.metrics.emplace_back(m.name + "_rmse_rad", m.overall.all.overall_rmse_rad);
    meta.metrics.emplace_back(m.name + "_free_rmse_rad", m.overall.free_space.overall_rmse_rad);
    meta.metrics.emplace_back(m.name + "_contact_rmse_rad", m.overall.contact.overall_rmse_rad);
  }
  meta.metrics.emplace_back("f0_val_loss", report.f0_val_loss);
  meta.metrics.emplace_back("g_val_loss", report.g_val_loss);
  learn::save_artifact(*report.f_plus_model, meta, folder);

  const nlohmann::json metrics = mapping_metrics_json(report, scale);
  const nlohmann::json calibration{{"uid", uid},
                                   {"rig", rig},
                                   {"kind", "p_plus"},
                                   {"created_utc", format_utc(realtime_now_ns())},
                                   {"report", metrics}};
  const auto file = folder / kCalibrationFileName;
  std::ofstream out(file, std::ios::trunc);
  out << calibration.dump(2) << "\n";
  out.flush();
  if (!out) throw IoError("mapping artifact: cannot write " + file.string());
  return {folder, uid, metrics.dump()};
}

}  // namespace seedumi
