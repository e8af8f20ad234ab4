#include "core/export/robomimic_writer.hpp"

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "core/errors.hpp"
#include "core/export/hdf5_export_support.hpp"

namespace seedumi {

namespace {

std::size_t values_per_step(const RobomimicObsKey& key) {
  std::size_t count = 1;
  for (std::size_t d : key.shape) count *= d;
  return count;
}

void validate_layout(const RobomimicLayout& layout) {
  if (layout.action_width == 0) {
    throw ConfigError("robomimic export: action_width must be at least 1");
  }
  std::set<std::string> seen;
  for (const auto& key : layout.obs) {
    if (!h5x::valid_object_name(key.name)) {
      throw ConfigError("robomimic export: invalid obs key '" + key.name +
                        "' (empty, '.' or contains '/')");
    }
    if (!seen.insert(key.name).second) {
      throw ConfigError("robomimic export: duplicate obs key '" + key.name + "'");
    }
    if (values_per_step(key) == 0) {
      throw ConfigError("robomimic export: obs key '" + key.name + "' has an empty shape");
    }
  }
  nlohmann::json env_args = nlohmann::json::parse(layout.env_args_json, nullptr, false);
  if (env_args.is_discarded() || !env_args.is_object()) {
    throw ConfigError("robomimic export: env_args_json is not a JSON object");
  }
}

// One growing dataset per obs key, plus what it needs to write a row.
struct ObsColumn {
  h5x::GrowingDataset obs;
  h5x::GrowingDataset next_obs;
  hid_t memory_type = H5I_INVALID_HID;  // predefined, never closed
  std::size_t row_bytes = 0;
};

struct Demo {
  std::string name;
  std::size_t expected_steps = 0;
  h5::Id group;
  std::vector<ObsColumn> columns;
  h5x::GrowingDataset actions;
  h5x::GrowingDataset rewards;
  h5x::GrowingDataset dones;
  std::vector<std::vector<std::byte>> last_obs;  // the one step of lag next_obs needs
  std::size_t steps = 0;
};

}  // namespace

struct RobomimicWriter::Impl final : h5x::ExportFile {
  Impl() : ExportFile("robomimic writer") {}

  RobomimicLayout layout;
  h5::Id data_group;
  h5::Id mask_group;
  std::optional<Demo> demo;  // open demo
  std::vector<std::string> ended;
  std::set<std::string> masks;
  std::int64_t total = 0;

  hid_t float_file_type() const {
    return layout.float_type == RobomimicFloat::Float32 ? H5T_IEEE_F32LE : H5T_IEEE_F64LE;
  }
  std::size_t float_bytes() const { return layout.float_type == RobomimicFloat::Float32 ? 4 : 8; }

  void release_handles() noexcept override {
    demo.reset();  // its Ids close themselves
    mask_group.reset();
    data_group.reset();
  }

  void create() {
    fid = h5x::create_file(file);
    data_group = h5x::create_group(fid.get(), "data");
    h5x::write_vlen_string(data_group.get(), "env_args", layout.env_args_json);
  }

  h5x::GrowingDataset dataset(hid_t parent, const std::string& name, const std::string& path,
                              hid_t file_type, std::size_t element_bytes,
                              const std::vector<std::size_t>& shape) const {
    std::size_t row_bytes = element_bytes;
    for (std::size_t d : shape) row_bytes *= d;
    h5x::GrowingDataset::Spec spec;
    spec.path = path;
    spec.file_type = file_type;
    spec.row_dims.assign(shape.begin(), shape.end());
    spec.chunk.push_back(h5x::chunk_rows_for(row_bytes, demo->expected_steps));
    spec.chunk.insert(spec.chunk.end(), spec.row_dims.begin(), spec.row_dims.end());
    return h5x::GrowingDataset(parent, name, std::move(spec));
  }

