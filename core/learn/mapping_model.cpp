// Artifact folder (TorchScript model.pt + metadata.json) and allocation-free inference.
#include "core/learn/mapping_model.hpp"

#include <torch/script.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/errors.hpp"
#include "core/learn/torch_mlp.hpp"

namespace seedumi::learn {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string now_utc_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// forward() of the exported module; the same ops as detail::forward_raw.
std::string torchscript_source(std::size_t layer_count, const MlpShape& shape) {
  const bool local = shape.layout == MlpLayout::JointLocal;
  std::ostringstream s;
  s << "def forward(self, x):\n"
    << "    h = (x - self.in_mean) / self.in_std\n";
  if (local) {
    // [B, F*G] -> [B, G, F+G+C]: each joint's own features, its one-hot id (joint_id = eye(G)),
    // then the first C inputs, the pose context (absent when C = 0).
    const long g = static_cast<long>(shape.groups);
    const long c = static_cast<long>(shape.context_width);
    s << "    b = h.size(0)\n";
    if (c > 0)
      s << "    c = h[:, 0:" << c << "].unsqueeze(1).expand([b, " << g << ", " << c << "])\n";
    s << "    h = h.reshape([b, h.size(1) // " << g << ", " << g << "]).transpose(1, 2)\n";
    if (c > 0)
      s << "    h = torch.cat([h, self.joint_id.expand([b, " << g << ", " << g << "]), c], 2)\n";
    else
      s << "    h = torch.cat([h, self.joint_id.expand([b, " << g << ", " << g << "])], 2)\n";
  }
  for (std::size_t i = 0; i < layer_count; ++i) {
    s << "    h = torch.linear(h, self.w" << i << ", self.b" << i << ")\n";
    if (i + 1 < layer_count) s << "    h = torch.relu(h)\n";
  }
  if (local) s << "    h = h.reshape([b, -1])\n";
  s << "    return h * self.out_std + self.out_mean\n";
  return s.str();
}

const char* layout_name(MlpLayout layout) {
  return layout == MlpLayout::JointLocal ? "joint_local" : "dense";
}

json metadata_to_json(const ArtifactMetadata& m) {
  json layout = json::array();
  for (const auto& seg : m.input_layout)
    layout.push_back({{"name", seg.name}, {"width", seg.width}});
  json metrics = json::object();
  for (const auto& [name, value] : m.metrics) metrics[name] = value;
  return {{"version", m.version},
          {"created_utc", m.created_utc},
          {"joint_order", m.joint_order},
          {"history_length_k", m.history_length_k},
          {"input_layout", layout},
          {"training_episodes", m.training_episodes},
          {"metrics", metrics},
          {"normalisation",
           {{"input_mean", m.normalisation.input_mean},
            {"input_std", m.normalisation.input_std},
            {"output_mean", m.normalisation.output_mean},
            {"output_std", m.normalisation.output_std}}},
          {"architecture",
           {{"layout", layout_name(m.shape.layout)},
            {"groups", m.shape.groups},
            {"context_width", m.shape.context_width}}}};
}

ArtifactMetadata metadata_from_json(const json& j, const fs::path& file) {
  ArtifactMetadata m;
  m.version = j.at("version").get<int>();
  m.created_utc = j.at("created_utc").get<std::string>();
  m.joint_order = j.at("joint_order").get<std::vector<std::string>>();
  m.history_length_k = j.at("history_length_k").get<std::size_t>();
  for (const auto& seg : j.at("input_layout"))
    m.input_layout.push_back(
        {seg.at("name").get<std::string>(), seg.at("width").get<std::size_t>()});
  m.training_episodes = j.at("training_episodes").get<std::vector<std::string>>();
  for (const auto& [name, value] : j.at("metrics").items())
    m.metrics.emplace_back(name, value.get<double>());
  const json& n = j.at("normalisation");
  m.normalisation.input_mean = n.at("input_mean").get<std::vector<float>>();
  m.normalisation.input_std = n.at("input_std").get<std::vector<float>>();
  m.normalisation.output_mean = n.at("output_mean").get<std::vector<float>>();
  m.normalisation.output_std = n.at("output_std").get<std::vector<float>>();
  if (j.contains("architecture")) {  // absent in version 1: dense
    const json& a = j.at("architecture");
    const auto layout = a.at("layout").get<std::string>();
    if (layout == "joint_local") {
      m.shape.layout = MlpLayout::JointLocal;
    } else if (layout != "dense") {
      throw FormatError("mapping model: " + file.string() + " names an unknown network layout '" +
                        layout + "' (this build knows dense and joint_local); re-export the model");
    }
    m.shape.groups = a.at("groups").get<std::size_t>();
    m.shape.context_width = a.value("context_width", std::size_t{0});  // absent before version 3
  }
  return m;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

}  // namespace

std::vector<InputSegment> standard_input_layout(std::size_t joint_count, std::size_t k,
                                                HistoryMemory memory) {
  std::vector<InputSegment> layout{{"encoders", joint_count},
                                   {"encoder_history", joint_count * k},
                                   {"encoder_velocity", joint_count},
                                   {"direction_closing", joint_count}};
  if (memory == HistoryMemory::ContactOnset)
    for (const char* name : kContactOnsetSegments) layout.push_back({name, joint_count});
  return layout;
}

HistoryMemory history_memory_of_layout(const std::vector<InputSegment>& layout,
                                       std::size_t joint_count, std::size_t k,
                                       const std::string& where) {
  auto text = [](const std::vector<InputSegment>& l) {
    std::string s;
    for (const auto& seg : l)
      s += (s.empty() ? "" : "|") + seg.name + ":" + std::to_string(seg.width);
    return s;
  };
  std::string known;
  for (const HistoryMemory m : {HistoryMemory::Off, HistoryMemory::ContactOnset}) {
    const std::vector<InputSegment> want = standard_input_layout(joint_count, k, m);
    bool same = want.size() == layout.size();
    for (std::size_t i = 0; same && i < want.size(); ++i)
      same = want[i].name == layout[i].name && want[i].width == layout[i].width;
    if (same) return m;
    known += "\n  " + history_memory_name(m) + ": " + text(want);
  }
  throw ConfigError("mapping model: " + where + " has the input layout " + text(layout) +
                    ", which is no history feature set this build knows for " +
                    std::to_string(joint_count) + " joints and K=" + std::to_string(k) + ":" +
                    known + "\nretrain the mapping with this build or use the build that made it");
}

void save_artifact(const MlpRegressor& model, ArtifactMetadata metadata, const fs::path& folder) {
  if (metadata.joint_order.size() != model.output_size())
    throw ConfigError("save_artifact " + folder.string() + ": joint_order has " +
                      std::to_string(metadata.joint_order.size()) + " names, the model outputs " +
                      std::to_string(model.output_size()));
  std::size_t width = 0;
  for (const auto& seg : metadata.input_layout) width += seg.width;
  if (width != model.input_size())
    throw ConfigError("save_artifact " + folder.string() + ": input_layout widths sum to " +
                      std::to_string(width) + ", the model takes " +
                      std::to_string(model.input_size()) + " inputs");
  metadata.version = kArtifactVersion;
  if (metadata.created_utc.empty()) metadata.created_utc = now_utc_iso8601();
  metadata.normalisation = model.normalisation();
  metadata.shape = model.shape();

  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec)
    throw IoError("save_artifact: cannot create folder " + folder.string() + ": " + ec.message());

