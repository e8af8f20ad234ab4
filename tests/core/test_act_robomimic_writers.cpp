// ACT / ALOHA and robomimic HDF5 exports, read back with Debian's h5py the way
// the training loaders read them (tests/core/hdf5_export/read_exports.py).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "core/export/act_hdf5_writer.hpp"
#include "core/export/robomimic_writer.hpp"
#include "tests/core/temp_dir.hpp"

namespace seedumi {
namespace {

using nlohmann::json;

constexpr const char* kPython = "/usr/bin/python3";
constexpr std::size_t kQposWidth = 20;
constexpr std::size_t kActionWidth = 26;
constexpr std::size_t kImagePx = 16;

std::filesystem::path reader_script() {
  return std::filesystem::path(SEEDUMI_SOURCE_DIR) / "tests" / "core" / "hdf5_export" /
         "read_exports.py";
}

std::string quoted(const std::string& text) {
  return "'" + text + "'";
}

// Runs the reader script and parses its JSON; throws with its output on failure.
json read_export(const std::vector<std::string>& args) {
  std::string command = std::string(kPython) + " " + quoted(reader_script().string());
  for (const auto& a : args) command += " " + quoted(a);
  command += " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run " + command);
  std::string output;
  char buffer[65536];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, got);
  const int status = ::pclose(pipe);
  if (status != 0) throw std::runtime_error(command + " failed:\n" + output);
  return json::parse(output);
}

// The studio's exports are checked with Debian's h5py: missing it is a setup
// error, not a reason to skip.
bool have_h5py() {
  const std::string probe = std::string(kPython) + " -c 'import h5py, numpy' >/dev/null 2>&1";
  return std::system(probe.c_str()) == 0;
}
#define REQUIRE_H5PY()                                                                       \
  do {                                                                                       \
    if (!have_h5py()) {                                                                      \
      FAIL() << kPython << " cannot import h5py and numpy: install them with "               \
             << "'sudo apt install python3-h5py python3-numpy' (Debian's packages are what " \
             << "tests/core/hdf5_export/read_exports.py runs on)";                           \
    }                                                                                        \
  } while (false)

double f32(double v) {
  return static_cast<double>(static_cast<float>(v));
}

// Deterministic, not exactly representable in float32 (so rounding is exercised).
double qpos_value(std::size_t e, std::size_t t, std::size_t j) {
  return std::sin(0.37 * static_cast<double>(e * 1000 + t * 31 + j)) * 1.7;
}
double action_value(std::size_t e, std::size_t t, std::size_t j) {
  return std::cos(0.11 * static_cast<double>(e * 1000 + t * 17 + j)) * 2.3 + 0.1;
}
std::uint8_t pixel(std::size_t e, std::size_t t, std::size_t c, std::size_t i) {
  return static_cast<std::uint8_t>((e * 31 + t * 7 + c * 101 + i * 3) & 0xFF);
}
// Stand-in JPEG bytes: never zero, so the zero padding is told apart.
std::vector<std::uint8_t> fake_jpeg(std::size_t t, std::size_t c) {
  std::vector<std::uint8_t> bytes(40 + (t * 37 + c * 11) % 90);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    bytes[i] = static_cast<std::uint8_t>(1 + (t * 5 + c * 3 + i) % 250);
  }
  return bytes;
}

struct ActEpisodeData {
  std::size_t index = 0;
  std::size_t frames = 0;
  bool sim = false;
  bool with_effort = false;
  bool with_qvel = true;
  std::size_t expected_frames = 0;
};

std::vector<double> row(double (*value)(std::size_t, std::size_t, std::size_t), std::size_t e,
                        std::size_t t, std::size_t width, double offset = 0.0) {
  std::vector<double> out(width);
  for (std::size_t j = 0; j < width; ++j) out[j] = value(e, t, j) + offset;
  return out;
}

const std::vector<ActCamera> kCameras = {{"cam_high", kImagePx, kImagePx},
                                         {"cam_left_wrist", kImagePx, kImagePx}};