  // Created at the first step, so a demo without steps leaves nothing behind.
  void create_demo_datasets() {
    Demo& d = *demo;
    const std::string base = "/data/" + d.name;
    d.group = h5x::create_group(data_group.get(), d.name);
    h5::Id obs_group = h5x::create_group(d.group.get(), "obs");
    h5::Id next_group;
    if (layout.write_next_obs) next_group = h5x::create_group(d.group.get(), "next_obs");
    for (const auto& key : layout.obs) {
      const bool is_float = key.element == RobomimicObsKey::Element::Float;
      const hid_t file_type = is_float ? float_file_type() : H5T_STD_U8LE;
      const std::size_t file_bytes = is_float ? float_bytes() : 1;
      ObsColumn column;
      column.memory_type = is_float ? H5T_NATIVE_DOUBLE : H5T_NATIVE_UINT8;
      column.row_bytes = values_per_step(key) * (is_float ? sizeof(double) : 1);
      column.obs = dataset(obs_group.get(), key.name, base + "/obs/" + key.name, file_type,
                           file_bytes, key.shape);
      if (layout.write_next_obs) {
        column.next_obs = dataset(next_group.get(), key.name, base + "/next_obs/" + key.name,
                                  file_type, file_bytes, key.shape);
      }
      d.columns.push_back(std::move(column));
    }
    d.actions = dataset(d.group.get(), "actions", base + "/actions", float_file_type(),
                        float_bytes(), {layout.action_width});
    d.rewards =
        dataset(d.group.get(), "rewards", base + "/rewards", float_file_type(), float_bytes(), {});
    d.dones = dataset(d.group.get(), "dones", base + "/dones", H5T_STD_U8LE, 1, {});
    d.last_obs.resize(layout.obs.size());
    h5::close_checked(obs_group, "close group '" + base + "/obs'");
    if (next_group.valid()) h5::close_checked(next_group, "close group '" + base + "/next_obs'");
  }

  void write_step(const RobomimicStep& step) {
    Demo& d = *demo;
    if (d.steps == 0) create_demo_datasets();
    for (std::size_t k = 0; k < d.columns.size(); ++k) {
      ObsColumn& column = d.columns[k];
      const void* values = std::visit(
          [](const auto& span) { return static_cast<const void*>(span.data()); }, step.obs[k]);
      column.obs.append_row(column.memory_type, values);
      // This step's obs is the previous step's next_obs.
      if (layout.write_next_obs && d.steps > 0) {
        column.next_obs.append_row(column.memory_type, values);
      }
      if (layout.write_next_obs) {
        auto& kept = d.last_obs[k];
        kept.resize(column.row_bytes);
        std::memcpy(kept.data(), values, column.row_bytes);
      }
    }
    d.actions.append_row(H5T_NATIVE_DOUBLE, step.action.data());
    d.rewards.append_row(H5T_NATIVE_DOUBLE, &step.reward);
    const std::uint8_t not_done = 0;
    d.dones.append_row(H5T_NATIVE_UINT8, &not_done);  // end_demo() marks the last step
    ++d.steps;
  }