  const detail::TorchMlp m = detail::to_torch(model);
  torch::jit::Module module("SeedumiMappingMlp");
  module.register_buffer("in_mean", m.in_mean);
  module.register_buffer("in_std", m.in_std);
  module.register_buffer("out_mean", m.out_mean);
  module.register_buffer("out_std", m.out_std);
  for (std::size_t i = 0; i < m.weights.size(); ++i) {
    module.register_buffer("w" + std::to_string(i), m.weights[i]);
    module.register_buffer("b" + std::to_string(i), m.biases[i]);
  }
  if (m.shape.layout == MlpLayout::JointLocal)
    module.register_buffer("joint_id", torch::eye(static_cast<long>(m.shape.groups)));
  module.register_attribute("layer_count", c10::IntType::get(),
                            static_cast<int64_t>(m.weights.size()));
  module.register_attribute(
      "joint_local_groups", c10::IntType::get(),
      m.shape.layout == MlpLayout::JointLocal ? static_cast<int64_t>(m.shape.groups) : int64_t{0});
  module.define(torchscript_source(m.weights.size(), m.shape));

  // Write to temporaries and rename, so a crash never leaves a half-written artifact.
  const fs::path model_path = folder / kModelFileName;
  const fs::path meta_path = folder / kMetadataFileName;
  const fs::path model_tmp = folder / (std::string(kModelFileName) + ".tmp");
  const fs::path meta_tmp = folder / (std::string(kMetadataFileName) + ".tmp");
  try {
    module.save(model_tmp.string());
  } catch (const c10::Error& e) {
    throw IoError("save_artifact: cannot write " + model_tmp.string() + ": " +
                  e.what_without_backtrace());
  }
  {
    std::ofstream out(meta_tmp);
    out << metadata_to_json(metadata).dump(2) << '\n';
    if (!out) throw IoError("save_artifact: cannot write " + meta_tmp.string());
  }
  fs::rename(model_tmp, model_path, ec);
  if (!ec) fs::rename(meta_tmp, meta_path, ec);
  if (ec)
    throw IoError("save_artifact: cannot move files into " + folder.string() + ": " + ec.message());
}

