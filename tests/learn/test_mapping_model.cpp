// Mapping artifact: save -> load round trip, validation on load, real-time infer(), Python.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "core/errors.hpp"
#include "core/learn/mapping_model.hpp"
#include "learn_test_data.hpp"

using namespace seedumi;
using namespace seedumi::learn;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kJoints{"thumb_cmc", "index_mcp", "index_pip"};
constexpr std::size_t kK = 1;  // 3 inputs = a 1-wide layout per segment below

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(SEEDUMI_BINARY_DIR) / "test-tmp" / ("learn_" + name);
  fs::remove_all(dir);
  return dir;
}

ArtifactMetadata metadata() {
  ArtifactMetadata m;
  m.joint_order = kJoints;
  m.history_length_k = kK;
  m.input_layout = {{"encoders", 2}, {"encoder_history", 1}};
  m.training_episodes = {"ep-0001", "ep-0002"};
  m.metrics = {{"val_mse", 0.01}};
  return m;
}

const MlpRegressor& trained_model() {
  static const MlpRegressor model = [] {
    Matrix x, y;
    testdata::make_nonlinear(600, 11, x, y);
    MlpConfig c = testdata::small_config();
    c.max_epochs = 5;
    return MlpRegressor::train(x, y, c);
  }();
  return model;
}

fs::path saved_artifact(const std::string& name) {
  const fs::path dir = fresh_dir(name);
  save_artifact(trained_model(), metadata(), dir);
  return dir;
}

ArtifactExpectation expectation() {
  return {kJoints, kK};
}

}  // namespace

TEST(MappingModel, RoundTripGivesIdenticalOutputs) {
  const fs::path dir = saved_artifact("round_trip");
  ASSERT_TRUE(fs::is_regular_file(dir / "model.pt"));
  ASSERT_TRUE(fs::is_regular_file(dir / "metadata.json"));
  MappingModel loaded = MappingModel::load(dir, expectation());
  Matrix x, y;
  testdata::make_nonlinear(50, 12, x, y);
  const Matrix expected = trained_model().predict(x);
  EXPECT_EQ(loaded.predict(x).data, expected.data);  // same ops, same weights: bit-identical

  // The real-time path runs 1-row GEMMs instead of one batch GEMM: equal up to rounding.
  std::vector<float> out(3);
  for (std::size_t r = 0; r < x.rows; ++r) {
    ASSERT_EQ(loaded.infer(x.row(r), out.data()), InferStatus::Ok);
    for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(out[c], expected.at(r, c), 1e-5);
  }
  const ArtifactMetadata& meta = loaded.metadata();
  EXPECT_EQ(meta.training_episodes, metadata().training_episodes);
  EXPECT_EQ(meta.version, kArtifactVersion);
  EXPECT_FALSE(meta.created_utc.empty());
  EXPECT_EQ(meta.normalisation.input_mean, trained_model().normalisation().input_mean);
  ASSERT_EQ(meta.metrics.size(), 1u);
  EXPECT_DOUBLE_EQ(meta.metrics[0].second, 0.01);
}

TEST(MappingModel, RefusesMismatchedJointOrderAndK) {
  const fs::path dir = saved_artifact("mismatch");
  ArtifactExpectation wrong_k = expectation();
  wrong_k.history_length_k = 8;
  EXPECT_THROW((void)MappingModel::load(dir, wrong_k), ConfigError);
  ArtifactExpectation wrong_order = expectation();
  std::swap(wrong_order.joint_order[0], wrong_order.joint_order[1]);
  try {
    (void)MappingModel::load(dir, wrong_order);
    FAIL() << "joint order mismatch was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("metadata.json"), std::string::npos) << e.what();
  }
}

TEST(MappingModel, RefusesMissingOrCorruptFiles) {
  EXPECT_THROW((void)MappingModel::load(fresh_dir("nothing"), expectation()), IoError);

  const fs::path bad_model = saved_artifact("bad_model");
  std::ofstream(bad_model / "model.pt", std::ios::trunc) << "not a zip archive";
  try {
    (void)MappingModel::load(bad_model, expectation());
    FAIL() << "corrupt model.pt was accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("model.pt"), std::string::npos) << e.what();
  }

  const fs::path bad_meta = saved_artifact("bad_meta");
  std::ofstream(bad_meta / "metadata.json", std::ios::trunc) << "{\"version\": 1,";
  EXPECT_THROW((void)MappingModel::load(bad_meta, expectation()), FormatError);

  const fs::path no_field = saved_artifact("no_field");
  {
    std::ifstream in(no_field / "metadata.json");
    nlohmann::json j = nlohmann::json::parse(in);
    j.erase("joint_order");
    std::ofstream(no_field / "metadata.json", std::ios::trunc) << j.dump();
  }
  EXPECT_THROW((void)MappingModel::load(no_field, expectation()), FormatError);
}

