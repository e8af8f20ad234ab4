// `seedumi export --append` end to end through the real CLI: teleoperation episodes on the sim
// rigs (condition T), one exported as LeRobot and as zarr, then more appended to each; read back
// by DuckDB, ffprobe and python3-zarr: totals, continuing indices, the file layout LeRobot
// locates episodes by, statistics over all episodes, and the appended values equal to a fresh
// export of the same episodes. Refused appends (other settings, a zip store) and a Ctrl-C'd one
// leave the dataset byte for byte as it was.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "core/storage/sha256.hpp"
#include "tests/app/support/cli_run.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using namespace seedumi::cli_test;

namespace {

fs::path data_dir() {
  static const fs::path dir =
      fs::temp_directory_path() / ("seedumi-append-" + std::to_string(::getpid()));
  return dir;
}

fs::path stderr_file() {
  return data_dir().string() + ".stderr";
}

RunResult cli(const std::string& args) {
  return run_cli(data_dir(), args);
}

json check(const std::string& format, const fs::path& path) {
  return check_dataset(format, path, stderr_file());
}

json duckdb(const fs::path& parquet) {
  return duckdb_json(parquet, stderr_file());
}

std::size_t column(const json& table, const std::string& name) {
  for (std::size_t c = 0; c < table["columns"].size(); ++c)
    if (table["columns"][c]["name"] == name) return c;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

std::int64_t integer(const json& value) {
  return std::stoll(value.get<std::string>());
}

fs::path out_dir(const std::string& name) {
  return data_dir() / "datasets" / name;
}

std::string export_args(const std::string& format, const std::string& name,
                        const std::vector<std::string>& episodes) {
  std::string args = "export --json --format " + format + " --condition T --out '" +
                     out_dir(name).string() + "' --episodes";
  for (const auto& e : episodes) args += " " + e;
  return args;
}

std::vector<std::string> record_teleoperation() {
  fs::remove_all(data_dir());
  fs::create_directories(data_dir() / "datasets");
  std::vector<std::string> uids;
  for (const std::string object : {"rubber_ball", "rigid_block", "rubber_ball"}) {
    const auto rec = json_of(cli("--json record --rig '" + sim_grasp_rig(object) +
                                 "' --kind teleoperation --object " + object + " --seconds 2"));
    uids.push_back(rec["episodes"][0]["uid"]);
  }
  return uids;
}

// Every file's path and bytes: equal hashes, equal datasets.
std::string hash_of(const fs::path& dataset) {
  return seedumi::sha256_of_folder(dataset);
}

void RefusedAppendsChangeNothing(const std::vector<std::string>& uids) {
  const std::string before = hash_of(out_dir("lerobot"));
  // Other settings: every mismatching field is named with both values.
  auto r =
      cli(export_args("lerobot", "lerobot", {uids[1]}) + " --append --fps 15 --image-size 112x112");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("fps: 30.0 in the dataset, 15.0 given"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("image size: [224,224] in the dataset, [112,112] given"), std::string::npos)
      << r.err;
  // Another format than the dataset's.
  r = cli(export_args("zarr", "lerobot", {uids[1]}) + " --append");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("format: \"lerobot\" in the dataset, \"zarr\" given"), std::string::npos)
      << r.err;
  // Only episodes it holds already.
  r = cli(export_args("lerobot", "lerobot", {uids[0]}) + " --append");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nothing to append"), std::string::npos) << r.err;
  EXPECT_EQ(hash_of(out_dir("lerobot")), before);
  const std::string zarr_before = hash_of(out_dir("zarr"));
  r = cli(export_args("zarr", "zarr", {uids[1]}) + " --append --wrist-rotation rot6d");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("wrist rotation: \"axis_angle\" in the dataset, \"rot6d\" given"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("action names (joint order)"), std::string::npos) << r.err;
  EXPECT_EQ(hash_of(out_dir("zarr")), zarr_before);
  // A zip store cannot be extended in place.
  std::ofstream(out_dir("store.zarr.zip")) << "PK";
  r = cli(export_args("zarr", "store.zarr.zip", {uids[1]}) + " --append");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(".zarr.zip store cannot be appended to"), std::string::npos) << r.err;
  for (const auto& e : fs::directory_iterator(data_dir() / "datasets"))
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
}

