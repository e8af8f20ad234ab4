// The openpi websocket client against a local Python server that follows the
// same protocol (fake_policy_server.py): metadata, arrays of several dtypes
// and shapes both ways, the error text frame, a server that dies mid-rollout,
// a slow server that makes the executor hold, and /healthz.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "core/policy/policy_executor.hpp"
#include "drivers/policy/openpi_policy.hpp"
#include "fake_server.hpp"

namespace seedumi {
namespace {

OpenpiConfig at(const std::string& uri, int connect_timeout_ms = 5000) {
  OpenpiConfig c;
  c.uri = uri;
  c.connect_timeout = std::chrono::milliseconds(connect_timeout_ms);
  return c;
}

PolicyObservation small_observation(double state0, std::string prompt = {}) {
  PolicyObservation o;
  o.sample.image_width = 4;
  o.sample.image_height = 2;
  o.sample.image_rgb.assign(4 * 2 * 3, 7);
  o.sample.encoders_rad.fill(0.25);
  o.sample.encoders_rad[0] = state0;
  o.prompt = std::move(prompt);
  return o;
}

TEST(OpenpiPolicy, ReadsTheMetadataAndAChunk) {
  testing::FakePolicyServer server({"--horizon", "5", "--action-dim", "26"});
  OpenpiPolicy policy(at(server.uri()));
  EXPECT_EQ(policy.metadata().kind, "openpi");
  EXPECT_EQ(policy.metadata().backbone, "fake");
  EXPECT_EQ(policy.metadata().checkpoint_hash, "fake-0001");
  EXPECT_EQ(policy.metadata().action_width, 26u);
  EXPECT_EQ(policy.server_metadata()["nested"]["list"][1], 2.5);
  const PolicyReply r = policy.infer(small_observation(1.5));
  ASSERT_EQ(r.chunk.horizon, 5u);
  ASSERT_EQ(r.chunk.width, 26u);
  // actions[i][j] = state[0] + i + j / 100, as float32
  EXPECT_FLOAT_EQ(static_cast<float>(r.chunk.row(3)[7]), 1.5f + 3.0f + 0.07f);
  EXPECT_TRUE(std::isfinite(r.infer_ms));
  EXPECT_GE(r.infer_ms, 0.0);
}

TEST(OpenpiPolicy, ArraysOfSeveralDtypesAndShapesCrossBothWays) {
  testing::FakePolicyServer server;
  OpenpiPolicy policy(at(server.uri()));
  openpi::MapWriter w;
  const std::vector<std::uint8_t> u8{1, 2, 3, 4, 5, 6};
  const std::size_t s23[] = {2, 3};
  w.array("img", "|u1", s23, u8);
  const std::vector<double> f{0.5, -1.25, 3.0, 8.0};
  const std::size_t s4[] = {4};
  w.array_f32("vec", s4, f);
  const std::vector<double> d{1e-3, 2, 3, 4, 5, 6, 7, 8};
  const std::size_t s222[] = {2, 2, 2};
  w.array("cube", "<f8", s222,
          {reinterpret_cast<const std::uint8_t*>(d.data()), d.size() * sizeof(double)});
  const std::vector<std::int64_t> i64{-5, 10, 1LL << 40};
  const std::size_t s3[] = {3};
  w.array("ids", "<i8", s3,
          {reinterpret_cast<const std::uint8_t*>(i64.data()), i64.size() * sizeof(std::int64_t)});
  const std::vector<std::int32_t> shape{3, 2};
  const std::size_t s2[] = {2};
  w.array("reply_shape", "<i4", s2,
          {reinterpret_cast<const std::uint8_t*>(shape.data()), shape.size() * 4});
  w.string("reply_dtype", "<f8");
  w.string("prompt", "dtypes");
  const openpi::Message m = policy.call(w.finish());
  const auto& got = m.fields.at("received");
  EXPECT_EQ(got["img"]["dtype"], "|u1");
  EXPECT_EQ(got["img"]["shape"], nlohmann::json({2, 3}));
  EXPECT_DOUBLE_EQ(got["img"]["sum"].get<double>(), 21.0);
  EXPECT_EQ(got["vec"]["dtype"], "<f4");
  EXPECT_DOUBLE_EQ(got["vec"]["sum"].get<double>(), 10.25);
  EXPECT_EQ(got["cube"]["shape"], nlohmann::json({2, 2, 2}));
  EXPECT_DOUBLE_EQ(got["cube"]["sum"].get<double>(), 35.001);
  EXPECT_EQ(got["ids"]["dtype"], "<i8");
  EXPECT_DOUBLE_EQ(got["ids"]["sum"].get<double>(), 5.0 + 1099511627776.0);
  const openpi::NdArray* a = m.array("actions");
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->dtype, "<f8");
  EXPECT_EQ(a->shape, (std::vector<std::size_t>{3, 2}));
  EXPECT_EQ(a->to_doubles(), (std::vector<double>{0, 0.5, 1, 1.5, 2, 2.5}));
  for (const char* dtype : {"<i2", "|u1", "<f4"}) {
    openpi::MapWriter again;
    again.array("reply_shape", "<i4", s2,
                {reinterpret_cast<const std::uint8_t*>(shape.data()), shape.size() * 4});
    again.string("reply_dtype", dtype);
    again.string("prompt", "dtypes");
    const openpi::Message r = policy.call(again.finish());
    ASSERT_NE(r.array("actions"), nullptr) << dtype;
    EXPECT_EQ(r.array("actions")->dtype, dtype);
    const auto v = r.array("actions")->to_doubles();
    EXPECT_EQ(v.size(), 6u) << dtype;
    EXPECT_DOUBLE_EQ(v.back(), std::string(dtype) == "<f4" ? 2.5 : 5.0) << dtype;
  }
}

TEST(OpenpiPolicy, AServerErrorShowsItsTraceback) {
  testing::FakePolicyServer server;
  OpenpiPolicy policy(at(server.uri()));
  try {
    policy.infer(small_observation(0.0, "error"));
    FAIL() << "no error";
  } catch (const PolicyError& e) {
    EXPECT_EQ(e.failure, PolicyFailure::ServerError);
    EXPECT_NE(std::string(e.what()).find("the fake policy was asked to fail"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("Traceback"), std::string::npos) << e.what();
  }
  // The server closed with 1011 after the traceback: the next call says so.
  try {
    policy.infer(small_observation(0.0));
    FAIL() << "no error";
  } catch (const PolicyError& e) {
    EXPECT_EQ(e.failure, PolicyFailure::Disconnected);
    EXPECT_NE(std::string(e.what()).find("1011"), std::string::npos) << e.what();
  }
}

TEST(OpenpiPolicy, NoServerIsDisconnectedAndBadUrisAreConfigErrors) {
  EXPECT_THROW(OpenpiPolicy(at("http://127.0.0.1:1")), ConfigError);
  EXPECT_THROW(OpenpiPolicy(at("ws://127.0.0.1")), ConfigError);
  try {
    OpenpiPolicy p(at("ws://127.0.0.1:1", 500));
    FAIL() << "connected to nothing";
  } catch (const PolicyError& e) {
    EXPECT_EQ(e.failure, PolicyFailure::Disconnected);
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:1"), std::string::npos) << e.what();
  }
}

TEST(OpenpiPolicy, HealthzAnswersOk) {
  testing::FakePolicyServer server;
  EXPECT_TRUE(openpi_healthy(server.uri(), std::chrono::milliseconds(2000)));
  server.stop();
  EXPECT_FALSE(openpi_healthy(server.uri(), std::chrono::milliseconds(500)));
}

TEST(OpenpiPolicy, ADisconnectMidRolloutStopsTheExecutorWithTheReason) {
  testing::FakePolicyServer server;
  OpenpiPolicy policy(at(server.uri()));
  PolicyExecutor e(policy, {{ChunkExecution::TemporalEnsemble, 0.01, 1}, 10.0});
  const auto settle = [&e] {
    for (int i = 0; i < 3000 && e.request_in_flight(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  };
  e.observe(small_observation(0.0), 0);
  settle();
  ASSERT_EQ(e.command_at(0).state, ExecutorState::Running);
  PolicyObservation o = small_observation(0.0, "close");
  o.step = 1;
  e.observe(o, 100 * kNsPerMs);
  settle();
  const ExecutorCommand c = e.command_at(100 * kNsPerMs);
  ASSERT_EQ(c.state, ExecutorState::Stopped);
  EXPECT_NE(c.stop_reason.find("disconnected"), std::string::npos) << c.stop_reason;
  EXPECT_NE(c.stop_reason.find(server.uri()), std::string::npos) << c.stop_reason;
}

TEST(OpenpiPolicy, ASlowServerMakesTheExecutorHold) {
  testing::FakePolicyServer server({"--horizon", "2", "--action-dim", "1"});
  OpenpiPolicy policy(at(server.uri()));
  PolicyExecutor e(policy, {{ChunkExecution::RecedingHorizon, 0.01, 2}, 10.0});
  e.observe(small_observation(3.0), 0);
  for (int i = 0; i < 3000 && e.request_in_flight(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(e.command_at(0).state, ExecutorState::Running);
  PolicyObservation o = small_observation(5.0, "slow:400");
  o.step = 2;
  e.observe(o, 200 * kNsPerMs);
  // Step 2 has no chunk until the slow reply comes: the executor holds, at once.
  const auto begin = std::chrono::steady_clock::now();
  const ExecutorCommand held = e.command_at(200 * kNsPerMs);
  // Far below the 400 ms the server takes (generous: the machine is shared).
  EXPECT_LT(std::chrono::steady_clock::now() - begin, std::chrono::milliseconds(200));
  EXPECT_EQ(held.state, ExecutorState::Holding);
  ASSERT_EQ(held.action.size(), 1u);
  EXPECT_FLOAT_EQ(static_cast<float>(held.action[0]), 3.0f);  // a0, the last command, held
  EXPECT_TRUE(e.request_in_flight());
  for (int i = 0; i < 3000 && e.request_in_flight(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const ExecutorCommand later = e.command_at(300 * kNsPerMs);
  ASSERT_EQ(later.state, ExecutorState::Running);
  EXPECT_FLOAT_EQ(static_cast<float>(later.action[0]), 6.0f);  // the slow chunk's row 1
  const auto records = e.take_records();
  ASSERT_EQ(records.size(), 2u);
  EXPECT_GE(records[1].latency_ms, 390.0);
}

}  // namespace
}  // namespace seedumi

namespace seedumi {
namespace {

TEST(OpenpiPolicy, InterruptEndsAHungRequestAtOnce) {
  testing::FakePolicyServer server;
  OpenpiPolicy policy(at(server.uri()));
  std::thread stopper([&policy] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    policy.interrupt();
  });
  const auto begin = std::chrono::steady_clock::now();
  try {
    policy.infer(small_observation(0.0, "slow:5000"));
    ADD_FAILURE() << "no error";
  } catch (const PolicyError& e) {
    EXPECT_EQ(e.failure, PolicyFailure::Disconnected);
    EXPECT_NE(std::string(e.what()).find("interrupted"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - begin, std::chrono::seconds(2));
  stopper.join();
}

}  // namespace
}  // namespace seedumi
