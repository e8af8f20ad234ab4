// `seedumi export` end to end through the real CLI on sim recordings: human demos (the sim
// operator grasping two objects, with the fisheye video), one trimmed, one discarded; a P-
// mapping from babbling; then one dataset per format, each read back by the trainers' own kind of
// reader (h5py for ACT and robomimic, zarr for the ReplayBuffer, DuckDB and ffprobe for LeRobot),
// the catalog's record of each export, the refusals, and Ctrl-C leaving nothing behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "core/catalog/catalog.hpp"
#include "tests/app/support/cli_run.hpp"

namespace fs = std::filesystem;
using seedumi::Catalog;
using namespace seedumi::cli_test;

namespace {

fs::path data_dir() {
  static const fs::path dir =
      fs::temp_directory_path() / ("seedumi-export-" + std::to_string(::getpid()));
  return dir;
}

fs::path stderr_file() {
  return data_dir().string() + ".stderr";
}

RunResult cli(const std::string& args) {
  return run_cli(data_dir(), args);
}

nlohmann::json check(const std::string& format, const fs::path& path) {
  return check_dataset(format, path, stderr_file());
}

struct Recorded {
  std::vector<std::string> kept;  // human demos that go into datasets
  std::string discarded;
  std::string trimmed;  // one of kept, trimmed to [0.5 s, 1.5 s)
  std::string p_minus;
};

Recorded record_all() {
  fs::remove_all(data_dir());
  Recorded r;
  for (const std::string object : {"rubber_ball", "rigid_block", "rubber_ball"}) {
    const auto rec = json_of(cli("--json record --rig '" + sim_grasp_rig(object) +
                                 "' --kind human_demo --object " + object + " --seconds 2"));
    r.kept.push_back(rec["episodes"][0]["uid"]);
  }
  r.discarded = r.kept.back();
  r.kept.pop_back();
  EXPECT_EQ(cli("discard " + r.discarded).exit_code, 0);
  r.trimmed = r.kept[1];
  {
    Catalog c(data_dir() / "catalog.sqlite");
    c.set_trim(r.trimmed, std::int64_t{500'000'000}, std::int64_t{1'500'000'000});
  }
  const std::string babbling = json_of(cli("calibrate babble --rig sim --json"))["episode_uid"];
  r.p_minus = json_of(cli("calibrate fit --babbling " + babbling + " --epochs 2 --json"))["uid"];
  return r;
}

fs::path out_dir(const std::string& name) {
  return data_dir() / "datasets" / name;
}

std::string export_args(const Recorded& r, const std::string& format, const std::string& name) {
  fs::create_directories(data_dir() / "datasets");
  return "export --json --format " + format + " --condition P- --mapping " + r.p_minus +
         " --out '" + out_dir(name).string() + "'";
}

void EveryFormatHoldsTheKeptEpisodesAndNotTheDiscardedOne(const Recorded& r) {
  std::map<std::string, nlohmann::json> reports;
  for (const std::string format : {"lerobot", "act", "robomimic", "zarr"})
    reports[format] = json_of(cli(export_args(r, format, format)));
  for (const auto& [format, rep] : reports) {
    ASSERT_EQ(rep["status"], "complete") << format;
    ASSERT_EQ(rep["episodes"].size(), 2U) << format;
    for (const auto& e : rep["episodes"]) EXPECT_NE(e["uid"], r.discarded) << format;
  }
  // The trim: 1 s at 30 fps (the sampler never extrapolates past the span).
  const auto& lr = reports["lerobot"]["episodes"];
  const std::size_t trimmed_frames = lr[0]["uid"] == r.trimmed ? lr[0]["frames"].get<std::size_t>()
                                                               : lr[1]["frames"].get<std::size_t>();
  EXPECT_GE(trimmed_frames, 29U);
  EXPECT_LE(trimmed_frames, 30U);
  const std::size_t total = reports["lerobot"]["frames"];

  // ACT: episode_{i}.hdf5, qpos 20-D float32, 26-D actions, 224x224 RGB.
  const auto act = check("act", out_dir("act"));
  ASSERT_EQ(act["episodes"].size(), 2U);
  for (const auto& e : act["episodes"]) {
    EXPECT_EQ(e["qpos_shape"][1], 20);
    EXPECT_EQ(e["action_shape"][1], 26);
    EXPECT_EQ(e["image_shape"], nlohmann::json::array({e["qpos_shape"][0], 224, 224, 3}));
    EXPECT_EQ(e["image_dtype"], "uint8");
    EXPECT_TRUE(e["finite"].get<bool>());
    // The relative wrist pose starts at the identity: position and rotation zero at frame 0.
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(e["action_first"][i].get<double>(), 0.0, 1e-6);
  }
  // robomimic: one file, masks, next_obs, dones.
  const auto rm = check("robomimic", out_dir("robomimic"));
  EXPECT_EQ(rm["total"].get<std::size_t>(), total);
  ASSERT_EQ(rm["demos"].size(), 2U);
  EXPECT_EQ(rm["demos"][0]["dones_last"], 1);
  EXPECT_EQ(rm["demos"][0]["image"],
            nlohmann::json::array({rm["demos"][0]["num_samples"], 224, 224, 3}));
  EXPECT_EQ(rm["masks"]["train"].size() + rm["masks"]["valid"].size(), 2U);
  // zarr ReplayBuffer: episode_ends cumulative, images chunked per frame.
  const auto zr = check("zarr", out_dir("zarr"));
  ASSERT_EQ(zr["episode_ends"].size(), 2U);
  EXPECT_EQ(zr["episode_ends"][1].get<std::size_t>(), total);
  EXPECT_EQ(zr["arrays"]["camera0_rgb"]["chunks"], nlohmann::json::array({1, 224, 224, 3}));
  EXPECT_EQ(zr["arrays"]["action"]["shape"], nlohmann::json::array({total, 26}));
  EXPECT_GT(zr["image_mean"].get<double>(), 1.0);  // a rendered frame, not a blank one
  // LeRobot v3.0: info.json, the data table through DuckDB, the video's frame times.
  const auto lrc = check("lerobot", out_dir("lerobot"));
  EXPECT_EQ(lrc["info"]["codebase_version"], "v3.0");
  EXPECT_EQ(lrc["info"]["total_episodes"], 2);
  EXPECT_EQ(lrc["info"]["total_frames"].get<std::size_t>(), total);
  EXPECT_EQ(lrc["info"]["features"]["action"]["shape"], nlohmann::json::array({26}));
  ASSERT_TRUE(lrc["data_exists"].get<bool>());
  ASSERT_TRUE(lrc["video_exists"].get<bool>());
  const auto table = duckdb_json(lrc["data_file"].get<std::string>(), stderr_file());
  EXPECT_EQ(table["rows"].size(), total);
  const RunResult probe =
      run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
          "stream=nb_read_frames -of csv=p=0 '" +
              lrc["video_file"].get<std::string>() + "'",
          stderr_file());
  EXPECT_EQ(std::stoul(probe.out), total) << probe.err;

  // The same action through P- in every format: ACT's first frame equals the zarr's.
  for (int i = 0; i < 26; ++i)
    EXPECT_NEAR(act["episodes"][0]["action_first"][i].get<double>(),
                zr["action_first"][i].get<double>(), 1e-6);
  // Provenance: the mapping and a hash of its files, the sources, the build.
  const auto& m = zr["manifest"];
  EXPECT_EQ(m["condition"], "P-");
  EXPECT_EQ(m["mapping"]["uid"], r.p_minus);
  EXPECT_EQ(m["mapping"]["sha256"].get<std::string>().size(), 64U);
  EXPECT_EQ(m["episodes"].size(), 2U);
  EXPECT_FALSE(m["git_revision"].get<std::string>().empty());

  // The catalog lists every export with its episodes.
  const auto exports = json_of(cli("exports --json"));
  ASSERT_EQ(exports.size(), 4U);
  for (const auto& e : exports) {
    EXPECT_EQ(e["status"], "complete");
    EXPECT_EQ(e["episode_list"].size(), 2U);
    EXPECT_EQ(e["manifest_sha256"].get<std::string>().size(), 64U);
  }
}

void BadRequestsAreRefusedBeforeAnythingIsWritten(const Recorded& r) {
  auto res = cli("export --format lerobot --condition T --out '" + out_dir("t").string() + "'");
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("no teleoperation episodes"), std::string::npos) << res.err;
  res = cli("export --format act --condition P+ --mapping " + r.p_minus + " --out '" +
            out_dir("pplus").string() + "'");
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("needs a p_plus mapping"), std::string::npos) << res.err;
  res = cli("export --format act --condition P- --out '" + out_dir("nomap").string() + "'");
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("needs --mapping"), std::string::npos) << res.err;
  res = cli(export_args(r, "act", "act"));  // exists already
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("exists already"), std::string::npos) << res.err;
  res = cli("export --format parquet --condition P- --out x");
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find("expected lerobot, act, robomimic or zarr"), std::string::npos) << res.err;
  res = cli(export_args(r, "zarr", "zarr-one") + " --episodes " + r.discarded);
  EXPECT_EQ(res.exit_code, 2);
  EXPECT_NE(res.err.find(r.discarded), std::string::npos) << res.err;
  for (const std::string name : {"t", "pplus", "nomap", "zarr-one"})
    EXPECT_FALSE(fs::exists(out_dir(name))) << name;
}