// Ctrl-C in the middle of an append: exit 130 and the dataset exactly as it was.
void CtrlCLeavesTheDatasetAsItWas(const std::vector<std::string>& uids) {
  json_of(cli(export_args("lerobot", "cancelled", {uids[0]})));
  const std::string before = hash_of(out_dir("cancelled"));
  const fs::path log = data_dir().string() + ".append.log";
  const pid_t pid =
      spawn_shell(cli_command(data_dir(), export_args("lerobot", "cancelled", {uids[1], uids[2]}) +
                                              " --append"),
                  log);
  wait_for_log(log, "[export] episode", std::chrono::seconds(60), std::chrono::milliseconds(2));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << read_all(log);
  // On a fast machine it may have finished first; then it is whole, never half.
  if (WEXITSTATUS(status) == 130) {
    EXPECT_EQ(hash_of(out_dir("cancelled")), before) << read_all(log);
  } else {
    EXPECT_EQ(WEXITSTATUS(status), 0) << read_all(log);
    EXPECT_EQ(check("lerobot", out_dir("cancelled"))["info"]["total_episodes"], 3);
  }
  for (const auto& e : fs::directory_iterator(data_dir() / "datasets"))
    EXPECT_EQ(e.path().filename().string().find(".partial-"), std::string::npos) << e.path();
  fs::remove(log);
}