TEST(MappingModel, SaveRejectsMetadataThatDoesNotFitTheModel) {
  ArtifactMetadata m = metadata();
  m.joint_order.pop_back();
  EXPECT_THROW(save_artifact(trained_model(), m, fresh_dir("bad_save")), ConfigError);
  m = metadata();
  m.input_layout = standard_input_layout(20, 8);
  EXPECT_THROW(save_artifact(trained_model(), m, fresh_dir("bad_save")), ConfigError);
}

TEST(MappingModel, NonFiniteInputIsRefusedWithoutTouchingOutput) {
  MappingModel model = MappingModel::load(saved_artifact("nan"), expectation());
  const float x_nan[3] = {0.1f, std::nanf(""), 0.2f};
  const float x_inf[3] = {INFINITY, 0.0f, 0.2f};
  float y[3] = {42.0f, 42.0f, 42.0f};
  EXPECT_EQ(model.infer(x_nan, y), InferStatus::NonFiniteInput);
  EXPECT_EQ(model.infer(x_inf, y), InferStatus::NonFiniteInput);
  EXPECT_EQ(y[0], 42.0f);
  const float x_ok[3] = {0.1f, 0.3f, 0.2f};
  EXPECT_EQ(model.infer(x_ok, y), InferStatus::Ok);
  EXPECT_TRUE(std::isfinite(y[0]));
}

TEST(MappingModel, StandardLayoutIs220WideFor20JointsAndK8) {
  std::size_t width = 0;
  for (const auto& s : standard_input_layout(20, 8)) width += s.width;
  EXPECT_EQ(width, 220u);
}

// Python gets raw-in, raw-out from model.pt alone (torch.jit.load), same numbers as C++.
TEST(MappingModel, PythonLoadsTheTorchScriptModule) {
  if (std::system("/usr/bin/python3 -c 'import torch' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-torch is not installed";
  const fs::path dir = saved_artifact("python");
  Matrix x, y;
  testdata::make_nonlinear(20, 13, x, y);
  const Matrix expected = trained_model().predict(x);
  {
    std::ofstream in(dir / "x.txt");
    in.precision(9);  // round-trips a float exactly
    for (const float v : x.data) in << v << '\n';
  }
  const fs::path script = dir / "check.py";
  std::ofstream(script)
      << "import sys, torch\n"
         "d = sys.argv[1]\n"
         "m = torch.jit.load(d + '/model.pt')\n"
         "x = torch.tensor([float(l) for l in open(d + '/x.txt')]).reshape(-1, 3)\n"
         "with open(d + '/y.txt', 'w') as f:\n"
         "    for v in m(x).flatten().tolist(): f.write(repr(v) + '\\n')\n";
  const std::string cmd = "/usr/bin/python3 " + script.string() + " " + dir.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream out(dir / "y.txt");
  // Same inputs and graph; libtorch builds may differ in the last bits only.
  for (const float e : expected.data) {
    double v = 0.0;
    ASSERT_TRUE(out >> v);
    EXPECT_NEAR(v, e, 1e-4);
  }
}

namespace {

// Feature-major input for G = 3 joints with F = 2 features each: column f*3 + j; joint j's
// target depends on its own two features only, differently per joint.
void make_joint_local(std::size_t rows, unsigned seed, Matrix& x, Matrix& y) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  x = Matrix(rows, 6);
  y = Matrix(rows, 3);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < 6; ++c) x.at(r, c) = u(rng);
    for (std::size_t j = 0; j < 3; ++j) {
      const float a = x.at(r, j);
      const float b = x.at(r, 3 + j);
      y.at(r, j) = static_cast<float>(j + 1) * std::sin(a) + (j == 1 ? b * b : -0.5f * b);
    }
  }
}

