// `seedumi export` across conditions and ACT's equal-length option, through the real CLI: two
// human demos of different lengths, a P- mapping from babbling and a P+ fine-tuned on paired
// replays of those demos, then ACT datasets compared with h5py (tests/app/export/compare_act.py):
// P- and P+ give the same observations and wrist actions but different hand actions, and
// --act-equal-length pad / crop give every episode the longest / shortest length, and --undistort
// changes the images only.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "tests/app/support/cli_run.hpp"

namespace fs = std::filesystem;
using namespace seedumi::cli_test;

namespace {

fs::path data_dir() {
  static const fs::path dir =
      fs::temp_directory_path() / ("seedumi-export-cond-" + std::to_string(::getpid()));
  return dir;
}

RunResult cli(const std::string& args) {
  return run_cli(data_dir(), args);
}

fs::path dataset(const std::string& name) {
  return data_dir() / "datasets" / name;
}

struct Made {
  std::vector<std::string> demos;  // 2 s and 5 s long
  std::string p_minus;
  std::string p_plus;
};

Made record_and_calibrate() {
  fs::remove_all(data_dir());
  fs::create_directories(data_dir() / "datasets");
  Made m;
  for (const auto& [object, seconds] :
       // 3 s, not 2: on a loaded machine the sim camera's first frame can come more than a
       // second after the start, and an episode without a fisheye row cannot be sampled.
       std::vector<std::pair<std::string, int>>{{"rubber_ball", 3}, {"rigid_block", 5}}) {
    const auto rec = json_of(cli("--json record --rig '" + sim_grasp_rig(object) +
                                 "' --kind human_demo --object " + object + " --seconds " +
                                 std::to_string(seconds)));
    m.demos.push_back(rec["episodes"][0]["uid"]);
  }
  const std::string babbling = json_of(cli("calibrate babble --rig sim --json"))["episode_uid"];
  m.p_minus = json_of(cli("calibrate fit --babbling " + babbling + " --epochs 2 --json"))["uid"];
  json_of(
      cli("calibrate replay --json --mapping " + m.p_minus + " " + m.demos[0] + " " + m.demos[1]));
  m.p_plus = json_of(cli("calibrate finetune --mapping " + m.p_minus + " --babbling " + babbling +
                         " --epochs 1 --g-epochs 3 --json"))["uid"];
  return m;
}

nlohmann::json export_act(const Made& m, const std::string& condition, const std::string& name,
                          const std::string& extra = "") {
  const std::string mapping = condition == "P+" ? m.p_plus : m.p_minus;
  // Only the two human demos: the paired replays are robot-side episodes of their own kind.
  return json_of(cli("export --json --format act --condition " + condition + " --mapping " +
                     mapping + " --episodes " + m.demos[0] + " " + m.demos[1] + " --out '" +
                     dataset(name).string() + "' " + extra));
}

}  // namespace