void LeRobotAppendIsWhatTheLoaderExpects(const json& first, const json& appended,
                                         const std::vector<std::string>& uids) {
  const fs::path root = out_dir("lerobot");
  const std::int64_t f0 = first["frames"];
  const std::int64_t f1 = appended["episodes"][0]["frames"];
  const std::int64_t f2 = appended["episodes"][1]["frames"];
  const std::int64_t total = f0 + f1 + f2;
  const auto c = check("lerobot", root);
  const json& info = c["info"];
  EXPECT_EQ(info["total_episodes"], 3);
  EXPECT_EQ(info["total_frames"], total);
  EXPECT_EQ(info["splits"]["train"], "0:3");
  EXPECT_EQ(info["total_tasks"], 1);
  EXPECT_EQ(duckdb(root / "meta" / "tasks.parquet")["rows"].size(), 1U);

  // meta/episodes: the old file untouched, the new episodes in file-001 pointing at new files.
  const auto old_eps = duckdb(root / "meta" / "episodes" / "chunk-000" / "file-000.parquet");
  ASSERT_EQ(old_eps["rows"].size(), 1U);
  const auto eps = duckdb(root / "meta" / "episodes" / "chunk-000" / "file-001.parquet");
  ASSERT_EQ(eps["rows"].size(), 2U);
  const std::string v = "videos/observation.images.wrist/";
  std::int64_t from = f0;
  const std::int64_t lengths[] = {f1, f2};
  for (std::size_t e = 0; e < 2; ++e) {
    const json& row = eps["rows"][e];
    EXPECT_EQ(integer(row[column(eps, "episode_index")]), static_cast<std::int64_t>(e + 1));
    EXPECT_EQ(integer(row[column(eps, "length")]), lengths[e]);
    EXPECT_EQ(integer(row[column(eps, "dataset_from_index")]), from);
    EXPECT_EQ(integer(row[column(eps, "dataset_to_index")]), from + lengths[e]);
    EXPECT_EQ(integer(row[column(eps, "data/file_index")]), 1);
    EXPECT_EQ(integer(row[column(eps, v + "file_index")]), 1);
    EXPECT_EQ(integer(row[column(eps, "meta/episodes/file_index")]), 1);
    EXPECT_EQ(row[column(eps, "tasks")].size(), 1U);
    const double from_s = std::stod(row[column(eps, v + "from_timestamp")].get<std::string>());
    EXPECT_NEAR(from_s, e == 0 ? 0.0 : static_cast<double>(f1) / 30.0, 1e-9);
    from += lengths[e];
  }
  EXPECT_EQ(eps["columns"][column(eps, "tasks")]["type"], "VARCHAR[]");

  // data: the appended rows continue the indices and equal a fresh export of the same episodes.
  const auto d0 = duckdb(root / "data" / "chunk-000" / "file-000.parquet");
  const auto d1 = duckdb(root / "data" / "chunk-000" / "file-001.parquet");
  const auto fresh = duckdb(out_dir("lerobot-fresh") / "data" / "chunk-000" / "file-000.parquet");
  ASSERT_EQ(d0["rows"].size(), static_cast<std::size_t>(f0));
  ASSERT_EQ(d1["rows"].size(), static_cast<std::size_t>(f1 + f2));
  ASSERT_EQ(fresh["rows"].size(), d1["rows"].size());
  for (std::size_t i = 0; i < d1["rows"].size(); ++i) {
    const json& row = d1["rows"][i];
    EXPECT_EQ(integer(row[column(d1, "index")]), f0 + static_cast<std::int64_t>(i));
    EXPECT_EQ(integer(row[column(d1, "episode_index")]),
              integer(fresh["rows"][i][column(fresh, "episode_index")]) + 1);
    for (const char* key : {"observation.state", "action", "timestamp", "frame_index"})
      EXPECT_EQ(row[column(d1, key)], fresh["rows"][i][column(fresh, key)]) << key << " " << i;
  }
  // stats.json over all three episodes: count, min, max exact; mean to float precision.
  const json stats = json::parse(read_all(root / "meta" / "stats.json"));
  const json& action = stats["action"];
  EXPECT_EQ(action["count"][0], total);
  for (std::size_t d = 0; d < 26; ++d) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0.0;
    for (const json* t : {&d0, &d1})
      for (const json& row : (*t)["rows"]) {
        const double x = std::stod(row[column(*t, "action")][d].get<std::string>());
        lo = std::min(lo, x);
        hi = std::max(hi, x);
        sum += x;
      }
    EXPECT_DOUBLE_EQ(action["min"][d].get<double>(), lo) << d;
    EXPECT_DOUBLE_EQ(action["max"][d].get<double>(), hi) << d;
    EXPECT_NEAR(action["mean"][d].get<double>(), sum / static_cast<double>(total), 1e-6) << d;
  }
  EXPECT_EQ(stats["index"]["max"][0], total - 1);
  EXPECT_EQ(stats["episode_index"]["max"][0], 2);
  EXPECT_EQ(stats["observation.images.wrist"]["count"][0], total);
  // The new video file holds the appended frames back to back.
  const RunResult probe = run(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
      "-of csv=p=0 '" +
          (root / "videos" / "observation.images.wrist" / "chunk-000" / "file-001.mp4").string() +
          "'",
      stderr_file());
  EXPECT_EQ(std::stoll(probe.out), f1 + f2) << probe.err;
  // The manifest: every episode in order and the append's record.
  const json& m = c["manifest"];
  ASSERT_EQ(m["episodes"].size(), 3U);
  EXPECT_EQ(m["episodes"][0]["uid"], uids[0]);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(m["episodes"][i]["dataset_index"], i);
  for (std::size_t i = 1; i < 3; ++i)
    EXPECT_EQ(m["episodes"][i]["uid"], appended["episodes"][i - 1]["uid"]);
  EXPECT_NE(m["episodes"][1]["uid"], m["episodes"][2]["uid"]);
  ASSERT_EQ(m["appends"].size(), 1U);
  EXPECT_EQ(m["appends"][0]["export_uid"], appended["export_uid"]);
  EXPECT_FALSE(m["appends"][0]["git_revision"].get<std::string>().empty());
  EXPECT_EQ(m["appends"][0]["skipped"][0]["uid"], uids[0]);
  EXPECT_EQ(m["export_uid"], first["export_uid"]);
}