void CtrlCLeavesNothingUnderTheDestination(const Recorded& r) {
  const fs::path log = data_dir().string() + ".export.log";
  const pid_t pid =
      spawn_shell(cli_command(data_dir(), export_args(r, "lerobot", "cancelled")), log);
  wait_for_log(log, "[export] episode", std::chrono::seconds(60), std::chrono::milliseconds(5));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << read_all(log);
  // It may have finished before the signal on a fast machine; then it is complete, not half.
  if (WEXITSTATUS(status) == 130) {
    EXPECT_FALSE(fs::exists(out_dir("cancelled"))) << read_all(log);
  } else {
    EXPECT_EQ(WEXITSTATUS(status), 0) << read_all(log);
    EXPECT_TRUE(fs::exists(out_dir("cancelled") / "meta" / "info.json"));
  }
  for (const auto& e : fs::directory_iterator(data_dir() / "datasets"))
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  fs::remove(log);
}

}  // namespace

// One test, so that ctest (a process per test) records and calibrates once.
TEST(CliExport, EveryFormatFromSimDemosThroughAPMinusMapping) {
  const Recorded r = record_all();
  EveryFormatHoldsTheKeptEpisodesAndNotTheDiscardedOne(r);
  BadRequestsAreRefusedBeforeAnythingIsWritten(r);
  CtrlCLeavesNothingUnderTheDestination(r);
  fs::remove_all(data_dir());
  fs::remove(data_dir().string() + ".stderr");
}
