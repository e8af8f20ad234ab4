// Rig configuration: the example files parse and validate, malformed files
// fail with the exact message (file, role, field), and the factory builds
// drivers that share what they should and report absent devices in status.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/errors.hpp"
#include "core/recorder/recorder.hpp"
#include "drivers/replay/replay_devices.hpp"
#include "drivers/rig/builtin_drivers.hpp"
#include "drivers/rig/rig_config.hpp"
#include "drivers/rig/rig_factory.hpp"

using namespace seedumi;
namespace fs = std::filesystem;

namespace {

const fs::path kRigs = fs::path(SEEDUMI_SOURCE_DIR) / "resources" / "rigs";

class NullSink final : public SampleSink {
 public:
  void on_encoders(EncoderSide side, const EncoderSample&) override {
    (side == EncoderSide::Human ? human : robot).fetch_add(1);
  }
  void on_command(const JointCommandSample&) override {}
  void on_joint_state(const JointStateSample&) override {}
  void on_pose(const PoseSample&) override { poses.fetch_add(1); }
  void on_frame(const FrameSample&) override { frames.fetch_add(1); }
  void on_event(const EventSample&) override {}
  std::atomic<int> human{0}, robot{0}, poses{0}, frames{0};
};

// Stand-ins for drivers other folders register ("sim", "serial"): enough to
// validate the example configs and to exercise sharing between roles.
struct StandInCore {
  std::atomic<int> starts{0};
};
template <typename Interface>
class StandIn : public Interface {
 public:
  explicit StandIn(std::shared_ptr<StandInCore> core) : core_(std::move(core)) {}
  std::string name() const override { return "stand-in"; }
  void start() override { core_->starts.fetch_add(1); }
  void stop() override {}
  DeviceStatus status() const override { return {StatusLevel::Ok, "stand-in"}; }
  std::shared_ptr<StandInCore> core_;
};
class StandInEncoders final : public StandIn<EncoderSource> {
 public:
  StandInEncoders(std::shared_ptr<StandInCore> core, EncoderSide side)
      : StandIn(std::move(core)), side_(side) {}
  EncoderSide side() const override { return side_; }
  EncoderSide side_;
};
class StandInHand final : public StandIn<RobotHand> {
 public:
  using StandIn::StandIn;
  void enable() override {}
  void disable() override {}
  bool enabled() const override { return false; }
  void set_targets(const JointVector&) override {}
  std::optional<JointStateSample> latest_state() const override { return std::nullopt; }
  JointVector lower_limits_rad() const override { return {}; }
  JointVector upper_limits_rad() const override { return {}; }
  std::uint32_t fault_bits() const override { return 0; }
  double control_rate_hz() const override { return 1000; }
};
class StandInArm final : public StandIn<RobotArm> {
 public:
  using StandIn::StandIn;
  void set_pose_target(const PoseSample&) override {}
  std::optional<PoseSample> latest_pose() const override { return std::nullopt; }
};
class StandInPose final : public StandIn<PoseSource> {
 public:
  using StandIn::StandIn;
};
class StandInCamera final : public StandIn<Camera> {
 public:
  using StandIn::StandIn;
  CameraIntrinsics intrinsics() const override { return {}; }
};

std::shared_ptr<Device> build_stand_in(const DriverBuildContext& ctx) {
  auto core = ctx.shared.get_or_make<StandInCore>("stand-in", [] { return new StandInCore; });
  switch (ctx.role) {
    case RigRole::HumanEncoders:
      return std::make_shared<StandInEncoders>(core, EncoderSide::Human);
    case RigRole::RobotEncoders:
      return std::make_shared<StandInEncoders>(core, EncoderSide::Robot);
    case RigRole::RobotHand:
      return std::make_shared<StandInHand>(core);
    case RigRole::RobotArm:
      return std::make_shared<StandInArm>(core);
    case RigRole::WristPose:
      return std::make_shared<StandInPose>(core);
    case RigRole::Camera:
      return std::make_shared<StandInCamera>(core);
  }
  return nullptr;
}

RigFactory test_factory() {
  RigFactory f;
  register_builtin_drivers(f);
  DriverDescriptor sim;
  sim.name = "sim";
  sim.roles = {kRigRoles.begin(), kRigRoles.end()};
  // The real sim driver's parameters (drivers/sim/sim_rig_factory.cpp), so example rigs that
  // set them (resources/rigs/sim-grasp-*.json) validate here as they do in the program.
  sim.params = {{"config", ParamType::String, Requirement::Optional, "", {}, {}, {}},
                {"seed", ParamType::Integer, Requirement::Optional, "", {}, {}, {}},
                {"robot_drive",
                 ParamType::String,
                 Requirement::Optional,
                 "",
                 {"mirror_human", "external"},
                 {},
                 {}}};
  sim.build = build_stand_in;
  f.add(sim);
  DriverDescriptor serial;
  serial.name = "serial";
  serial.roles = {RigRole::HumanEncoders, RigRole::RobotEncoders};
  serial.params = {{"port", ParamType::String, Requirement::Required, "", {}, {}, {}},
                   {"baud_rate", ParamType::Integer, Requirement::Optional, "", {}, 1, {}}};
  serial.build = build_stand_in;
  f.add(serial);
  return f;
}

// The message of the ConfigError that parsing, validating and building give.
std::string error_of(const std::string& json) {
  NullSink sink;
  try {
    const auto config = parse_rig_config(json, "rigs/bad.json");
    test_factory().build(config, sink);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

std::string role(const std::string& name, const std::string& body) {
  return R"({"name": "t", "roles": {")" + name + R"(": )" + body + "}}";
}

template <typename Pred>
bool wait_for(Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!pred()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace

TEST(RigConfig, EveryExampleConfigParsesAndValidates) {
  const auto factory = test_factory();
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kRigs)) {
    if (entry.path().extension() != ".json") continue;
    ++files;
    SCOPED_TRACE(entry.path().string());
    const RigConfig config = load_rig_config(entry.path());
    EXPECT_EQ(config.name, entry.path().stem().string());
    EXPECT_FALSE(config.description.empty());
    // Drivers this build lacks (wuji without its SDK) still get their parameters checked.
    EXPECT_NO_THROW(factory.validate(config, UnavailableDrivers::Accept)) << entry.path();
  }
  EXPECT_GE(files, 3);
  const auto hardware = load_rig_config(kRigs / "hardware.json");
  EXPECT_EQ(hardware.role(RigRole::WristPose), nullptr);  // "none"
  EXPECT_EQ(hardware.role(RigRole::RobotArm)->driver, "realman");
  EXPECT_EQ(hardware.role(RigRole::Camera)->params.integer("width"), 800);
  EXPECT_NO_THROW(factory.validate(load_rig_config(kRigs / "sim.json")));
  EXPECT_NO_THROW(factory.validate(load_rig_config(kRigs / "replay.json")));
}

TEST(RigConfig, TheDefaultRigIsSimJsonAndEveryRoleIsSimulated) {
  std::ifstream in(kRigs / "sim.json");
  const auto file = nlohmann::json::parse(in);
  EXPECT_EQ(file, nlohmann::json::parse(default_rig_json()));
  const auto config = default_rig_config();
  EXPECT_EQ(config.name, "sim");
  ASSERT_EQ(config.roles.size(), kRigRoleCount);
  for (const auto& [r, spec] : config.roles) EXPECT_EQ(spec.driver, "sim") << role_name(r);

  NullSink sink;
  Rig rig = test_factory().build(config, sink);
  ASSERT_EQ(rig.members().size(), kRigRoleCount);
  ASSERT_TRUE(rig.encoders(EncoderSide::Human) && rig.encoders(EncoderSide::Robot) && rig.hand() &&
              rig.arm() && rig.wrist_pose() && rig.camera());
  EXPECT_EQ(rig.encoders(EncoderSide::Robot)->side(), EncoderSide::Robot);
  rig.start();
  // One shared core behind the six roles, started through each of them.
  auto core = std::static_pointer_cast<StandInEncoders>(rig.encoders(EncoderSide::Human))->core_;
  EXPECT_EQ(core->starts.load(), int(kRigRoleCount));
  EXPECT_EQ(std::static_pointer_cast<StandInCamera>(rig.camera())->core_, core);
  EXPECT_EQ(rig.statuses().size(), kRigRoleCount);
}

TEST(RigConfig, MalformedFilesGiveExactErrors) {
  EXPECT_EQ(error_of("[1, 2]"), "rigs/bad.json: expected a JSON object at the top level");
  EXPECT_EQ(error_of(R"({"roles": {}})"), "rigs/bad.json: missing required field 'name'");
  EXPECT_EQ(error_of(R"({"name": "t"})"), "rigs/bad.json: missing required field 'roles'");
  EXPECT_EQ(error_of(R"({"name": "t", "roles": [], "colour": 1})"),
            "rigs/bad.json: unknown top-level field 'colour' (fields: format, version, name, "
            "description, roles)");
  EXPECT_EQ(error_of(R"({"name": "t", "roles": []})"),
            "rigs/bad.json: field 'roles': expected an object, got array []");
  EXPECT_EQ(error_of(R"({"name": "t", "version": 2, "roles": {}})"),
            "rigs/bad.json: field 'version': 2 is newer than this studio reads (1)");
  EXPECT_EQ(error_of(R"({"name": "t", "format": "obs-scene", "roles": {}})"),
            "rigs/bad.json: field 'format': expected \"seedumi-rig\", got string \"obs-scene\"");
  EXPECT_EQ(error_of(role("wrist", R"({"driver": "sim"})")),
            "rigs/bad.json: unknown role 'wrist' (roles: human_encoders, robot_encoders, "
            "robot_hand, robot_arm, wrist_pose, camera)");
  EXPECT_EQ(error_of(role("camera", R"("uvc")")),
            "rigs/bad.json: role 'camera': expected an object like {\"driver\": \"sim\"}, got "
            "string \"uvc\"");
  EXPECT_EQ(error_of(role("camera", R"({"device": "/dev/video0"})")),
            "rigs/bad.json: role 'camera': missing required field 'driver'");
  EXPECT_EQ(error_of(role("camera", R"({"driver": 3})")),
            "rigs/bad.json: role 'camera': field 'driver': expected a driver name, got number 3");
  EXPECT_EQ(error_of(role("camera", R"({"driver": "none", "device": "x"})")),
            "rigs/bad.json: role 'camera' (driver 'none'): unknown field 'device' (an absent role "
            "takes no fields)");
  // Unknown driver, missing required parameter, wrong type, unknown field.
  EXPECT_EQ(error_of(role("camera", R"({"driver": "uvcc"})")),
            "rigs/bad.json: role 'camera': unknown driver 'uvcc' (registered: realman, replay, "
            "serial, sim, uvc)");
  EXPECT_EQ(error_of(role("camera", R"({"driver": "uvc"})")),
            "rigs/bad.json: role 'camera' (driver 'uvc'): missing required field 'device' (a "
            "string: V4L2 node, e.g. /dev/video0, or its number)");
  EXPECT_EQ(error_of(role("camera", R"({"driver": "uvc", "device": "/dev/video0", "fps": "30"})")),
            "rigs/bad.json: role 'camera' (driver 'uvc'): field 'fps': expected a number, got "
            "string \"30\"");
  EXPECT_EQ(error_of(role("camera", R"({"driver": "uvc", "devce": "/dev/video0"})")),
            "rigs/bad.json: role 'camera' (driver 'uvc'): unknown field 'devce' (fields: device, "
            "width, height, fps, fourcc, reopen_max_ms, intrinsics)");
  EXPECT_EQ(error_of(role("camera", R"({"driver": "uvc", "device": "0", "width": 640.5})")),
            "rigs/bad.json: role 'camera' (driver 'uvc'): field 'width': expected an integer, got "
            "number 640.5");
  EXPECT_EQ(error_of(role("robot_arm", R"({"driver": "realman", "host": "h", "port": 70000})")),
            "rigs/bad.json: role 'robot_arm' (driver 'realman'): field 'port': 70000 is outside "
            "[1, 65535]");
  EXPECT_EQ(error_of(role("robot_arm", R"({"driver": "realman", "host": "h", "motion": "movej"})")),
            "rigs/bad.json: role 'robot_arm' (driver 'realman'): field 'motion': 'movej' is not "
            "one of movep_canfd, movel");
  EXPECT_EQ(error_of(role("robot_hand", R"({"driver": "uvc", "device": "0"})")),
            "rigs/bad.json: role 'robot_hand': driver 'uvc' cannot play this role (it plays "
            "camera)");
  EXPECT_EQ(error_of(role("robot_encoders", R"({"driver": "serial"})")),
            "rigs/bad.json: role 'robot_encoders' (driver 'serial'): missing required field "
            "'port' (a string)");
  // Nested parameters are checked when the driver is built.
  EXPECT_EQ(error_of(role("camera",
                          R"({"driver": "uvc", "device": "0", "intrinsics": {"k": [1, 2, 3]}})")),
            "rigs/bad.json: role 'camera' (driver 'uvc'): field 'intrinsics': field 'k': expected "
            "4 numbers (k1..k4), got 3");
  EXPECT_EQ(error_of(role("camera", R"({"driver": "uvc", "device": "0", "intrinsics": {"f": 1}})")),
            "rigs/bad.json: role 'camera' (driver 'uvc'): field 'intrinsics': unknown field 'f' "
            "(fields: width, height, fx, fy, cx, cy, k, fov_deg)");
  EXPECT_EQ(
      error_of(role("camera", R"({"driver": "replay", "episode": "no/such/episode"})")),
      "rigs/bad.json: role 'camera' (driver 'replay'): field 'episode': rigs/no/such/episode: "
      "cannot replay: no such episode file");

  const std::string syntax = error_of("{\"name\": ");
  EXPECT_EQ(syntax.rfind("rigs/bad.json: not valid JSON: ", 0), 0u) << syntax;
}

TEST(RigConfig, WujiIsNamedEvenInBuildsWithoutItsSdk) {
  const auto factory = test_factory();
  const DriverDescriptor* wuji = factory.find("wuji");
  ASSERT_NE(wuji, nullptr);
  const auto message = error_of(role("robot_hand", R"({"driver": "wuji"})"));
  // Its parameters are known either way.
  EXPECT_EQ(error_of(role("robot_hand", R"({"driver": "wuji", "state_rate_hz": 5000})")),
            "rigs/bad.json: role 'robot_hand' (driver 'wuji'): field 'state_rate_hz': 5000 is "
            "outside [1, 1000]");
  if (!wuji->unavailable_reason.empty()) {
    EXPECT_EQ(message,
              "rigs/bad.json: role 'robot_hand': driver 'wuji' is not available in this "
              "build: " +
                  wuji->unavailable_reason);
    EXPECT_NE(message.find("wujihandcpp"), std::string::npos);
  } else {
    EXPECT_EQ(message, "no error");
  }
}

TEST(RigConfig, AMissingFileIsAnIoErrorNamingIt) {
  const auto path = fs::temp_directory_path() / "seedumi-no-such-rig.json";
  try {
    load_rig_config(path);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              path.string() + ": cannot read rig config: No such file or directory");
  }
}

TEST(RigFactory, RegistrationMistakesAreRefused) {
  RigFactory f;
  register_builtin_drivers(f);
  EXPECT_THROW(register_uvc_driver(f), ConfigError);  // registered twice
  DriverDescriptor nameless;
  nameless.roles = {RigRole::Camera};
  nameless.build = build_stand_in;
  EXPECT_THROW(f.add(nameless), ConfigError);
  DriverDescriptor roleless;
  roleless.name = "x";
  roleless.build = build_stand_in;
  EXPECT_THROW(f.add(roleless), ConfigError);
}

TEST(RigFactory, AbsentHardwareBuildsAndReportsErrorsInStatusNotCrashes) {
  const std::string json = R"({"name": "absent", "roles": {
      "camera": {"driver": "uvc", "device": "/dev/video-seedumi-absent", "reopen_max_ms": 50},
      "robot_arm": {"driver": "realman", "host": "127.0.0.1", "port": 9, "reconnect_max_ms": 50}}})";
  NullSink sink;
  Rig rig = test_factory().build(parse_rig_config(json, "absent.json"), sink);
  ASSERT_TRUE(rig.camera() && rig.arm());
  EXPECT_FALSE(rig.hand());
  rig.start();
  ASSERT_TRUE(wait_for([&] {
    for (const auto& s : rig.statuses())
      if (s.status.level != StatusLevel::Error) return false;
    return true;
  }));
  const auto statuses = rig.statuses();
  EXPECT_EQ(statuses[0].role, RigRole::RobotArm);  // roles in their fixed order
  EXPECT_NE(statuses[0].status.text.find("cannot connect to 127.0.0.1:9"), std::string::npos);
  EXPECT_NE(statuses[1].status.text.find("no such device"), std::string::npos);
  rig.stop();
}

