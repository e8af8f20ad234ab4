// The studio's adapters from core types to the widgets, and its options.
#include <cmath>

#include <QtTest>

#include "app/studio/exo_adapter.hpp"
#include "app/studio/live_adapters.hpp"
#include "app/studio/studio_options.hpp"
#include "core/errors.hpp"
#include "core/hand/hand_layout.hpp"
#include "tests/widgets/widget_test_util.hpp"

using namespace seedumi;
using namespace seedumi::studio;

namespace {

StreamHealth stream_with_drops(StreamKind kind, std::uint64_t written, std::uint64_t dropped) {
  StreamHealth s;
  s.kind = kind;
  s.name = std::string(stream_name(kind));
  s.nominal_rate_hz = 1000.0;
  s.rate_hz = 1000.0;
  s.received = written + dropped;
  s.written = written;
  s.dropped = dropped;
  s.queue_capacity = 8192;
  s.last_sample_age_ns = 1'000'000;
  return s;
}

EncoderSample encoder_at(TimeNs host_ns, double base) {
  EncoderSample e;
  e.t = {host_ns, host_ns};
  for (std::size_t j = 0; j < kJointCount; ++j) e.angle_rad[j] = base + 0.01 * double(j);
  return e;
}

}  // namespace

class TstStudioAdapters : public QObject {
  Q_OBJECT
 private slots:
  void dropFractionsGiveAmberAndRedRows() {
    // 0.5 % stays plain, 2 % is amber (above 1 %), 10 % is red (above 5 %).
    HealthReport report;
    report.recording = true;
    report.streams = {stream_with_drops(StreamKind::HumanEncoders, 995, 5),
                      stream_with_drops(StreamKind::RobotEncoders, 980, 20),
                      stream_with_drops(StreamKind::Fisheye, 900, 100)};
    const HealthSnapshot snapshot = health_snapshot(report);
    QCOMPARE(snapshot.rows[0].level, HealthRowLevel::Ok);
    QCOMPARE(snapshot.rows[1].level, HealthRowLevel::Warning);
    QCOMPARE(snapshot.rows[2].level, HealthRowLevel::Error);
    QCOMPARE(snapshot.rows[1].drop_fraction, 0.02);

    HealthPanel panel;
    panel.resize(900, 260);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.setHealth(snapshot);
    const QImage shot = panel.grab().toImage();
    const auto has = [&](int row, const QColor& c) {
      return test::count_near(shot, panel.rowRect(row), c, 6) > panel.rowRect(row).width();
    };
    QVERIFY(!has(0, HealthPanel::warningColor()) && !has(0, HealthPanel::errorColor()));
    QVERIFY(has(1, HealthPanel::warningColor()) && !has(1, HealthPanel::errorColor()));
    QVERIFY(has(2, HealthPanel::errorColor()) && !has(2, HealthPanel::warningColor()));
    QCOMPARE(panel.cellText(2, HealthPanel::Stream), QStringLiteral("fisheye"));
  }

  void recorderErrorReachesTheBanner() {
    HealthReport report;
    report.recording = true;
    report.recorder_error = "episode.h5: No space left on device";
    HealthPanel panel;
    panel.setHealth(health_snapshot(report));
    QVERIFY(panel.bannerVisible());
    QVERIFY(panel.bannerText().contains(QStringLiteral("No space left")));
  }

  void hubTraceSourceReadsBothUnits() {
    StreamHub hub(1024);
    for (int i = 0; i < 10; ++i) {
      hub.on_encoders(EncoderSide::Human, encoder_at(1000 + i, 0.5));
      hub.on_encoders(EncoderSide::Robot, encoder_at(1000 + i, 0.25));
    }
    const HubTraceSource source(hub);
    const TraceSamples human = source.samples_since(TraceSide::Human, 1005);
    QCOMPARE(human.width, kJointCount);
    QCOMPARE(human.t_ns.size(), std::size_t(5));
    QCOMPARE(human.t_ns.front(), std::int64_t(1005));
    QCOMPARE(human.values[3], 0.53f);
    const TraceSamples robot = source.samples_since(TraceSide::Robot, 0);
    QCOMPARE(robot.t_ns.size(), std::size_t(10));
    QCOMPARE(robot.values[0], 0.25f);
  }

  void handPosesFollowTheReviewOnlyWhileItAsks() {
    StreamHub hub(1024);
    hub.on_encoders(EncoderSide::Human, encoder_at(1000, 0.5));
    HubHandPoseSource source(hub);
    QVERIFY(source.poses().human_rad.has_value());
    QVERIFY(std::abs((*source.poses().human_rad)[3] - 0.53) <
            1e-6);  // live: the human unit's reading
    bool reviewing = true;
    source.setReviewPoses([&](HandPoses& out) {
      if (!reviewing) return false;
      JointVector q{};
      q.fill(1.25);
      out.human_rad = q;
      out.robot_rad = std::nullopt;
      return true;
    });
    QCOMPARE((*source.poses().human_rad)[3], 1.25);
    QVERIFY(!source.poses().robot_rad.has_value());
    reviewing = false;  // the Review tab went behind another: live again
    QVERIFY(std::abs((*source.poses().human_rad)[3] - 0.53) < 1e-6);
  }

  void handChannelsFollowTheLayout() {
    const auto channels = hand_trace_channels();
    QCOMPARE(channels.size(), kJointCount);
    const auto& hand = HandLayout::wuji();
    for (std::size_t j = 0; j < kJointCount; ++j) {
      QCOMPARE(channels[j].name.toStdString(), std::string(hand.joint(j).name));
      QCOMPARE(channels[j].lower, hand.joint(j).limits.lower_rad);
      QCOMPARE(channels[j].upper, hand.joint(j).limits.upper_rad);
    }
  }