void ZarrAppendExtendsTheArrays(const json& first, const json& appended) {
  const std::int64_t f0 = first["frames"];
  const std::int64_t f1 = appended["episodes"][0]["frames"];
  const std::int64_t f2 = appended["episodes"][1]["frames"];
  const auto z = check("zarr", out_dir("zarr"));
  EXPECT_EQ(z["episode_ends"], json::array({f0, f0 + f1, f0 + f1 + f2}));
  EXPECT_EQ(z["arrays"]["action"]["shape"], json::array({f0 + f1 + f2, 26}));
  EXPECT_EQ(z["arrays"]["action"]["chunks"], json::array({1000, 26}));
  EXPECT_EQ(z["arrays"]["camera0_rgb"]["chunks"], json::array({1, 224, 224, 3}));
  EXPECT_EQ(z["arrays"]["timestamp"]["shape"], json::array({f0 + f1 + f2}));
  const auto fresh = check("zarr", out_dir("zarr-fresh"));
  const auto alone = check("zarr", out_dir("zarr-first"));
  ASSERT_EQ(z["episode_sha256"].size(), 3U);
  EXPECT_EQ(z["episode_sha256"][0], alone["episode_sha256"][0]);  // the old episode unchanged
  EXPECT_EQ(z["episode_sha256"][1], fresh["episode_sha256"][0]);
  EXPECT_EQ(z["episode_sha256"][2], fresh["episode_sha256"][1]);
  EXPECT_EQ(z["manifest"]["episodes"].size(), 3U);
}

}  // namespace

// One test, so that ctest (a process per test) records once.
TEST(CliExportAppend, TeleoperationEpisodesAppendedToLeRobotAndZarr) {
  const std::vector<std::string> uids = record_teleoperation();
  ASSERT_EQ(uids.size(), 3U);
  const json lr_first = json_of(cli(export_args("lerobot", "lerobot", {uids[0]})));
  const json zr_first = json_of(cli(export_args("zarr", "zarr", {uids[0]})));
  json_of(cli(export_args("zarr", "zarr-first", {uids[0]})));
  RefusedAppendsChangeNothing(uids);
  CtrlCLeavesTheDatasetAsItWas(uids);

  // uids[0] is in the datasets already: skipped by name, the others appended.
  const json lr = json_of(cli(export_args("lerobot", "lerobot", uids) + " --append"));
  ASSERT_EQ(lr["status"], "complete");
  EXPECT_EQ(lr["destination"], "append");
  EXPECT_EQ(lr["dataset_episodes"], 3);
  ASSERT_EQ(lr["episodes"].size(), 2U);
  EXPECT_EQ(lr["episodes"][0]["dataset_index"], 1);
  ASSERT_EQ(lr["skipped"].size(), 1U);
  EXPECT_NE(lr["skipped"][0]["reason"].get<std::string>().find("already in the dataset"),
            std::string::npos);
  const json zr = json_of(cli(export_args("zarr", "zarr", uids) + " --append"));
  ASSERT_EQ(zr["status"], "complete");
  json_of(cli(export_args("lerobot", "lerobot-fresh", {uids[1], uids[2]})));
  json_of(cli(export_args("zarr", "zarr-fresh", {uids[1], uids[2]})));

  LeRobotAppendIsWhatTheLoaderExpects(lr_first, lr, uids);
  ZarrAppendExtendsTheArrays(zr_first, zr);

  // The catalog lists the append as an export of the same destination with what it added.
  bool listed = false;
  for (const auto& e : json_of(cli("exports --json"))) {
    if (e["uid"] != lr["export_uid"]) continue;
    listed = true;
    EXPECT_EQ(e["path"], out_dir("lerobot").string());
    EXPECT_EQ(e["status"], "complete");
    EXPECT_EQ(e["episodes"], 2);
    ASSERT_EQ(e["episode_list"].size(), 2U);
    EXPECT_EQ(e["episode_list"][0]["dataset_index"], 1);
  }
  EXPECT_TRUE(listed);
  fs::remove_all(data_dir());
  fs::remove(data_dir().string() + ".stderr");
}
