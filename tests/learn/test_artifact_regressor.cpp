// load_mlp_regressor: an artifact saved by save_artifact comes back as the same regressor.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <random>

#include "core/errors.hpp"
#include "core/learn/artifact_regressor.hpp"
#include "learn_test_data.hpp"

using namespace seedumi;
using namespace seedumi::learn;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(SEEDUMI_BINARY_DIR) / "test-tmp" / ("learn_artifact_" + name);
  fs::remove_all(dir);
  return dir;
}

// Joint-local over 4 joints, K=1: features e | e_{t-1} | de/dt | direction, 4 wide each.
constexpr std::size_t kJoints = 4;

void make_joint_local_data(Matrix& x, Matrix& y) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  x = Matrix(800, 4 * kJoints);
  y = Matrix(800, kJoints);
  for (std::size_t r = 0; r < x.rows; ++r) {
    for (std::size_t c = 0; c < x.cols; ++c) x.at(r, c) = u(rng);
    for (std::size_t j = 0; j < kJoints; ++j)
      y.at(r, j) = 0.8f * x.at(r, j) + 0.1f * x.at(r, kJoints + j) * x.at(r, j);
  }
}

ArtifactMetadata metadata_for(std::size_t joints, std::size_t k) {
  ArtifactMetadata m;
  for (std::size_t j = 0; j < joints; ++j) m.joint_order.push_back("j" + std::to_string(j));
  m.history_length_k = k;
  m.input_layout = standard_input_layout(joints, k);
  return m;
}

void expect_bit_identical(const Matrix& a, const Matrix& b) {
  ASSERT_EQ(a.rows, b.rows);
  ASSERT_EQ(a.cols, b.cols);
  EXPECT_EQ(std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)), 0);
}

}  // namespace

TEST(ArtifactRegressor, JointLocalRoundTripIsBitIdentical) {
  Matrix x, y;
  make_joint_local_data(x, y);
  MlpConfig c = testdata::small_config();
  c.shape = {MlpLayout::JointLocal, kJoints};
  c.max_epochs = 3;
  const MlpRegressor model = MlpRegressor::train(x, y, c);
  const fs::path dir = fresh_dir("joint_local");
  save_artifact(model, metadata_for(kJoints, 1), dir);

  const MlpRegressor back = load_mlp_regressor(dir, {metadata_for(kJoints, 1).joint_order, 1});
  EXPECT_EQ(back.shape().layout, MlpLayout::JointLocal);
  EXPECT_EQ(back.shape().groups, kJoints);
  ASSERT_EQ(back.layers().size(), model.layers().size());
  for (std::size_t i = 0; i < model.layers().size(); ++i) {
    EXPECT_EQ(back.layers()[i].weight, model.layers()[i].weight);
    EXPECT_EQ(back.layers()[i].bias, model.layers()[i].bias);
  }
  expect_bit_identical(back.predict(x), model.predict(x));
}

TEST(ArtifactRegressor, PoseContextRoundTripIsBitIdentical) {
  Matrix x, y;
  make_joint_local_data(x, y);
  MlpConfig c = testdata::small_config();
  c.shape = {MlpLayout::JointLocal, kJoints, kJoints};  // the current encoders as context
  c.max_epochs = 3;
  const MlpRegressor model = MlpRegressor::train(x, y, c);
  const fs::path dir = fresh_dir("context");
  save_artifact(model, metadata_for(kJoints, 1), dir);
  const MlpRegressor back = load_mlp_regressor(dir, {metadata_for(kJoints, 1).joint_order, 1});
  EXPECT_EQ(back.shape().context_width, kJoints);
  expect_bit_identical(back.predict(x), model.predict(x));
}

TEST(ArtifactRegressor, DenseRoundTripIsBitIdentical) {
  Matrix x, y;
  testdata::make_nonlinear(400, 5, x, y);
  MlpConfig c = testdata::small_config();
  c.max_epochs = 3;
  const MlpRegressor model = MlpRegressor::train(x, y, c);
  const fs::path dir = fresh_dir("dense");
  ArtifactMetadata m;
  m.joint_order = {"a", "b", "c"};
  m.history_length_k = 1;
  m.input_layout = {{"encoders", 2}, {"encoder_history", 1}};
  save_artifact(model, m, dir);
  const MlpRegressor back = load_mlp_regressor(dir, {m.joint_order, 1});
  expect_bit_identical(back.predict(x), model.predict(x));
}

TEST(ArtifactRegressor, RefusesAnotherKAndAMissingFolder) {
  Matrix x, y;
  make_joint_local_data(x, y);
  MlpConfig c = testdata::small_config();
  c.shape = {MlpLayout::JointLocal, kJoints};
  c.max_epochs = 1;
  const fs::path dir = fresh_dir("refuse");
  save_artifact(MlpRegressor::train(x, y, c), metadata_for(kJoints, 1), dir);
  EXPECT_THROW(load_mlp_regressor(dir, {metadata_for(kJoints, 1).joint_order, 2}), ConfigError);
  EXPECT_THROW(load_mlp_regressor(dir / "nope", {metadata_for(kJoints, 1).joint_order, 1}),
               IoError);
}
