// The TorchScript policy normalises the state with the dataset's stats.json
// and unnormalises the actions, around a tiny module written here in
// TorchScript with libtorch's C++ API (Module::define; Debian has no
// python3-torch to script one).
#include <gtest/gtest.h>
#include <torch/script.h>

#include <fstream>

#include "core/learn/torchscript_policy.hpp"

namespace seedumi {
namespace {

const std::filesystem::path kDir =
    std::filesystem::path(SEEDUMI_BINARY_DIR) / "test-tmp" / "torchscript_policy";

// forward(image, state) -> [1, 2, 26]: row 0 = [state_n (20), mean(image) x 6], row 1 = 2 x row 0.
std::filesystem::path write_module() {
  std::filesystem::create_directories(kDir);
  torch::jit::Module m("TinyPolicy");
  m.define(R"(
def forward(self, image, state):
    b = state.size(0)
    brightness = image.mean(dim=[1, 2, 3]).unsqueeze(1)
    row = torch.cat([state, brightness.expand(b, 6)], dim=1)
    return torch.stack([row, row * 2.0], dim=1)
)");
  const auto file = kDir / "tiny_act.pt";
  m.save(file.string());
  return file;
}

PolicyNormalization stats() {
  PolicyNormalization n;
  for (int i = 0; i < 20; ++i) {
    n.state.mean.push_back(0.1 * i);
    n.state.std.push_back(0.5);
  }
  for (int i = 0; i < 26; ++i) {
    n.action.mean.push_back(1.0);
    n.action.std.push_back(i < 20 ? 2.0 : 0.0);  // a constant action dim: std 0
  }
  return n;
}

TEST(TorchScriptPolicy, NormalisesTheStateAndUnnormalisesTheChunk) {
  TorchScriptPolicy policy(write_module(), stats());
  EXPECT_EQ(policy.metadata().kind, "torchscript");
  EXPECT_EQ(policy.metadata().checkpoint_hash.size(), 64u);
  PolicyObservation obs;
  obs.sample.image_width = 4;
  obs.sample.image_height = 3;
  obs.sample.image_rgb.assign(4 * 3 * 3, 51);  // 51 / 255 = 0.2
  for (std::size_t i = 0; i < 20; ++i)
    obs.sample.encoders_rad[i] = 0.1 * static_cast<double>(i) + 0.25;
  const PolicyReply r = policy.infer(obs);
  ASSERT_EQ(r.chunk.horizon, 2u);
  ASSERT_EQ(r.chunk.width, 26u);
  // state_n = (0.1 i + 0.25 - 0.1 i) / 0.5 = 0.5; action = 0.5 * 2 + 1 = 2 (row 0), 3 (row 1)
  EXPECT_NEAR(r.chunk.row(0)[3], 2.0, 1e-6);
  EXPECT_NEAR(r.chunk.row(1)[19], 3.0, 1e-6);
  // brightness 0.2 through std 0 (+1e-8) and mean 1: 1.0
  EXPECT_NEAR(r.chunk.row(0)[22], 1.0, 1e-6);
  obs.sample.encoders_rad[0] = 0.25 + 1.0;  // state_n[0] = 2.5 -> 6 and 11
  const PolicyReply r2 = policy.infer(obs);
  EXPECT_NEAR(r2.chunk.row(0)[0], 6.0, 1e-5);
  EXPECT_NEAR(r2.chunk.row(1)[0], 11.0, 1e-5);
}

TEST(TorchScriptPolicy, ReadsLeRobotStatsAndRefusesMismatches) {
  std::filesystem::create_directories(kDir);
  const auto file = kDir / "stats.json";
  {
    std::ofstream out(file);
    out << R"({"observation.state": {"mean": [0, 1], "std": [1, 2]},
              "action": {"mean": [[3]], "std": [[4]]},
              "observation.images.wrist": {"mean": [[[0.5]]], "std": [[[0.2]]]}})";
  }
  const PolicyNormalization n = read_lerobot_stats(file);
  EXPECT_EQ(n.state.std, (std::vector<double>{1, 2}));
  EXPECT_EQ(n.action.mean, (std::vector<double>{3}));
  {
    std::ofstream out(file);
    out << R"({"observation.state": {"mean": [0, 1], "std": [1]}, "action": {"mean": [1], "std": [1]}})";
  }
  EXPECT_THROW(read_lerobot_stats(file), FormatError);
  EXPECT_THROW(read_lerobot_stats(kDir / "none.json"), IoError);

  TorchScriptPolicy policy(write_module(), n);  // 2-wide state: the observation has 20
  PolicyObservation obs;
  obs.sample.image_width = obs.sample.image_height = 1;
  obs.sample.image_rgb.assign(3, 0);
  EXPECT_THROW(policy.infer(obs), PolicyError);
  EXPECT_THROW(TorchScriptPolicy(file, n), FormatError);  // a JSON file is not a module
}

}  // namespace
}  // namespace seedumi
