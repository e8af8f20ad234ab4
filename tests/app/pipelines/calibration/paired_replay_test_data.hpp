#pragma once
// Test data for paired replay: human_demo episodes recorded into a data root through the real
// EpisodeStore, Recorder and Catalog (a synthetic slow grasp-like motion, no MuJoCo on the human
// side), and tiny mappings (polynomial identity, small MLP artifacts).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <thread>

#include "core/catalog/catalog.hpp"
#include "core/episode/episode_header.hpp"
#include "core/hand/hand_layout.hpp"
#include "core/learn/mapping_model.hpp"
#include "core/mapping/history.hpp"
#include "core/mapping/polynomial_baseline.hpp"
#include "core/recorder/recorder.hpp"
#include "core/storage/episode_store.hpp"

namespace seedumi::test {

struct HumanEpisodeSpec {
  double duration_s = 2.0;
  double rate_hz = 1000.0;
  std::string object = "rigid_block";
  std::string task = "screw_driving";
  std::string operator_name = "alice";
  EpisodeKind kind = EpisodeKind::HumanDemo;
};

// Joint j at time t: a slow close/open inside the middle of its range.
inline JointVector synthetic_encoders(double t_s) {
  const HandLayout layout = HandLayout::wuji();
  const JointVector lo = layout.lower_limits();
  const JointVector hi = layout.upper_limits();
  JointVector v{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const double mid = 0.5 * (lo[j] + hi[j]);
    const double amp = 0.15 * (hi[j] - lo[j]);
    v[j] = mid + amp * std::sin(2.0 * M_PI * 0.5 * t_s + 0.3 * static_cast<double>(j));
  }
  return v;
}

// Records one finished episode (complete, in the catalog) and returns its uid.
inline std::string record_human_episode(const DataRoot& root, Catalog& catalog,
                                        const HumanEpisodeSpec& spec, std::uint32_t random) {
  EpisodeStore store(root);
  SessionRecord session;
  session.started_ns = realtime_now_ns();
  session.uid = make_session_uid(session.started_ns, random);
  session.station = "test";
  catalog.create_session(session);
  EpisodeRecord record;
  record.started_ns = realtime_now_ns();
  record.uid = make_episode_uid(record.started_ns, random);
  record.session_uid = session.uid;
  record.kind = spec.kind;
  record.task = spec.task;
  record.object = spec.object;
  record.operator_name = spec.operator_name;
  StagedEpisode staged = store.stage(record);
  EpisodeHeader header;
  header.episode_uid = record.uid;
  header.session_uid = session.uid;
  header.kind = std::string(episode_kind_name(spec.kind));
  header.task = spec.task;
  header.object = spec.object;
  header.operator_name = spec.operator_name;
  header.rig = "test";
  header.start_anchor = ClockAnchor::now();
  RecorderOptions options;
  options.video = VideoMode::Off;
  TimeNs duration_ns = 0;
  {
    Recorder recorder(staged.dir, header, options);
    catalog.begin_episode(record);
    const auto n = static_cast<std::size_t>(std::llround(spec.duration_s * spec.rate_hz));
    const TimeNs t0 = header.start_anchor.monotonic_ns + 1'000'000;  // first sample 1 ms in
    for (std::size_t i = 0; i < n; ++i) {
      while (recorder.counters(StreamKind::HumanEncoders).queue_depth * 2 >
             recorder.counters(StreamKind::HumanEncoders).queue_capacity)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      const double t_s = static_cast<double>(i) / spec.rate_hz;
      EncoderSample e;
      e.t.host_ns = t0 + static_cast<TimeNs>(std::llround(t_s * 1e9));
      e.t.device_ns = e.t.host_ns - t0;
      e.seq = static_cast<std::uint32_t>(i);
      e.angle_rad = synthetic_encoders(t_s);
      recorder.on_encoders(EncoderSide::Human, e);
      duration_ns = e.t.host_ns - header.start_anchor.monotonic_ns;
    }
    recorder.stop();
  }
  const auto folder = store.commit(staged, "complete");
  catalog.finish_episode(record.uid, EpisodeStatus::Complete, record.started_ns + duration_ns,
                         store.relative_to_root(folder).string());
  EpisodeStore::release(staged);
  catalog.end_session(session.uid, realtime_now_ns());
  return record.uid;
}

// q = e over the whole joint range: the robot should follow the human's encoders.
inline void write_identity_polynomial(const std::filesystem::path& file) {
  const HandLayout layout = HandLayout::wuji();
  std::vector<JointVector> e;
  for (int i = 0; i <= 50; ++i) {
    JointVector v{};
    for (std::size_t j = 0; j < kJointCount; ++j)
      v[j] = layout.lower_limits()[j] +
             (layout.upper_limits()[j] - layout.lower_limits()[j]) * i / 50.0;
    e.push_back(v);
  }
  PolynomialBaseline::fit(e, e, {1}).save(file);
}

// A small dense MLP trained to give q = e_t from history features of the synthetic motion.
inline void write_tiny_artifact(const std::filesystem::path& folder, std::size_t k,
                                HistoryMemory memory = HistoryMemory::Off) {
  std::vector<TimedEncoderReading> trace;
  for (int i = 0; i < 600; ++i) {
    const double t = i * 0.005;
    trace.push_back({t, synthetic_encoders(t)});
  }
  HistoryConfig hc;
  hc.history_length = k;
  hc.memory = memory;
  const HistoryMatrix h = build_history(trace, hc);
  learn::Matrix x(h.rows, h.cols);
  learn::Matrix y(h.rows, kJointCount);
  for (std::size_t i = 0; i < h.values.size(); ++i) x.data[i] = static_cast<float>(h.values[i]);
  for (std::size_t r = 0; r < h.rows; ++r)
    for (std::size_t j = 0; j < kJointCount; ++j)
      y.at(r, j) = static_cast<float>(trace[r].encoder_rad[j]);
  learn::MlpConfig c;
  c.hidden_sizes = {16};
  c.max_epochs = 3;
  c.batch_size = 64;
  c.seed = 3;
  const learn::MlpRegressor model = learn::MlpRegressor::train(x, y, c);
  learn::ArtifactMetadata m;
  m.joint_order = wuji_joint_names();
  m.history_length_k = k;
  m.input_layout = learn::standard_input_layout(kJointCount, k, memory);
  m.training_episodes = {"synthetic"};
  learn::save_artifact(model, m, folder);
}

}  // namespace seedumi::test