  void finish_demo() {
    Demo& d = *demo;
    const std::string base = "/data/" + d.name;
    if (layout.write_next_obs) {
      for (std::size_t k = 0; k < d.columns.size(); ++k) {
        d.columns[k].next_obs.append_row(d.columns[k].memory_type, d.last_obs[k].data());
      }
    }
    const std::uint8_t done = 1;
    const hsize_t last = d.steps - 1;
    d.dones.write_block(H5T_NATIVE_UINT8, {last}, {1}, &done);
    h5::write_int64(d.group.get(), "num_samples", static_cast<std::int64_t>(d.steps));
    for (auto& column : d.columns) {
      column.obs.close("close dataset");
      if (layout.write_next_obs) column.next_obs.close("close dataset");
    }
    d.actions.close("close dataset");
    d.rewards.close("close dataset");
    d.dones.close("close dataset");
    h5::close_checked(d.group, "close group '" + base + "'");
  }
};

RobomimicWriter::RobomimicWriter(std::filesystem::path file, RobomimicLayout layout)
    : impl_(std::make_unique<Impl>()) {
  validate_layout(layout);
  impl_->layout = std::move(layout);
  impl_->create_guarded(std::move(file), [&] { impl_->create(); });
}

RobomimicWriter::~RobomimicWriter() {
  if (impl_) impl_->discard_unless_closed();
}

RobomimicWriter::RobomimicWriter(RobomimicWriter&&) noexcept = default;
RobomimicWriter& RobomimicWriter::operator=(RobomimicWriter&& other) noexcept {
  if (this != &other) {
    if (impl_) impl_->discard_unless_closed();
    impl_ = std::move(other.impl_);
  }
  return *this;
}

const std::filesystem::path& RobomimicWriter::file() const {
  return impl_->file;
}
const RobomimicLayout& RobomimicWriter::layout() const {
  return impl_->layout;
}
std::vector<std::string> RobomimicWriter::demos() const {
  return impl_->ended;
}
std::int64_t RobomimicWriter::total_samples() const {
  return impl_->total;
}
bool RobomimicWriter::is_closed() const {
  return impl_->closed;
}

std::string RobomimicWriter::begin_demo(std::size_t expected_steps) {
  impl_->require_usable();
  if (impl_->demo) {
    throw ConfigError(impl_->file_text + ": demo '" + impl_->demo->name + "' is still open");
  }
  impl_->demo.emplace();
  impl_->demo->name = "demo_" + std::to_string(impl_->ended.size());
  impl_->demo->expected_steps = expected_steps;
  return impl_->demo->name;
}

void RobomimicWriter::append_step(const RobomimicStep& step) {
  impl_->require_usable();
  if (!impl_->demo) throw ConfigError(impl_->file_text + ": append_step() without begin_demo()");
  const RobomimicLayout& layout = impl_->layout;
  const std::string where = impl_->file_text + ": " + impl_->demo->name + " step " +
                            std::to_string(impl_->demo->steps) + ": ";
  if (step.obs.size() != layout.obs.size()) {
    throw ConfigError(where + std::to_string(step.obs.size()) + " obs values for " +
                      std::to_string(layout.obs.size()) + " obs keys");
  }
  for (std::size_t k = 0; k < layout.obs.size(); ++k) {
    const auto& key = layout.obs[k];
    const bool is_float = key.element == RobomimicObsKey::Element::Float;
    const std::size_t got = std::visit([](const auto& span) { return span.size(); }, step.obs[k]);
    if (is_float != std::holds_alternative<std::span<const double>>(step.obs[k])) {
      throw ConfigError(where + "obs key '" + key.name + "' takes " +
                        (is_float ? "doubles" : "bytes"));
    }
    if (got != values_per_step(key)) {
      throw ConfigError(where + "obs key '" + key.name + "' has " + std::to_string(got) +
                        " values, its shape needs " + std::to_string(values_per_step(key)));
    }
  }
  if (step.action.size() != layout.action_width) {
    throw ConfigError(where + "action has " + std::to_string(step.action.size()) +
                      " values, the layout says " + std::to_string(layout.action_width));
  }
  impl_->guarded([&] { impl_->write_step(step); });
}

void RobomimicWriter::end_demo() {
  impl_->require_usable();
  if (!impl_->demo) throw ConfigError(impl_->file_text + ": end_demo() without begin_demo()");
  if (impl_->demo->steps == 0) {
    const std::string name = impl_->demo->name;
    impl_->demo.reset();
    throw ConfigError(impl_->file_text + ": " + name + " has no steps (robomimic needs one)");
  }
  impl_->guarded([&] { impl_->finish_demo(); });
  impl_->total += static_cast<std::int64_t>(impl_->demo->steps);
  impl_->ended.push_back(impl_->demo->name);
  impl_->demo.reset();
}

void RobomimicWriter::add_mask(const std::string& split, const std::vector<std::string>& names) {
  impl_->require_usable();
  if (!h5x::valid_object_name(split)) {
    throw ConfigError(impl_->file_text + ": invalid mask name '" + split + "'");
  }
  if (impl_->masks.count(split) != 0) {
    throw ConfigError(impl_->file_text + ": mask '" + split + "' was already written");
  }
  const std::set<std::string> ended(impl_->ended.begin(), impl_->ended.end());
  for (const auto& name : names) {
    if (ended.count(name) == 0) {
      throw ConfigError(impl_->file_text + ": mask '" + split + "' names '" + name +
                        "', which is not an ended demo");
    }
  }
  impl_->guarded([&] {
    if (!impl_->mask_group.valid()) impl_->mask_group = h5x::create_group(impl_->fid.get(), "mask");
    h5x::write_byte_strings(impl_->mask_group.get(), split, names);
  });
  impl_->masks.insert(split);
}

void RobomimicWriter::close() {
  impl_->require_usable();
  if (impl_->demo) {
    throw ConfigError(impl_->file_text + ": demo '" + impl_->demo->name + "' is still open");
  }
  impl_->guarded([&] {
    h5::write_int64(impl_->data_group.get(), "total", impl_->total);
    if (impl_->mask_group.valid()) h5::close_checked(impl_->mask_group, "close group '/mask'");
    h5::close_checked(impl_->data_group, "close group '/data'");
    h5::close_checked(impl_->fid, "close the file");
  });
  impl_->closed = true;
}

}  // namespace seedumi