struct MappingModel::Impl {
  ArtifactMetadata metadata;
  torch::jit::Module module;
  // Real-time state: everything infer() touches is allocated here, once.
  std::vector<float> in_mean, in_std, out_mean, out_std;
  long groups = 1;                         // joint-local: joints evaluated as one batch
  long context = 0;                        // joint-local: pose context columns per row
  torch::Tensor input;                     // [groups, first layer inputs], normalised
  std::vector<torch::Tensor> weights_t;    // [in, out], contiguous (for addmm_)
  std::vector<torch::Tensor> biases;       // [1, out]
  std::vector<torch::Tensor> activations;  // [1, out] per layer
};

MappingModel::MappingModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MappingModel::MappingModel(MappingModel&&) noexcept = default;
MappingModel& MappingModel::operator=(MappingModel&&) noexcept = default;
MappingModel::~MappingModel() = default;

MappingModel MappingModel::load(const fs::path& folder, const ArtifactExpectation& expected) {
  const fs::path model_path = folder / kModelFileName;
  const fs::path meta_path = folder / kMetadataFileName;
  for (const fs::path& p : {model_path, meta_path})
    if (!fs::is_regular_file(p))
      throw IoError("mapping model: " + p.string() +
                    " is missing; point to a folder written by save_artifact (model.pt + "
                    "metadata.json)");

  detail::use_one_thread();  // a real-time caller must not fan out into BLAS threads
  auto impl = std::make_unique<Impl>();
  try {
    std::ifstream in(meta_path);
    impl->metadata = metadata_from_json(json::parse(in), meta_path);
  } catch (const json::exception& e) {
    throw FormatError("mapping model: " + meta_path.string() + " is not valid metadata (" +
                      e.what() + "); re-export the model");
  }
  const ArtifactMetadata& meta = impl->metadata;
  if (meta.version < 1 || meta.version > kArtifactVersion)
    throw FormatError("mapping model: " + meta_path.string() + " has version " +
                      std::to_string(meta.version) + ", this build reads version " +
                      std::to_string(kArtifactVersion) + "; re-export the model");
  if (meta.joint_order != expected.joint_order)
    throw ConfigError("mapping model: " + meta_path.string() + " was trained for joint order [" +
                      join(meta.joint_order) + "] but the rig uses [" + join(expected.joint_order) +
                      "]; retrain the mapping for this hand or load the matching model");
  if (meta.history_length_k != expected.history_length_k)
    throw ConfigError("mapping model: " + meta_path.string() +
                      " uses history length K=" + std::to_string(meta.history_length_k) +
                      " but the caller builds K=" + std::to_string(expected.history_length_k) +
                      " features; set K to match or retrain");

  try {
    impl->module = torch::jit::load(model_path.string());
    impl->module.eval();
    const auto layer_count = impl->module.attr("layer_count").toInt();
    const bool local = meta.shape.layout == MlpLayout::JointLocal;
    if (local != (impl->module.hasattr("joint_local_groups") &&
                  impl->module.attr("joint_local_groups").toInt() ==
                      static_cast<int64_t>(meta.shape.groups)))
      throw FormatError("mapping model: " + model_path.string() + " and " + meta_path.string() +
                        " disagree on the network layout; re-export the model");
    impl->groups = local ? static_cast<long>(meta.shape.groups) : 1;
    torch::NoGradGuard no_grad;
    auto buffer = [&](const std::string& name) {
      return impl->module.attr(name).toTensor().to(torch::kFloat32).contiguous();
    };
    impl->in_mean = detail::to_vector(buffer("in_mean"));
    impl->in_std = detail::to_vector(buffer("in_std"));
    impl->out_mean = detail::to_vector(buffer("out_mean"));
    impl->out_std = detail::to_vector(buffer("out_std"));
    const long n_in = static_cast<long>(impl->in_mean.size());
    if (local && (impl->groups <= 0 || n_in % impl->groups != 0))
      throw FormatError("mapping model: " + meta_path.string() + " has " + std::to_string(n_in) +
                        " inputs, not a multiple of its " + std::to_string(impl->groups) +
                        " joints; re-export the model");
    const long context = local ? static_cast<long>(meta.shape.context_width) : 0;
    if (context > n_in)
      throw FormatError("mapping model: " + meta_path.string() + " has a pose context of " +
                        std::to_string(context) + " columns but only " + std::to_string(n_in) +
                        " inputs; re-export the model");
    impl->context = context;
    long prev = local ? n_in / impl->groups + impl->groups + context : n_in;
    const long first_in = prev;
    for (int64_t i = 0; i < layer_count; ++i) {
      const torch::Tensor w = buffer("w" + std::to_string(i));
      const torch::Tensor b = buffer("b" + std::to_string(i));
      if (w.dim() != 2 || w.size(1) != prev || b.dim() != 1 || b.size(0) != w.size(0))
        throw FormatError("mapping model: " + model_path.string() + " layer " + std::to_string(i) +
                          " has inconsistent shapes; re-export the model");
      impl->weights_t.push_back(w.t().contiguous());
      impl->biases.push_back(b.reshape({1, b.size(0)}).clone());
      impl->activations.push_back(torch::zeros({impl->groups, w.size(0)}));
      prev = w.size(0);
    }
    impl->input = torch::zeros({impl->groups, first_in});
    // The one-hot joint ids never change: set once, infer() fills only the features.
    if (local)
      impl->input.slice(1, first_in - impl->groups - context, first_in - context)
          .copy_(torch::eye(impl->groups));
  } catch (const c10::Error& e) {
    throw FormatError("mapping model: " + model_path.string() +
                      " is not a readable SEED-UMI TorchScript model (" +
                      e.what_without_backtrace() + "); re-export it");
  }
  std::size_t width = 0;
  for (const auto& seg : meta.input_layout) width += seg.width;
  if (impl->weights_t.empty() || impl->out_mean.size() != meta.joint_order.size() ||
      impl->in_std.size() != impl->in_mean.size() ||
      impl->out_std.size() != impl->out_mean.size() ||
      static_cast<long>(impl->out_mean.size()) != impl->activations.back().size(1) * impl->groups ||
      width != impl->in_mean.size())
    throw FormatError("mapping model: " + model_path.string() + " does not match " +
                      meta_path.string() + " (input or output sizes differ); re-export the model");
  return MappingModel(std::move(impl));
}