  void fisheyeFeedConvertsOnlyNewFrames() {
    StreamHub hub(64);
    FisheyeFeed feed;
    HealthReport report;
    QVERIFY(!feed.poll(hub, report).new_frame);
    FrameSample frame;
    frame.t = {0, 10};
    frame.width = 4;
    frame.height = 2;
    frame.frame_index = 4;  // frames 0..3 never reached the hub
    frame.bgr = std::make_shared<std::vector<std::uint8_t>>(4 * 2 * 3, std::uint8_t(200));
    hub.on_frame(frame);
    const FisheyeFeed::Update first = feed.poll(hub, report);
    QVERIFY(first.new_frame);
    QCOMPARE(first.image.size(), QSize(4, 2));
    QCOMPARE(first.stats.frames_received, std::uint64_t(1));
    QCOMPARE(first.stats.frames_dropped, std::uint64_t(4));
    QVERIFY(!feed.poll(hub, report).new_frame);
  }

  void parsesOptions() {
    const auto o = parse_studio_options({"seedumi-studio", "--rig", "sim", "--data", "/tmp/x",
                                         "--screenshot=shot.png", "--quit-after", "6",
                                         "--demo-session", "--countdown", "0"});
    QCOMPARE(o.data_dir->string(), std::string("/tmp/x"));
    QCOMPARE(o.screenshot_file->string(), std::string("shot.png"));
    QCOMPARE(*o.quit_after_s, 6.0);
    QCOMPARE(o.effective_screenshot_delay_s(), 5.5);
    QVERIFY(o.demo_session);
    QCOMPARE(o.countdown_s, 0);
    QCOMPARE(parse_studio_options({"s"}).effective_screenshot_delay_s(), 5.0);
    QVERIFY_THROWS_EXCEPTION(ConfigError, parse_studio_options({"s", "--rig", "mujoco"}));
    QVERIFY_THROWS_EXCEPTION(ConfigError, parse_studio_options({"s", "--quit-after", "soon"}));
    QVERIFY_THROWS_EXCEPTION(ConfigError, parse_studio_options({"s", "--quit-after", "-1"}));
    QVERIFY_THROWS_EXCEPTION(ConfigError, parse_studio_options({"s", "--data"}));
    QVERIFY_THROWS_EXCEPTION(ConfigError, parse_studio_options({"s", "--countdown", "2.5"}));
    QVERIFY_THROWS_EXCEPTION(ConfigError, parse_studio_options({"s", "--frobnicate"}));
  }

  void parsesSessionSetupOptions() {
    const auto o = parse_studio_options(
        {"s", "--task", "wipe", "--method", "teleop", "--mapping", "map-1", "--split-dock", "Fx"});
    QCOMPARE(*o.sim_task, std::string("wipe"));
    QCOMPARE(*o.method, StudioMethod::Teleoperation);
    QCOMPARE(*o.mapping_uid, std::string("map-1"));
    QCOMPARE(o.split_docks, std::vector<std::string>{"Fx"});
    QCOMPARE(*parse_studio_options({"s", "--method=human"}).method, StudioMethod::HumanDemo);
    const auto plain = parse_studio_options({"s"});
    QVERIFY(!plain.sim_task && !plain.method && !plain.mapping_uid);
    // Each bad value is refused with the flag named.
    const auto error = [](std::vector<std::string> args) {
      try {
        parse_studio_options(args);
      } catch (const ConfigError& e) {
        return std::string(e.what());
      }
      return std::string("accepted");
    };
    QVERIFY(error({"s", "--task", "juggle"}).find("--task") != std::string::npos);
    QVERIFY(error({"s", "--task", "juggle"}).find("juggle") != std::string::npos);
    QVERIFY(error({"s", "--task"}).find("--task needs a value") != std::string::npos);
    QVERIFY(error({"s", "--method", "telepathy"}).find("--method") != std::string::npos);
    QVERIFY(error({"s", "--mapping", "m"}).find("--mapping only applies to --method teleop") !=
            std::string::npos);
    QVERIFY(error({"s", "--method", "human", "--mapping", "m"}).find("--mapping") !=
            std::string::npos);
    QVERIFY(error({"s", "--mapping", ""}).find("--mapping") != std::string::npos);
    QVERIFY(error({"s", "--rig", "synthetic", "--task", "ball"}).find("--task needs the sim") !=
            std::string::npos);
    QVERIFY(error({"s", "--rig", "synthetic", "--method", "teleop"}).find("--method teleop") !=
            std::string::npos);
    QCOMPARE(error({"s", "--rig", "synthetic", "--method", "human"}), std::string("accepted"));
  }

  void headlessOnlyWithoutAnyDisplay() {
    const auto env = [](std::map<std::string, std::string> vars) {
      return [vars](const char* name) -> const char* {
        const auto it = vars.find(name);
        return it == vars.end() ? nullptr : it->second.c_str();
      };
    };
    QCOMPARE(detect_display_mode(env({})), DisplayMode::Headless);
    QCOMPARE(detect_display_mode(env({{"DISPLAY", ""}})), DisplayMode::Headless);
    QCOMPARE(detect_display_mode(env({{"DISPLAY", ":99"}})), DisplayMode::Screen);
    QCOMPARE(detect_display_mode(env({{"WAYLAND_DISPLAY", "wayland-0"}})), DisplayMode::Screen);
    QCOMPARE(detect_display_mode(env({{"QT_QPA_PLATFORM", "offscreen"}})), DisplayMode::Screen);
  }
};

QTEST_MAIN(TstStudioAdapters)
#include "tst_studio_adapters.moc"