void write_act_episode(const std::filesystem::path& file, const ActEpisodeData& d,
                       ActImageStorage storage) {
  ActEpisodeLayout layout;
  layout.qpos_width = kQposWidth;
  layout.action_width = kActionWidth;
  layout.with_effort = d.with_effort;
  layout.cameras = kCameras;
  layout.image_storage = storage;
  layout.sim = d.sim;
  layout.expected_frames = d.expected_frames;
  ActEpisodeWriter writer(file, layout);
  for (std::size_t t = 0; t < d.frames; ++t) {
    const auto qpos = row(qpos_value, d.index, t, kQposWidth);
    const auto qvel = row(qpos_value, d.index, t, kQposWidth, 10.0);
    const auto effort = row(qpos_value, d.index, t, kQposWidth, -5.0);
    const auto action = row(action_value, d.index, t, kActionWidth);
    std::vector<std::vector<std::uint8_t>> images;
    for (std::size_t c = 0; c < kCameras.size(); ++c) {
      if (storage == ActImageStorage::Jpeg) {
        images.push_back(fake_jpeg(t, c));
      } else {
        images.emplace_back(kImagePx * kImagePx * 3);
        for (std::size_t i = 0; i < images.back().size(); ++i) {
          images.back()[i] = pixel(d.index, t, c, i);
        }
      }
    }
    ActFrame frame;
    frame.qpos = qpos;
    if (d.with_qvel) frame.qvel = qvel;
    if (d.with_effort) frame.effort = effort;
    frame.action = action;
    for (const auto& image : images) frame.images.emplace_back(image);
    writer.append(frame);
  }
  EXPECT_EQ(writer.frames(), d.frames);
  writer.close();
  EXPECT_TRUE(writer.is_closed());
}

// Compares a (rows, width) JSON array with value(e, t, j) rounded to float32.
void expect_rows(const json& values, std::size_t rows, std::size_t width,
                 const std::function<double(std::size_t, std::size_t)>& value,
                 const std::string& what) {
  ASSERT_EQ(values.size(), rows) << what;
  for (std::size_t t = 0; t < rows; ++t) {
    ASSERT_EQ(values[t].size(), width) << what;
    for (std::size_t j = 0; j < width; ++j) {
      ASSERT_EQ(values[t][j].get<double>(), f32(value(t, j)))
          << what << " [" << t << "][" << j << "]";
    }
  }
}

std::string camera_list() {
  std::string names;
  for (const auto& c : kCameras) names += (names.empty() ? "" : ",") + c.name;
  return names;
}

