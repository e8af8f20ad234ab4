#pragma once
// Builds the drivers a RigConfig names. The factory is an ordinary object
// the application creates and fills: each driver family registers its
// descriptor (name, the roles it can play, its parameters, a builder), so
// there is no global registry and a test can build a factory of its own.
//
//   RigFactory factory;
//   register_builtin_drivers(factory);   // replay, uvc, realman, wuji (when built)
//   register_sim_drivers(factory);       // "sim": drivers/sim
//   register_serial_drivers(factory);    // "serial": drivers/serial
//   Rig rig = factory.build(load_rig_config(path), hub);
//
// Roles that name the same device (the simulator playing every role, one
// episode replaying three streams) share one object through SharedDevices.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "drivers/interfaces/device.hpp"
#include "drivers/rig/rig_config.hpp"

namespace seedumi {

enum class ParamType : std::uint8_t { String = 0, Number, Integer, Boolean, NumberArray, Object };
enum class Requirement : std::uint8_t { Optional = 0, Required };
std::string_view param_type_name(ParamType type);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::String;
  Requirement requirement = Requirement::Optional;
  std::string help;                  // one line, for docs and error messages
  std::vector<std::string> choices;  // String: the allowed values (empty: any)
  std::optional<double> min;         // Number / Integer: inclusive bounds
  std::optional<double> max;
};

// Objects several roles share, made once per build under a key of the
// builder's choosing (prefix it with the driver name).
class SharedDevices {
 public:
  template <typename T, typename Make>
  std::shared_ptr<T> get_or_make(const std::string& key, Make&& make) {
    auto& slot = objects_[key];
    if (!slot) slot = std::shared_ptr<T>(make());
    return std::static_pointer_cast<T>(slot);
  }

 private:
  std::map<std::string, std::shared_ptr<void>> objects_;
};

struct RigBuildOptions {
  // Relative paths in parameters (episode folders, calibration files) resolve
  // against this folder; empty: the config file's folder.
  std::filesystem::path base_dir;
};

struct DriverBuildContext {
  RigRole role;
  const DriverParams& params;  // already validated against the descriptor
  SampleSink& sink;
  SharedDevices& shared;
  std::filesystem::path base_dir;
  std::filesystem::path resolve(const std::filesystem::path& path) const {
    return path.is_absolute() ? path : base_dir / path;
  }
};

// Returns the device for ctx.role: an EncoderSource of the right side for the
// encoder roles, RobotHand, RobotArm, PoseSource or Camera for the others.
using DriverBuilder = std::function<std::shared_ptr<Device>(const DriverBuildContext&)>;

struct DriverDescriptor {
  std::string name;         // what "driver" says in the config
  std::string description;  // one line
  std::vector<RigRole> roles;
  std::vector<ParamSpec> params;
  DriverBuilder build;
  // Set when this build knows the driver but cannot offer it (a vendor SDK
  // missing at configure time): configs naming it fail with this reason.
  std::string unavailable_reason;
};

enum class UnavailableDrivers : std::uint8_t { Reject = 0, Accept };

struct RigMember {
  RigRole role;
  std::string driver;
  std::shared_ptr<Device> device;
};

struct RoleStatus {
  RigRole role;
  std::string driver;
  std::string device_name;
  DeviceStatus status;
};

// The built drivers. Starting and stopping go through every role; a device
// shared by several roles sees repeated calls, which Device makes idempotent.
class Rig {
 public:
  Rig() = default;
  ~Rig();
  Rig(Rig&&) noexcept = default;
  Rig& operator=(Rig&&) noexcept;
  Rig(const Rig&) = delete;
  Rig& operator=(const Rig&) = delete;

  const std::string& name() const { return name_; }
  const std::vector<RigMember>& members() const { return members_; }
  std::shared_ptr<Device> device(RigRole role) const;  // null when the role is absent
  std::shared_ptr<EncoderSource> encoders(EncoderSide side) const;
  std::shared_ptr<RobotHand> hand() const;
  std::shared_ptr<RobotArm> arm() const;
  std::shared_ptr<PoseSource> wrist_pose() const;
  std::shared_ptr<Camera> camera() const;

  void start();
  void stop();  // in reverse order; also done by the destructor
  std::vector<RoleStatus> statuses() const;

 private:
  friend class RigFactory;
  std::string name_;
  std::vector<RigMember> members_;
};

class RigFactory {
 public:
  // ConfigError when the name is taken or the descriptor is incomplete.
  void add(DriverDescriptor descriptor);
  // A driver this build cannot offer, and why (e.g. "built without the wujihandcpp SDK").
  void add_unavailable(std::string name, std::vector<RigRole> roles, std::string reason);
  const DriverDescriptor* find(std::string_view name) const;
  std::vector<std::string> driver_names() const;  // sorted, available ones only

  // Checks every role's driver and parameters; throws the first problem as a
  // ConfigError naming the file, the role and the field. Accept checks the
  // parameters of drivers this build lacks too (a config meant for another
  // machine) instead of refusing them.
  void validate(const RigConfig& config,
                UnavailableDrivers unavailable = UnavailableDrivers::Reject) const;
  // validate(), then builds every role. A builder's own ConfigError or
  // IoError passes through; nothing is started.
  Rig build(const RigConfig& config, SampleSink& sink, const RigBuildOptions& options = {}) const;

 private:
  std::map<std::string, DriverDescriptor, std::less<>> drivers_;
};

}  // namespace seedumi