// Saves a 3-joint model (2 features each) as an artifact and loads it back.
MappingModel save_and_load_joint_local(const MlpRegressor& model, const std::string& name) {
  const fs::path dir = fresh_dir(name);
  ArtifactMetadata meta = metadata();
  meta.input_layout = {{"encoders", 3}, {"encoder_history", 3}};
  save_artifact(model, meta, dir);
  return MappingModel::load(dir, expectation());
}

// The loaded artifact gives the model's outputs: the TorchScript batch path bit-identical, the
// real-time path (1-row GEMMs) equal up to rounding on the first 50 rows.
void expect_artifact_reproduces(const MlpRegressor& model, MappingModel& loaded, const Matrix& x) {
  const Matrix expected = model.predict(x);
  EXPECT_EQ(loaded.predict(x).data, expected.data);
  std::vector<float> out(3);
  for (std::size_t r = 0; r < 50; ++r) {
    ASSERT_EQ(loaded.infer(x.row(r), out.data()), InferStatus::Ok);
    for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(out[c], expected.at(r, c), 1e-5);
  }
}

// Joint-local means joint-local: moving joint 2's features (columns 2 and 5) leaves the outputs
// of joints 0 and 1 bit-identical.
void expect_joint_two_moves_alone(const MlpRegressor& model, const Matrix& x) {
  const Matrix before = model.predict(x);
  Matrix moved = x;
  for (std::size_t r = 0; r < moved.rows; ++r) {
    moved.at(r, 2) += 0.5f;
    moved.at(r, 5) -= 0.5f;
  }
  const Matrix after = model.predict(moved);
  for (std::size_t r = 0; r < after.rows; ++r) {
    EXPECT_EQ(after.at(r, 0), before.at(r, 0));
    EXPECT_EQ(after.at(r, 1), before.at(r, 1));
  }
}

MlpRegressor joint_local_model() {
  Matrix x, y;
  make_joint_local(3000, 21, x, y);
  MlpConfig c = testdata::small_config();
  c.shape = {MlpLayout::JointLocal, 3};
  c.max_epochs = 40;
  return MlpRegressor::train(x, y, c);
}

}  // namespace

TEST(MappingModel, JointLocalNetLearnsPerJointFunctionsAndRoundTrips) {
  const MlpRegressor model = joint_local_model();
  EXPECT_EQ(model.input_size(), 6u);
  EXPECT_EQ(model.output_size(), 3u);
  EXPECT_EQ(model.layers().front().in, 2u + 3u);  // own features + one-hot joint id
  Matrix x, y;
  make_joint_local(400, 22, x, y);
  EXPECT_LT(model.mse(x, y), 0.02 * testdata::mean_column_variance(y));

  MappingModel loaded = save_and_load_joint_local(model, "joint_local");
  EXPECT_EQ(loaded.metadata().shape.layout, MlpLayout::JointLocal);
  EXPECT_EQ(loaded.metadata().shape.groups, 3u);
  expect_artifact_reproduces(model, loaded, x);
  expect_joint_two_moves_alone(model, x);
}

TEST(MappingModel, JointLocalRefusesWidthsNotDivisibleByTheJointCount) {
  Matrix x(100, 7), y(100, 3);
  MlpConfig c = testdata::small_config();
  c.shape = {MlpLayout::JointLocal, 3};
  EXPECT_THROW(MlpRegressor::train(x, y, c), ConfigError);
}

namespace {

// Joint j's target: its own terms plus a cross-joint term of the pose (feature 0 of every joint,
// the first 3 columns), which a purely joint-local net cannot see.
void make_with_cross_term(std::size_t rows, unsigned seed, Matrix& x, Matrix& y) {
  make_joint_local(rows, seed, x, y);
  for (std::size_t r = 0; r < rows; ++r) {
    const float pose = x.at(r, 0) + x.at(r, 1) - x.at(r, 2);
    for (std::size_t j = 0; j < 3; ++j) y.at(r, j) += 0.8f * pose * pose;
  }
}

MlpConfig context_config(ContextTraining training) {
  MlpConfig c = testdata::small_config();
  c.shape = {MlpLayout::JointLocal, 3, 3};
  c.context_training = training;
  c.max_epochs = 60;
  return c;
}

}  // namespace