TEST(ActHdf5Writer, RawEpisodesOfDifferentLengthsReadLikeActsLoader) {
  REQUIRE_H5PY();
  test::TempDir dir("seedumi-act");
  const std::vector<ActEpisodeData> episodes = {
      {.index = 0, .frames = 7, .sim = false, .with_effort = true, .expected_frames = 7},
      {.index = 1, .frames = 12, .sim = true, .with_qvel = false},
      {.index = 2, .frames = 20, .sim = false, .expected_frames = 5},  // hint too small
  };
  for (const auto& d : episodes) {
    const auto file = ActEpisodeWriter::episode_path(dir.path(), d.index);
    EXPECT_EQ(file.filename(), "episode_" + std::to_string(d.index) + ".hdf5");
    write_act_episode(file, d, ActImageStorage::Raw);
    const std::size_t start_ts = d.frames / 2;
    const json r = read_export({"act", file.string(), camera_list(), std::to_string(start_ts)});
    const std::size_t e = d.index;
    const std::size_t T = d.frames;

    const json& sim = r["attrs"]["/"]["sim"];
    EXPECT_EQ(sim["pytype"], "bool_");  // h5py's numpy bool, as ALOHA writes it
    EXPECT_EQ(sim["value"].get<bool>(), d.sim);
    EXPECT_FALSE(r["attrs"]["/"].contains("compress"));

    const json& ds = r["datasets"];
    std::vector<std::string> expected_paths = {"/action", "/observations/qpos",
                                               "/observations/qvel"};
    for (const auto& c : kCameras) expected_paths.push_back("/observations/images/" + c.name);
    if (d.with_effort) expected_paths.push_back("/observations/effort");
    EXPECT_EQ(ds.size(), expected_paths.size()) << ds.dump().substr(0, 400);
    for (const auto& p : expected_paths) ASSERT_TRUE(ds.contains(p)) << p;

    for (const char* p : {"/observations/qpos", "/observations/qvel"}) {
      EXPECT_EQ(ds[p]["shape"], json::array({T, kQposWidth})) << p;
      EXPECT_EQ(ds[p]["dtype"], "float32") << p;
    }
    EXPECT_EQ(ds["/action"]["shape"], json::array({T, kActionWidth}));
    EXPECT_EQ(ds["/action"]["dtype"], "float32");
    // expected_frames sizes the chunks of the vectors (256 rows when unknown).
    const std::size_t chunk_rows = d.expected_frames > 0 ? d.expected_frames : 256;
    EXPECT_EQ(ds["/action"]["chunks"], json::array({chunk_rows, kActionWidth}));
    expect_rows(
        ds["/observations/qpos"]["values"], T, kQposWidth,
        [&](std::size_t t, std::size_t j) { return qpos_value(e, t, j); }, "qpos");
    expect_rows(
        ds["/observations/qvel"]["values"], T, kQposWidth,
        [&](std::size_t t, std::size_t j) { return d.with_qvel ? qpos_value(e, t, j) + 10.0 : 0; },
        "qvel");
    if (d.with_effort) {
      expect_rows(
          ds["/observations/effort"]["values"], T, kQposWidth,
          [&](std::size_t t, std::size_t j) { return qpos_value(e, t, j) - 5.0; }, "effort");
    }
    expect_rows(
        ds["/action"]["values"], T, kActionWidth,
        [&](std::size_t t, std::size_t j) { return action_value(e, t, j); }, "action");
    for (std::size_t c = 0; c < kCameras.size(); ++c) {
      const json& image = ds["/observations/images/" + kCameras[c].name];
      EXPECT_EQ(image["shape"], json::array({T, kImagePx, kImagePx, 3}));
      EXPECT_EQ(image["dtype"], "uint8");
      EXPECT_EQ(image["chunks"], json::array({1, kImagePx, kImagePx, 3}));
      const json& frames = image["values"];
      ASSERT_EQ(frames.size(), T);
      std::size_t mismatches = 0;
      for (std::size_t t = 0; t < T; ++t) {
        std::size_t i = 0;
        for (const auto& y : frames[t]) {
          for (const auto& x : y) {
            for (const auto& channel : x) mismatches += channel.get<int>() != pixel(e, t, c, i++);
          }
        }
      }
      EXPECT_EQ(mismatches, 0u) << kCameras[c].name;
    }

    // What EpisodicDataset.__getitem__ got at start_ts.
    const json& loader = r["loader"];
    EXPECT_EQ(loader["is_sim_truthy"].get<bool>(), d.sim);
    EXPECT_EQ(loader["is_sim_pytype"], "bool_");
    EXPECT_FALSE(loader["compressed_truthy"].get<bool>());
    EXPECT_EQ(loader["original_action_shape"], json::array({T, kActionWidth}));
    EXPECT_EQ(loader["qpos_dtype"], "float32");
    for (std::size_t j = 0; j < kQposWidth; ++j) {
      EXPECT_EQ(loader["qpos"][j].get<double>(), f32(qpos_value(e, start_ts, j)));
    }
    // Real data takes actions from t-1 ("to make timesteps more aligned").
    const std::size_t action_from = d.sim ? start_ts : start_ts - 1;
    EXPECT_EQ(loader["action_len"].get<std::size_t>(), T - action_from);
    for (std::size_t j = 0; j < kActionWidth; ++j) {
      EXPECT_EQ(loader["first_action"][j].get<double>(), f32(action_value(e, action_from, j)));
    }
    EXPECT_EQ(loader["stacked_images_shape"],
              json::array({kCameras.size(), kImagePx, kImagePx, 3}));
    for (std::size_t c = 0; c < kCameras.size(); ++c) {
      const json& image = loader["images"][kCameras[c].name];
      EXPECT_EQ(image["shape"], json::array({kImagePx, kImagePx, 3}));
      ASSERT_EQ(image["values"].size(), kImagePx * kImagePx * 3);
      EXPECT_EQ(image["values"][5].get<int>(), pixel(e, start_ts, c, 5));
      EXPECT_EQ(image["values"][700].get<int>(), pixel(e, start_ts, c, 700));
    }
  }
}