InferStatus MappingModel::infer(const float* x, float* y) noexcept {
  Impl& s = *impl_;
  const std::size_t n = s.in_mean.size();
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return InferStatus::NonFiniteInput;
  try {
    torch::NoGradGuard no_grad;
    float* in = s.input.data_ptr<float>();
    if (s.groups == 1) {
      for (std::size_t i = 0; i < n; ++i) in[i] = (x[i] - s.in_mean[i]) / s.in_std[i];
    } else {
      // Feature-major input (feature f of joint j at f*G + j) -> row j, column f.
      const auto g = static_cast<std::size_t>(s.groups);
      const std::size_t row_width = static_cast<std::size_t>(s.input.size(1));
      for (std::size_t i = 0; i < n; ++i)
        in[(i % g) * row_width + i / g] = (x[i] - s.in_mean[i]) / s.in_std[i];
      // The pose context, the first C normalised inputs, closes every joint's row.
      const auto c = static_cast<std::size_t>(s.context);
      for (std::size_t j = 0; j < g; ++j)
        for (std::size_t i = 0; i < c; ++i)
          in[j * row_width + row_width - c + i] = (x[i] - s.in_mean[i]) / s.in_std[i];
    }
    const torch::Tensor* prev = &s.input;
    const std::size_t last = s.weights_t.size() - 1;
    for (std::size_t i = 0; i <= last; ++i) {
      // In-place ops on preallocated tensors: act = bias + prev @ W^T, then ReLU.
      s.activations[i].copy_(s.biases[i]);
      s.activations[i].addmm_(*prev, s.weights_t[i]);
      if (i < last) s.activations[i].relu_();
      prev = &s.activations[i];
    }
    const float* out = prev->data_ptr<float>();
    for (std::size_t j = 0; j < s.out_mean.size(); ++j)
      y[j] = out[j] * s.out_std[j] + s.out_mean[j];
  } catch (...) {
    return InferStatus::InternalError;
  }
  return InferStatus::Ok;
}

Matrix MappingModel::predict(const Matrix& x) const {
  if (x.cols != input_size() || x.data.size() != x.rows * x.cols)
    throw ConfigError("MappingModel::predict: input has " + std::to_string(x.cols) +
                      " columns, the model expects " + std::to_string(input_size()));
  if (x.rows == 0) return Matrix(0, output_size());
  torch::NoGradGuard no_grad;
  torch::jit::Module module = impl_->module;  // shallow handle; forward() is const-safe
  const torch::Tensor out = module.forward({detail::matrix_to_tensor(x)}).toTensor();
  return detail::tensor_to_matrix(out);
}

std::size_t MappingModel::input_size() const {
  return impl_->in_mean.size();
}
std::size_t MappingModel::output_size() const {
  return impl_->out_mean.size();
}
const ArtifactMetadata& MappingModel::metadata() const {
  return impl_->metadata;
}

}  // namespace seedumi::learn