TEST(MappingModel, PoseContextLearnsCrossJointTermsAndRoundTrips) {
  Matrix x, y, xt, yt;
  make_with_cross_term(4000, 31, x, y);
  make_with_cross_term(400, 32, xt, yt);
  const MlpRegressor with = MlpRegressor::train(x, y, context_config(ContextTraining::Learned));
  MlpConfig plain = context_config(ContextTraining::Learned);
  plain.shape.context_width = 0;
  const MlpRegressor without = MlpRegressor::train(x, y, plain);
  EXPECT_EQ(with.input_size(), 6u);
  EXPECT_EQ(with.layers().front().in, 2u + 3u + 3u);  // own features, one-hot id, pose
  // Measured in the same run: the pose term is what the plain joint-local net cannot fit.
  EXPECT_LT(with.mse(xt, yt), 0.5 * without.mse(xt, yt));

  MappingModel loaded = save_and_load_joint_local(with, "pose_context");
  EXPECT_EQ(loaded.metadata().shape.context_width, 3u);
  expect_artifact_reproduces(with, loaded, xt);
}

TEST(MappingModel, FrozenPoseContextStaysExactlyJointLocal) {
  Matrix x, y;
  make_with_cross_term(2000, 33, x, y);
  const MlpRegressor model = MlpRegressor::train(x, y, context_config(ContextTraining::Frozen));
  const DenseLayer& first = model.layers().front();
  for (std::size_t o = 0; o < first.out; ++o)
    for (std::size_t c = first.in - 3; c < first.in; ++c)
      ASSERT_EQ(first.weight[o * first.in + c], 0.0f) << "context weight " << o << "," << c;
  // Column 2 is also joint 2's pose column here: frozen, it reaches no other joint.
  expect_joint_two_moves_alone(model, x);
}

TEST(MappingModel, ContextWiderThanTheInputIsRefused) {
  Matrix x(100, 6), y(100, 3);
  MlpConfig c = context_config(ContextTraining::Learned);
  c.shape.context_width = 7;
  EXPECT_THROW(MlpRegressor::train(x, y, c), ConfigError);
  c.shape = {MlpLayout::Dense, 1, 3};
  EXPECT_THROW(MlpRegressor::train(x, y, c), ConfigError);
}

TEST(MappingModel, MetadataAndModuleMustAgreeOnTheLayout) {
  const fs::path dir = saved_artifact("layout_mismatch");
  nlohmann::json j;
  {
    std::ifstream in(dir / "metadata.json");
    j = nlohmann::json::parse(in);
  }
  j["architecture"]["layout"] = "joint_local";
  std::ofstream(dir / "metadata.json") << j.dump();
  EXPECT_THROW(MappingModel::load(dir, expectation()), FormatError);
  j["architecture"]["layout"] = "transformer";
  std::ofstream(dir / "metadata.json") << j.dump();
  try {
    MappingModel::load(dir, expectation());
    FAIL() << "an unknown layout loaded";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("transformer"), std::string::npos) << e.what();
  }
}

TEST(MappingModel, PythonRunsTheJointLocalModule) {
  if (std::system("/usr/bin/python3 -c 'import torch' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-torch is not installed";
  const MlpRegressor model = joint_local_model();
  const fs::path dir = fresh_dir("joint_local_python");
  ArtifactMetadata meta = metadata();
  meta.input_layout = {{"encoders", 3}, {"encoder_history", 3}};
  save_artifact(model, meta, dir);
  Matrix x, y;
  make_joint_local(20, 23, x, y);
  {
    std::ofstream in(dir / "x.txt");
    in.precision(9);
    for (const float v : x.data) in << v << '\n';
  }
  std::ofstream(dir / "check.py")
      << "import sys, torch\n"
         "d = sys.argv[1]\n"
         "m = torch.jit.load(d + '/model.pt')\n"
         "x = torch.tensor([float(l) for l in open(d + '/x.txt')]).reshape(-1, 6)\n"
         "with open(d + '/y.txt', 'w') as f:\n"
         "    for v in m(x).flatten().tolist(): f.write(repr(v) + '\\n')\n";
  const std::string cmd = "/usr/bin/python3 " + (dir / "check.py").string() + " " + dir.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream out(dir / "y.txt");
  for (const float e : model.predict(x).data) {
    double v = 0.0;
    ASSERT_TRUE(out >> v);
    EXPECT_NEAR(v, e, 1e-4);
  }
}