TEST(ActHdf5Writer, JpegEpisodeHasActPlusPlusCompressLayout) {
  REQUIRE_H5PY();
  test::TempDir dir("seedumi-act-jpeg");
  const ActEpisodeData d{.index = 0, .frames = 9, .sim = false};
  const auto file = ActEpisodeWriter::episode_path(dir.path(), 0);
  write_act_episode(file, d, ActImageStorage::Jpeg);
  const std::size_t start_ts = 4;
  const json r = read_export({"act", file.string(), camera_list(), std::to_string(start_ts)});

  EXPECT_EQ(r["attrs"]["/"]["compress"]["pytype"], "bool_");
  EXPECT_TRUE(r["attrs"]["/"]["compress"]["value"].get<bool>());
  EXPECT_EQ(r["attrs"]["/"]["sim"]["value"].get<bool>(), false);
  const json& ds = r["datasets"];
  const json& compress_len = ds["/compress_len"];
  EXPECT_EQ(compress_len["shape"], json::array({kCameras.size(), d.frames}));
  EXPECT_EQ(compress_len["dtype"], "float32");  // as act-plus-plus's tools create it
  for (std::size_t c = 0; c < kCameras.size(); ++c) {
    std::size_t max_len = 0;
    for (std::size_t t = 0; t < d.frames; ++t) {
      const auto jpeg = fake_jpeg(t, c);
      max_len = std::max(max_len, jpeg.size());
      EXPECT_EQ(compress_len["values"][c][t].get<double>(), static_cast<double>(jpeg.size()));
    }
    const json& image = ds["/observations/images/" + kCameras[c].name];
    EXPECT_EQ(image["shape"], json::array({d.frames, max_len}));
    EXPECT_EQ(image["dtype"], "uint8");
    for (std::size_t t = 0; t < d.frames; ++t) {
      const auto jpeg = fake_jpeg(t, c);
      const json& padded = image["values"][t];
      ASSERT_EQ(padded.size(), max_len);
      for (std::size_t i = 0; i < max_len; ++i) {
        ASSERT_EQ(padded[i].get<int>(), i < jpeg.size() ? jpeg[i] : 0)
            << kCameras[c].name << " t=" << t << " byte " << i;
      }
    }
    const json& loaded = r["loader"]["images"][kCameras[c].name];
    EXPECT_EQ(loaded["shape"], json::array({max_len}));
    const auto jpeg = fake_jpeg(start_ts, c);
    EXPECT_EQ(loaded["jpeg"], json(jpeg));
    EXPECT_TRUE(loaded["padding_is_zero"].get<bool>());
  }
  EXPECT_TRUE(r["loader"]["compressed_truthy"].get<bool>());
  EXPECT_EQ(r["loader"]["compress_len_shape"], json::array({kCameras.size(), d.frames}));
  EXPECT_EQ(ds["/action"]["shape"], json::array({d.frames, kActionWidth}));
}