TEST(CliExportConditions, PPlusChangesOnlyTheHandActionsAndEqualLengthPadsOrCrops) {
  const Made m = record_and_calibrate();
  ASSERT_FALSE(m.p_plus.empty());
  for (const auto& [condition, name, extra] : std::vector<std::array<std::string, 3>>{
           {"P-", "pminus", ""},
           {"P+", "pplus", ""},
           {"P-", "pad", "--act-equal-length pad"},
           {"P-", "crop", "--act-equal-length crop"},
           {"P-", "pinhole", "--undistort --undistort-fov-deg 100"},
           {"P-", "jpeg", "--act-images jpeg --act-jpeg-quality 90"}}) {
    const auto report = export_act(m, condition, name, extra);
    ASSERT_EQ(report["status"], "complete") << name << report.dump();
    ASSERT_EQ(report["episodes"].size(), 2U) << name;
  }
  const auto c =
      python_json("compare_act.py",
                  "'" + dataset("pminus").string() + "' '" + dataset("pplus").string() + "' '" +
                      dataset("pad").string() + "' '" + dataset("crop").string() + "' '" +
                      dataset("pinhole").string() + "' '" + dataset("jpeg").string() + "'",
                  data_dir().string() + ".py.stderr");
  ASSERT_TRUE(c.contains("base")) << c.dump();
  const auto& lengths = c["base"]["lengths"];
  ASSERT_EQ(lengths.size(), 2U);
  const std::size_t short_len = lengths[0], long_len = lengths[1];
  // A live recording's span starts at its first fisheye frame, and a loaded machine delays it and
  // drops frames: the lengths are not exactly 90 and 150, but the 5 s demo is the longer one.
  EXPECT_GT(short_len, 10U);
  EXPECT_GT(long_len, short_len);

  // P+ against P-: the same frames, encoders and wrist, a different hand through the mapping.
  const auto& pplus = c["others"][0];
  EXPECT_EQ(pplus["lengths"], lengths);
  for (const auto& e : pplus["vs_base"]) {
    EXPECT_EQ(e["image_max"], 0);
    EXPECT_EQ(e["qpos_max"].get<double>(), 0.0);
    EXPECT_LT(e["wrist_max"].get<double>(), 1e-7);
    // Fine-tuning on paired replays moves the mapping's output: by more than float noise.
    EXPECT_GT(e["hand_mean"].get<double>(), 1e-4) << e.dump();
  }

  // pad: both as long as the longer, the shorter one's last action held for the extra frames.
  const auto& pad = c["others"][1];
  EXPECT_EQ(pad["lengths"], nlohmann::json::array({long_len, long_len}));
  EXPECT_GE(pad["trailing_repeats"][0].get<std::size_t>(), long_len - short_len);
  for (const auto& e : pad["vs_base"]) EXPECT_EQ(e["hand_max"].get<double>(), 0.0);
  // crop: both as long as the shorter, the longer one's first frames unchanged.
  const auto& crop = c["others"][2];
  EXPECT_EQ(crop["lengths"], nlohmann::json::array({short_len, short_len}));
  for (const auto& e : crop["vs_base"]) {
    EXPECT_EQ(e["frames"], short_len);
    EXPECT_EQ(e["hand_max"].get<double>(), 0.0);
    EXPECT_EQ(e["image_max"], 0);
  }
  // --undistort: the same samples with a re-projected image, the lens in the manifest.
  const auto& pinhole = c["others"][3];
  EXPECT_EQ(pinhole["lengths"], lengths);
  for (const auto& e : pinhole["vs_base"]) {
    EXPECT_GT(e["image_max"].get<int>(), 50);
    EXPECT_EQ(e["qpos_max"].get<double>(), 0.0);
    EXPECT_EQ(e["hand_max"].get<double>(), 0.0);
  }
  // --act-images jpeg: act-plus-plus's layout (compress attr, compress_len), decoded with its own
  // cv2.imdecode call back to the raw frames within JPEG's loss, channels in the same order.
  const auto& jpeg = c["others"][4];
  std::cerr << "act-plus-plus JPEG against raw: " << jpeg.dump() << "\n";
  EXPECT_EQ(jpeg["lengths"], lengths);
  EXPECT_EQ(jpeg["compressed"], nlohmann::json::array({true, true}));
  EXPECT_EQ(c["base"]["compressed"], nlohmann::json::array({false, false}));
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_LT(jpeg["bytes"][i].get<double>(), 0.5 * c["base"]["bytes"][i].get<double>()) << i;
  for (const auto& e : jpeg["vs_base"]) {
    EXPECT_EQ(e["qpos_max"].get<double>(), 0.0);
    EXPECT_EQ(e["hand_max"].get<double>(), 0.0);
    EXPECT_GT(e["image_max"].get<int>(), 0);  // lossy: it did go through JPEG
    for (const auto& channel : e["image_channel_mean"]) EXPECT_LT(channel.get<double>(), 4.0) << e;
  }
  EXPECT_EQ(
      nlohmann::json::parse(read_all(dataset("jpeg") / "manifest.json"))["options"]["act_images"],
      "jpeg");
  const RunResult zarr_jpeg = cli("export --format zarr --condition P- --mapping " + m.p_minus +
                                  " --act-images jpeg --out '" + dataset("zjpeg").string() + "'");
  EXPECT_EQ(zarr_jpeg.exit_code, 2);
  EXPECT_NE(zarr_jpeg.err.find("an ACT option, not zarr"), std::string::npos) << zarr_jpeg.err;
  EXPECT_FALSE(fs::exists(dataset("zjpeg")));

  const auto manifest =
      nlohmann::json::parse(read_all(dataset("pinhole") / "manifest.json"))["options"];
  EXPECT_EQ(manifest["image_projection"]["kind"], "pinhole");
  EXPECT_EQ(manifest["image_projection"]["fov_deg"], 100.0);
  EXPECT_EQ(manifest["image_projection"]["lens"]["width"], 800);
  EXPECT_EQ(nlohmann::json::parse(read_all(dataset("pminus") /
                                           "manifest.json"))["options"]["image_projection"]["kind"],
            "fisheye");
  // A view as wide as the lens, or a rig whose lens is incomplete: refused by name.
  auto bad = cli("export --format act --condition P- --mapping " + m.p_minus +
                 " --undistort --undistort-fov-deg 150 --out '" + dataset("wide").string() + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("narrower than the lens"), std::string::npos) << bad.err;
  bad = cli("export --format act --condition P- --mapping " + m.p_minus + " --undistort --rig '" +
            std::string(SEEDUMI_SOURCE_DIR) + "/resources/rigs/replay.json' --out '" +
            dataset("norig").string() + "'");
  EXPECT_EQ(bad.exit_code, 2);
  // replay.json's lens has no width and height.
  EXPECT_NE(bad.err.find("rig 'replay'"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("size 0x0 is not positive"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dataset("wide")));
  EXPECT_FALSE(fs::exists(dataset("norig")));

  // A full disk: each export writes into a 256 kB tmpfs mounted over an empty folder in a
  // private mount namespace (root, as on the CI machines), so a write fails with ENOSPC part way.
  // The error names it, nothing is left in the folder, and the catalog records a failed export.
  const fs::path small = data_dir() / "small-disk";
  fs::create_directories(small);
  std::size_t full_runs = 0;
  for (const std::string format : {"act", "zarr", "lerobot"}) {
    const std::string export_cmd =
        cli_command(data_dir(), "export --format " + format + " --condition P- --mapping " +
                                    m.p_minus + " --episodes " + m.demos[0] + " " + m.demos[1] +
                                    " --out '" + (small / format).string() + "'");
    const RunResult full =
        run("unshare -m sh -c \"mount -t tmpfs -o size=256k seedumi-full '" + small.string() +
                "' || exit 77; " + export_cmd + "; rc=\\$?; echo left: \\$(ls -A '" +
                small.string() + "'); exit \\$rc\"",
            data_dir().string() + ".stderr");
    if (full.exit_code == 77) {
      std::cerr << "disk-full check skipped: no tmpfs mount here (needs root)\n";
      break;
    }
    ++full_runs;
    EXPECT_NE(full.exit_code, 0) << format;
    EXPECT_NE(full.exit_code, 130) << format;
    EXPECT_NE(full.err.find("No space left on device"), std::string::npos)
        << format << ": " << full.err;
    EXPECT_NE(full.out.find("left:\n"), std::string::npos) << format << ": " << full.out;
  }
  if (full_runs > 0) {
    const auto exports = json_of(cli("exports --json"));
    std::size_t failed = 0;
    for (const auto& e : exports)
      if (e["path"].get<std::string>().find("small-disk") != std::string::npos) {
        EXPECT_EQ(e["status"], "failed") << e.dump();
        ++failed;
      }
    EXPECT_EQ(failed, full_runs);
  }

  fs::remove_all(data_dir());
  for (const char* suffix : {".stderr", ".py.stderr"}) fs::remove(data_dir().string() + suffix);
}