TEST(RigFactory, ReplayRolesShareOneSourceAndPlayOnlyTheirStreams) {
  const auto dir = fs::temp_directory_path() / ("seedumi-rig-replay-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "ep");
  {
    EpisodeHeader header;
    header.episode_uid = "ep";
    header.start_anchor = ClockAnchor::now();
    RecorderOptions options;
    options.video = VideoMode::Off;
    Recorder recorder(dir / "ep", header, options);
    const TimeNs t0 = monotonic_now_ns();
    for (std::uint32_t i = 0; i < 50; ++i) {
      EncoderSample e;
      e.t = {kNoDeviceTime, t0 + TimeNs(i) * kNsPerMs};
      e.seq = i;
      recorder.on_encoders(EncoderSide::Human, e);
      recorder.on_encoders(EncoderSide::Robot, e);
      if (i % 5 == 0) {
        PoseSample p;
        p.t = e.t;
        recorder.on_pose(p);
      }
    }
    recorder.stop();
  }
  const std::string json = R"({"name": "replay-test", "roles": {
      "human_encoders": {"driver": "replay", "episode": "ep", "speed": 10},
      "wrist_pose": {"driver": "replay", "episode": "ep", "speed": 10},
      "robot_encoders": {"driver": "sim"}}})";
  NullSink sink;
  RigBuildOptions options;
  options.base_dir = dir;
  Rig rig = test_factory().build(parse_rig_config(json, "replay-test.json"), sink, options);
  auto human = std::dynamic_pointer_cast<ReplayEncoderSource>(rig.encoders(EncoderSide::Human));
  auto pose = std::dynamic_pointer_cast<ReplayPoseSource>(rig.wrist_pose());
  ASSERT_TRUE(human && pose);
  EXPECT_EQ(&human->source(), &pose->source());
  EXPECT_EQ(human->source().streams(),
            StreamSet::of({StreamKind::HumanEncoders, StreamKind::WristPose}));
  rig.start();
  ASSERT_TRUE(wait_for([&] { return human->source().finished(); })) << human->status().text;
  rig.stop();
  EXPECT_EQ(sink.human.load(), 50);
  EXPECT_EQ(sink.poses.load(), 10);
  EXPECT_EQ(sink.robot.load(), 0);  // the robot side comes from the (stand-in) simulator

  // A replay role whose stream the episode lacks, and mismatched speeds.
  const std::string no_frames = R"({"name": "x", "roles": {
      "camera": {"driver": "replay", "episode": "ep"}}})";
  try {
    test_factory().build(parse_rig_config(no_frames, "x.json"), sink, options);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "x.json: role 'camera' (driver 'replay'): field 'episode': " +
                                         (dir / "ep").string() + " has no fisheye rows");
  }
  const std::string mismatch = R"({"name": "x", "roles": {
      "human_encoders": {"driver": "replay", "episode": "ep", "speed": 2},
      "robot_encoders": {"driver": "replay", "episode": "ep", "speed": 3}}})";
  EXPECT_THROW(test_factory().build(parse_rig_config(mismatch, "x.json"), sink, options),
               ConfigError);
  fs::remove_all(dir);
}