TEST(ActHdf5Writer, RejectsBadLayoutsFramesAndExistingFiles) {
  test::TempDir dir("seedumi-act-errors");
  ActEpisodeLayout layout;
  layout.qpos_width = 2;
  layout.action_width = 3;
  layout.cameras = {{"cam", 2, 2}};
  const auto file = dir / "episode_0.hdf5";

  auto bad = layout;
  bad.cameras.push_back({"cam", 2, 2});
  EXPECT_THROW(ActEpisodeWriter(file, bad), ConfigError);
  bad = layout;
  bad.cameras[0].name = "a/b";
  EXPECT_THROW(ActEpisodeWriter(file, bad), ConfigError);
  bad = layout;
  bad.action_width = 0;
  EXPECT_THROW(ActEpisodeWriter(file, bad), ConfigError);
  bad = layout;
  bad.cameras.clear();
  bad.image_storage = ActImageStorage::Jpeg;
  EXPECT_THROW(ActEpisodeWriter(file, bad), ConfigError);
  EXPECT_FALSE(std::filesystem::exists(file));

  {
    ActEpisodeWriter writer(file, layout);
    const std::vector<double> qpos(2, 0.5);
    const std::vector<double> action(3, 0.25);
    const std::vector<std::uint8_t> image(2 * 2 * 3, 9);
    const std::vector<std::uint8_t> short_image(5, 9);
    ActFrame frame{.qpos = qpos, .qvel = {}, .effort = {}, .action = action, .images = {image}};
    EXPECT_THROW(writer.close(), ConfigError);  // no frame yet
    ActFrame wrong = frame;
    wrong.action = qpos;
    try {
      writer.append(wrong);
      ADD_FAILURE() << "a 2-wide action was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("action"), std::string::npos) << e.what();
    }
    wrong = frame;
    wrong.effort = qpos;  // the layout has no effort
    EXPECT_THROW(writer.append(wrong), ConfigError);
    wrong = frame;
    wrong.images = {short_image};
    EXPECT_THROW(writer.append(wrong), ConfigError);
    wrong.images = {};
    EXPECT_THROW(writer.append(wrong), ConfigError);
    writer.append(frame);  // still usable after refused frames
    EXPECT_EQ(writer.frames(), 1u);
    writer.close();
    EXPECT_THROW(writer.append(frame), ConfigError);
  }
  ASSERT_TRUE(std::filesystem::exists(file));
  const auto size = std::filesystem::file_size(file);
  try {
    ActEpisodeWriter again(file, layout);
    ADD_FAILURE() << "an existing file was overwritten";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(std::filesystem::file_size(file), size);  // untouched, not deleted

  const auto unfinished = dir / "episode_1.hdf5";
  {
    ActEpisodeWriter writer(unfinished, layout);
    EXPECT_TRUE(std::filesystem::exists(unfinished));
  }
  EXPECT_FALSE(std::filesystem::exists(unfinished));  // never closed: deleted
  EXPECT_THROW(ActEpisodeWriter(dir / "missing" / "episode_0.hdf5", layout), IoError);
}

// ---------------------------------------------------------------------------
// robomimic

constexpr std::size_t kImageObsPx = 4;

RobomimicLayout robomimic_layout() {
  RobomimicLayout layout;
  layout.obs = {
      {.name = "joint_pos", .element = RobomimicObsKey::Element::Float, .shape = {kQposWidth}},
      {.name = "agentview_image",
       .element = RobomimicObsKey::Element::UInt8,
       .shape = {kImageObsPx, kImageObsPx, 3}},
  };
  layout.action_width = kActionWidth;
  layout.env_args_json = R"({"env_name": "wuji_rx75", "type": 2, "env_kwargs": {"fps": 30}})";
  return layout;
}

std::uint8_t obs_pixel(std::size_t demo, std::size_t t, std::size_t i) {
  return static_cast<std::uint8_t>((demo * 50 + t * 9 + i) & 0xFF);
}
double reward_value(std::size_t demo, std::size_t t) {
  return 0.1 * static_cast<double>(t) + static_cast<double>(demo) / 3.0;
}

void write_demos(RobomimicWriter& writer, const std::vector<std::size_t>& lengths) {
  for (std::size_t demo = 0; demo < lengths.size(); ++demo) {
    EXPECT_EQ(writer.begin_demo(demo == 0 ? lengths[0] : 0), "demo_" + std::to_string(demo));
    for (std::size_t t = 0; t < lengths[demo]; ++t) {
      const auto joints = row(qpos_value, demo, t, kQposWidth);
      const auto action = row(action_value, demo, t, kActionWidth);
      std::vector<std::uint8_t> image(kImageObsPx * kImageObsPx * 3);
      for (std::size_t i = 0; i < image.size(); ++i) image[i] = obs_pixel(demo, t, i);
      RobomimicStep step;
      step.obs = {std::span<const double>(joints), std::span<const std::uint8_t>(image)};
      step.action = action;
      step.reward = reward_value(demo, t);
      writer.append_step(step);
    }
    writer.end_demo();
  }
}

TEST(RobomimicWriter, DemosReadLikeSequenceDataset) {
  REQUIRE_H5PY();
  test::TempDir dir("seedumi-robomimic");
  const auto file = dir / "demos.hdf5";
  const std::vector<std::size_t> lengths = {5, 9, 1};
  {
    RobomimicWriter writer(file, robomimic_layout());
    write_demos(writer, lengths);
    writer.add_mask("train", {"demo_0", "demo_1"});
    writer.add_mask("valid", {"demo_2"});
    EXPECT_EQ(writer.total_samples(), 15);
    EXPECT_EQ(writer.demos(), (std::vector<std::string>{"demo_0", "demo_1", "demo_2"}));
    writer.close();
  }
  const json r = read_export({"robomimic", file.string()});
  const json& loader = r["loader"];
  EXPECT_EQ(loader["total"].get<int>(), 15);
  EXPECT_EQ(loader["total_pytype"], "int64");
  EXPECT_EQ(loader["env_args_pytype"], "str");
  EXPECT_EQ(loader["env_meta"], json::parse(robomimic_layout().env_args_json));
  EXPECT_EQ(loader["demos"], json::array({"demo_0", "demo_1", "demo_2"}));
  EXPECT_EQ(loader["masks"]["train"], json::array({"demo_0", "demo_1"}));
  EXPECT_EQ(loader["masks"]["valid"], json::array({"demo_2"}));
  EXPECT_EQ(r["datasets"]["/mask/train"]["dtype"], "|S6");
  EXPECT_EQ(r["attrs"]["/data"]["env_args"]["pytype"], "str");

  const json& ds = r["datasets"];
  for (std::size_t demo = 0; demo < lengths.size(); ++demo) {
    const std::string name = "demo_" + std::to_string(demo);
    const std::string base = "/data/" + name;
    const std::size_t N = lengths[demo];
    EXPECT_EQ(loader["num_samples"][name].get<std::size_t>(), N);
    EXPECT_EQ(r["attrs"][base]["num_samples"]["pytype"], "int64");
    EXPECT_EQ(loader["actions_as_float32_shape"][name], json::array({N, kActionWidth}));

    EXPECT_EQ(ds[base + "/actions"]["dtype"], "float64");
    EXPECT_EQ(ds[base + "/actions"]["shape"], json::array({N, kActionWidth}));
    const json& actions = ds[base + "/actions"]["values"];
    for (std::size_t t = 0; t < N; ++t) {
      for (std::size_t j = 0; j < kActionWidth; ++j) {
        ASSERT_EQ(actions[t][j].get<double>(), action_value(demo, t, j));
      }
    }
    EXPECT_EQ(ds[base + "/rewards"]["shape"], json::array({N}));
    EXPECT_EQ(ds[base + "/dones"]["shape"], json::array({N}));
    EXPECT_EQ(ds[base + "/dones"]["dtype"], "uint8");
    for (std::size_t t = 0; t < N; ++t) {
      EXPECT_EQ(ds[base + "/rewards"]["values"][t].get<double>(), reward_value(demo, t));
      EXPECT_EQ(ds[base + "/dones"]["values"][t].get<int>(), t + 1 == N ? 1 : 0);
    }
    for (const char* prefix : {"/obs/", "/next_obs/"}) {
      const bool next = std::string(prefix) == "/next_obs/";
      // next_obs[t] = obs[t + 1]; the last step repeats its own obs.
      auto source = [&](std::size_t t) { return next ? std::min(t + 1, N - 1) : t; };
      const json& joints = ds[base + prefix + "joint_pos"];
      EXPECT_EQ(joints["shape"], json::array({N, kQposWidth}));
      EXPECT_EQ(joints["dtype"], "float64");
      for (std::size_t t = 0; t < N; ++t) {
        for (std::size_t j = 0; j < kQposWidth; ++j) {
          ASSERT_EQ(joints["values"][t][j].get<double>(), qpos_value(demo, source(t), j))
              << base << prefix << " t=" << t;
        }
      }
      const json& image = ds[base + prefix + "agentview_image"];
      EXPECT_EQ(image["shape"], json::array({N, kImageObsPx, kImageObsPx, 3}));
      EXPECT_EQ(image["dtype"], "uint8");
      for (std::size_t t = 0; t < N; ++t) {
        std::size_t i = 0;
        for (const auto& y : image["values"][t]) {
          for (const auto& x : y) {
            for (const auto& channel : x) {
              ASSERT_EQ(channel.get<int>(), obs_pixel(demo, source(t), i++))
                  << base << prefix << " t=" << t;
            }
          }
        }
      }
    }
  }
}

TEST(RobomimicWriter, Float32WithoutNextObs) {
  REQUIRE_H5PY();
  test::TempDir dir("seedumi-robomimic-f32");
  const auto file = dir / "demos.hdf5";
  auto layout = robomimic_layout();
  layout.float_type = RobomimicFloat::Float32;
  layout.write_next_obs = false;
  layout.env_args_json = kRobomimicDefaultEnvArgs;
  {
    RobomimicWriter writer(file, layout);
    write_demos(writer, {3, 4});
    writer.close();
  }
  const json r = read_export({"robomimic", file.string()});
  EXPECT_EQ(r["loader"]["total"].get<int>(), 7);
  EXPECT_EQ(r["loader"]["env_meta"]["type"].get<int>(), 2);
  EXPECT_TRUE(r["loader"]["masks"].empty());
  const json& ds = r["datasets"];
  EXPECT_FALSE(ds.contains("/data/demo_0/next_obs/joint_pos"));
  EXPECT_FALSE(r["attrs"].contains("/data/demo_0/next_obs"));
  EXPECT_EQ(ds["/data/demo_1/obs/joint_pos"]["dtype"], "float32");
  EXPECT_EQ(ds["/data/demo_1/actions"]["dtype"], "float32");
  EXPECT_EQ(ds["/data/demo_1/rewards"]["dtype"], "float32");
  EXPECT_EQ(ds["/data/demo_1/actions"]["values"][3][25].get<double>(), f32(action_value(1, 3, 25)));
  EXPECT_EQ(ds["/data/demo_1/obs/joint_pos"]["values"][2][7].get<double>(),
            f32(qpos_value(1, 2, 7)));
}

TEST(RobomimicWriter, RejectsMisuse) {
  test::TempDir dir("seedumi-robomimic-errors");
  const auto file = dir / "demos.hdf5";
  auto bad = robomimic_layout();
  bad.env_args_json = "[1, 2]";
  EXPECT_THROW(RobomimicWriter(file, bad), ConfigError);
  bad = robomimic_layout();
  bad.env_args_json = "{not json";
  EXPECT_THROW(RobomimicWriter(file, bad), ConfigError);
  bad = robomimic_layout();
  bad.obs.push_back(bad.obs.front());
  EXPECT_THROW(RobomimicWriter(file, bad), ConfigError);
  bad = robomimic_layout();
  bad.obs[0].shape = {3, 0};
  EXPECT_THROW(RobomimicWriter(file, bad), ConfigError);
  EXPECT_FALSE(std::filesystem::exists(file));

  {
    RobomimicWriter writer(file, robomimic_layout());
    const std::vector<double> joints(kQposWidth, 0.5);
    const std::vector<double> action(kActionWidth, 0.25);
    const std::vector<std::uint8_t> image(kImageObsPx * kImageObsPx * 3, 7);
    RobomimicStep step;
    step.obs = {std::span<const double>(joints), std::span<const std::uint8_t>(image)};
    step.action = action;
    EXPECT_THROW(writer.append_step(step), ConfigError);  // no demo open
    EXPECT_THROW(writer.end_demo(), ConfigError);
    EXPECT_EQ(writer.begin_demo(), "demo_0");
    EXPECT_THROW(writer.begin_demo(), ConfigError);  // still open
    EXPECT_THROW(writer.end_demo(), ConfigError);    // no steps: dropped
    EXPECT_EQ(writer.begin_demo(), "demo_0");        // the name is reused
    RobomimicStep wrong = step;
    wrong.obs = {std::span<const std::uint8_t>(image), std::span<const std::uint8_t>(image)};
    try {
      writer.append_step(wrong);
      ADD_FAILURE() << "bytes for a float key were accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("joint_pos"), std::string::npos) << e.what();
    }
    wrong = step;
    wrong.action = joints;
    EXPECT_THROW(writer.append_step(wrong), ConfigError);
    writer.append_step(step);
    EXPECT_THROW(writer.close(), ConfigError);                        // demo open
    EXPECT_THROW(writer.add_mask("train", {"demo_0"}), ConfigError);  // not ended yet
    writer.end_demo();
    EXPECT_THROW(writer.add_mask("train", {"demo_7"}), ConfigError);
    EXPECT_THROW(writer.add_mask("a/b", {"demo_0"}), ConfigError);
    writer.add_mask("train", {"demo_0"});
    EXPECT_THROW(writer.add_mask("train", {"demo_0"}), ConfigError);
    writer.close();
    EXPECT_THROW(writer.begin_demo(), ConfigError);
  }
  EXPECT_TRUE(std::filesystem::exists(file));
  EXPECT_THROW(RobomimicWriter(file, robomimic_layout()), IoError);
  EXPECT_TRUE(std::filesystem::exists(file));

  const auto unfinished = dir / "unfinished.hdf5";
  {
    RobomimicWriter writer(unfinished, robomimic_layout());
    writer.begin_demo();
  }
  EXPECT_FALSE(std::filesystem::exists(unfinished));
}

}  // namespace
}  // namespace seedumi
