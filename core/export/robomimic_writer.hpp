#pragma once
// Writes demonstrations in the robomimic HDF5 layout (robomimic's
// SequenceDataset reads it; DexCap exports this): one file, many demos.
//
//   /data                 attrs: total (int64, sum of num_samples), env_args (JSON str)
//   /data/demo_{i}        attrs: num_samples (int64)
//     obs/{key}           (N, ...) float or uint8
//     next_obs/{key}      (N, ...) next_obs[t] = obs[t+1]; the last step repeats obs[N-1]
//     actions             (N, A) float
//     rewards             (N,) float
//     dones               (N,) uint8, 1 at the last step only
//   /mask/{split}         (k,) fixed-length byte strings: demo names ("train", "valid")
//
// Streaming per demo: begin_demo(), append_step() per step, end_demo(). Every
// dataset grows one row per step; the writer keeps one step of observations
// (for next_obs), never the whole demo.
//
// Not thread-safe; different writers (files) may run on different threads.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace seedumi {

enum class RobomimicFloat : std::uint8_t { Float32 = 0, Float64 };

struct RobomimicObsKey {
  enum class Element : std::uint8_t { Float = 0, UInt8 };
  std::string name;  // "robot0_joint_pos", "agentview_image": the config's obs keys
  Element element = Element::Float;
  // Shape of one step: {20} for a joint vector, {H, W, 3} for an RGB image
  // (robomimic wants images channel last, uint8). Empty: one scalar per step.
  std::vector<std::size_t> shape;
};

// robomimic's get_env_metadata_from_dataset json.loads this and reads
// env_name, type (an EnvType: 1 robosuite, 2 gym, 3 iGibson) and env_kwargs;
// only rollouts in a simulator use them.
inline constexpr const char* kRobomimicDefaultEnvArgs =
    R"({"env_name": "seedumi_real", "type": 2, "env_kwargs": {}})";

struct RobomimicLayout {
  std::vector<RobomimicObsKey> obs;
  std::size_t action_width = 0;
  // Float storage of float obs, actions and rewards. robomimic's own datasets
  // are float64; its loader casts to float32 either way.
  RobomimicFloat float_type = RobomimicFloat::Float64;
  std::string env_args_json = kRobomimicDefaultEnvArgs;  // must parse as a JSON object
  // robomimic loads next_obs unless load_next_obs=False; without it, an image
  // key's storage halves.
  bool write_next_obs = true;
};

// Values of one observation key for one step: doubles for Float keys, bytes
// for UInt8 keys, the key's shape product of them.
using RobomimicObsValue = std::variant<std::span<const double>, std::span<const std::uint8_t>>;

// One step. Spans must stay valid for the duration of append_step().
struct RobomimicStep {
  std::vector<RobomimicObsValue> obs;  // one per layout obs key, in layout order
  std::span<const double> action;      // action_width values
  double reward = 0.0;
};

class RobomimicWriter {
 public:
  // Creates `file` (never overwrites: IoError if it exists) with /data and its
  // env_args. Throws ConfigError for an invalid layout, IoError for file failures.
  RobomimicWriter(std::filesystem::path file, RobomimicLayout layout);
  // Without a successful close() the file is deleted: /data's total would be missing.
  ~RobomimicWriter();
  RobomimicWriter(const RobomimicWriter&) = delete;
  RobomimicWriter& operator=(const RobomimicWriter&) = delete;
  RobomimicWriter(RobomimicWriter&&) noexcept;
  RobomimicWriter& operator=(RobomimicWriter&&) noexcept;

  const std::filesystem::path& file() const;
  const RobomimicLayout& layout() const;
  std::vector<std::string> demos() const;  // ended so far, in order
  std::int64_t total_samples() const;      // steps of the ended demos

  // Starts the next demo and returns its name, "demo_{i}" counting from 0.
  // `expected_steps` (0: unknown) only sizes chunks. ConfigError if a demo is open.
  std::string begin_demo(std::size_t expected_steps = 0);
  // ConfigError (nothing written) for a step that does not fit the layout or
  // with no demo open; IoError for a file failure, after which the writer
  // refuses further calls and the file is deleted.
  void append_step(const RobomimicStep& step);
  // Writes the last next_obs row, the final done and num_samples. ConfigError
  // for a demo without steps (robomimic asserts at least one); the demo is
  // then dropped and its name reused.
  void end_demo();

  // Writes /mask/{split} listing `demo_names`, which must be ended demos.
  // ConfigError for an unknown demo, a repeated split or a bad split name.
  void add_mask(const std::string& split, const std::vector<std::string>& demo_names);

  // Writes /data's total and closes the file. ConfigError if a demo is still
  // open. The writer accepts no further calls afterwards.
  void close();
  bool is_closed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace seedumi
