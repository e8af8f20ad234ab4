#include "core/learn/torchscript_policy.hpp"

#include <torch/script.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/storage/sha256.hpp"

namespace seedumi {
namespace {

// LeRobot's normalize.py adds this to std so a constant feature does not divide by zero.
constexpr double kStdEps = 1e-8;

std::vector<double> flat_list(const nlohmann::json& j, const std::string& what) {
  std::vector<double> out;
  if (!j.is_array()) throw FormatError(what + " is not a list");
  for (const auto& v : j) {
    if (v.is_array()) {
      const auto inner = flat_list(v, what);
      out.insert(out.end(), inner.begin(), inner.end());
    } else if (v.is_number()) {
      out.push_back(v.get<double>());
    } else {
      throw FormatError(what + " holds " + v.dump() + ", not a number");
    }
  }
  return out;
}

MeanStd mean_std(const nlohmann::json& stats, const std::string& key, const std::string& file) {
  if (!stats.contains(key)) throw FormatError(file + ": no \"" + key + "\" statistics");
  MeanStd m;
  for (const char* part : {"mean", "std"}) {
    if (!stats[key].contains(part)) throw FormatError(file + ": \"" + key + "\" has no " + part);
    (std::string(part) == "mean" ? m.mean : m.std) =
        flat_list(stats[key][part], file + ": " + key + "." + part);
  }
  if (m.mean.size() != m.std.size() || m.mean.empty())
    throw FormatError(file + ": \"" + key + "\" mean has " + std::to_string(m.mean.size()) +
                      " values and std " + std::to_string(m.std.size()));
  return m;
}

}  // namespace

PolicyNormalization read_lerobot_stats(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw IoError(file.string() + ": cannot open the dataset statistics");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(file.string() + ": not JSON (" + e.what() + ")");
  }
  return {mean_std(j, "observation.state", file.string()), mean_std(j, "action", file.string())};
}

struct TorchScriptPolicy::Impl {
  torch::jit::script::Module module;
  PolicyNormalization norm;
};

TorchScriptPolicy::TorchScriptPolicy(const std::filesystem::path& file, PolicyNormalization norm)
    : impl_(std::make_unique<Impl>()) {
  if (!std::filesystem::exists(file)) throw IoError(file.string() + ": no TorchScript file");
  try {
    impl_->module = torch::jit::load(file.string(), torch::kCPU);
  } catch (const c10::Error& e) {
    throw FormatError(file.string() + ": not a TorchScript module torch can load (" +
                      e.what_without_backtrace() + ")");
  }
  impl_->module.eval();
  impl_->norm = std::move(norm);
  metadata_.kind = "torchscript";
  metadata_.policy_id = file.string();
  metadata_.checkpoint_hash = sha256_of_file(file);
  metadata_.backbone = file.stem().string();
  metadata_.action_width = impl_->norm.action.mean.size();
  metadata_.raw_json = nlohmann::json{{"file", file.string()},
                                      {"sha256", metadata_.checkpoint_hash},
                                      {"state_width", impl_->norm.state.mean.size()},
                                      {"action_width", metadata_.action_width}}
                           .dump();
}

TorchScriptPolicy::~TorchScriptPolicy() = default;

PolicyReply TorchScriptPolicy::infer(const PolicyObservation& obs) {
  const ObservationSample& s = obs.sample;
  const PolicyNormalization& n = impl_->norm;
  const std::vector<double> state = s.state();
  if (state.size() != n.state.mean.size())
    throw PolicyError(PolicyFailure::BadObservation,
                      "TorchScript policy: the state has " + std::to_string(state.size()) +
                          " values, the dataset statistics " + std::to_string(n.state.mean.size()));
  const std::size_t px = static_cast<std::size_t>(s.image_width) * s.image_height;
  if (s.image_rgb.size() != px * 3)
    throw PolicyError(PolicyFailure::BadObservation, "TorchScript policy: the image is not " +
                                                         std::to_string(s.image_width) + "x" +
                                                         std::to_string(s.image_height) + " RGB");
  torch::NoGradGuard no_grad;
  const auto begin = std::chrono::steady_clock::now();
  // HWC uint8 -> 1 x 3 x H x W float in [0, 1].
  torch::Tensor image = torch::from_blob(const_cast<std::uint8_t*>(s.image_rgb.data()),
                                         {s.image_height, s.image_width, 3}, torch::kUInt8)
                            .permute({2, 0, 1})
                            .to(torch::kFloat32)
                            .div(255.0)
                            .unsqueeze(0)
                            .contiguous();
  torch::Tensor st = torch::empty({1, static_cast<std::int64_t>(state.size())}, torch::kFloat32);
  for (std::size_t i = 0; i < state.size(); ++i)
    st[0][static_cast<std::int64_t>(i)] =
        static_cast<float>((state[i] - n.state.mean[i]) / (n.state.std[i] + kStdEps));
  torch::Tensor out;
  try {
    out = impl_->module.forward({image, st}).toTensor().to(torch::kFloat64).contiguous();
  } catch (const std::exception& e) {
    throw PolicyError(PolicyFailure::Protocol,
                      std::string("TorchScript policy forward: ") + e.what());
  }
  if (out.dim() == 3 && out.size(0) == 1) out = out.squeeze(0);
  const std::size_t a = n.action.mean.size();
  if (out.dim() != 2 || static_cast<std::size_t>(out.size(1)) != a || out.size(0) < 1)
    throw PolicyError(PolicyFailure::Protocol, "TorchScript policy: forward returned shape " +
                                                   c10::str(out.sizes()) + ", expected [1, T, " +
                                                   std::to_string(a) + "]");
  PolicyReply r;
  r.chunk.horizon = static_cast<std::size_t>(out.size(0));
  r.chunk.width = a;
  r.chunk.values.resize(r.chunk.horizon * a);
  const double* p = out.data_ptr<double>();
  for (std::size_t i = 0; i < r.chunk.values.size(); ++i) {
    const std::size_t j = i % a;
    r.chunk.values[i] = p[i] * (n.action.std[j] + kStdEps) + n.action.mean[j];
  }
  r.infer_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
  return r;
}

}  // namespace seedumi
