#include "core/policy/policy_executor.hpp"

#include <chrono>
#include <cmath>

namespace seedumi {

std::string_view executor_state_name(ExecutorState state) {
  switch (state) {
    case ExecutorState::Running:
      return "running";
    case ExecutorState::Holding:
      return "holding";
    case ExecutorState::Stopped:
      return "stopped";
  }
  return "unknown";
}

PolicyExecutor::PolicyExecutor(Policy& policy, PolicyExecutorConfig config)
    : policy_(policy), config_(config), schedule_(config.chunks) {
  if (!(config_.policy_fps > 0.0 && config_.policy_fps <= 1000.0))
    throw ConfigError("policy executor: policy fps " + std::to_string(config_.policy_fps) +
                      " is not in (0, 1000]");
  worker_ = std::thread([this] { worker_loop(); });
}

PolicyExecutor::~PolicyExecutor() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  // An infer() in progress finishes first (a network policy's own timeout bounds it).
  worker_.join();
}

void PolicyExecutor::worker_loop() {
  while (true) {
    PolicyObservation obs;
    TimeNs sent = 0;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return quit_ || pending_.has_value(); });
      if (quit_) return;
      obs = std::move(*pending_);
      pending_.reset();
      sent = pending_sent_ns_;
    }
    Done d;
    d.step = obs.step;
    d.sent_ns = sent;
    const auto begin = std::chrono::steady_clock::now();
    try {
      d.reply = policy_.infer(obs);
    } catch (const PolicyError& e) {
      d.error = std::string(policy_failure_name(e.failure)) + ": " + e.what();
    } catch (const std::exception& e) {
      d.error = e.what();
    }
    d.latency_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count();
    std::lock_guard lock(mutex_);
    done_.push_back(std::move(d));
    in_flight_ = false;
  }
}

bool PolicyExecutor::request_in_flight() const {
  std::lock_guard lock(mutex_);
  return in_flight_;
}

void PolicyExecutor::observe(PolicyObservation observation, TimeNs t_ns) {
  if (stopped_) return;
  if (!schedule_.wants_inference(observation.step)) return;
  {
    std::lock_guard lock(mutex_);
    if (in_flight_) return;  // dropped: the next step's observation is fresher
    schedule_.note_request(observation.step);
    pending_ = std::move(observation);
    pending_sent_ns_ = t_ns;
    in_flight_ = true;
  }
  wake_.notify_one();
}

void PolicyExecutor::take_finished(TimeNs t_ns) {
  std::deque<Done> done;
  {
    std::lock_guard lock(mutex_);
    done.swap(done_);
  }
  const auto now_step = static_cast<std::int64_t>(std::floor(
      static_cast<double>(t_ns) * config_.policy_fps / static_cast<double>(kNsPerSecond)));
  for (Done& d : done) {
    if (!d.reply) {
      if (!stopped_)
        stopped_ =
            "policy inference for step " + std::to_string(d.step) + " failed (" + d.error + ")";
      continue;
    }
    try {
      schedule_.add(d.step, d.reply->chunk);
    } catch (const ConfigError& e) {
      if (!stopped_)
        stopped_ = std::string("policy reply for step ") + std::to_string(d.step) + ": " + e.what();
      continue;
    }
    InferenceRecord r;
    r.step = d.step;
    r.sent_ns = d.sent_ns;
    r.received_ns = t_ns;
    r.latency_ms = d.latency_ms;
    r.infer_ms = d.reply->infer_ms;
    r.horizon = d.reply->chunk.horizon;
    r.first_used_step = std::max(d.step, now_step);
    records_.push_back(r);
  }
}

ExecutorCommand PolicyExecutor::command_at(TimeNs t_ns) {
  take_finished(t_ns);
  ExecutorCommand out;
  out.step_position =
      static_cast<double>(t_ns) * config_.policy_fps / static_cast<double>(kNsPerSecond);
  if (stopped_) {
    out.state = ExecutorState::Stopped;
    out.stop_reason = *stopped_;
    out.action = last_action_;
    return out;
  }
  const auto k = static_cast<std::int64_t>(std::floor(out.step_position));
  const double frac = out.step_position - static_cast<double>(k);
  schedule_.forget_before(k);
  const auto a = schedule_.action_at(k);
  if (!a) {
    out.state = ExecutorState::Holding;
    out.action = last_action_;
    return out;
  }
  out.state = ExecutorState::Running;
  out.action = *a;
  if (frac > 0.0) {
    if (const auto b = schedule_.action_at(k + 1))
      for (std::size_t j = 0; j < out.action.size(); ++j)
        out.action[j] += frac * ((*b)[j] - out.action[j]);
  }
  last_action_ = out.action;
  return out;
}

std::vector<InferenceRecord> PolicyExecutor::take_records() {
  std::vector<InferenceRecord> out;
  out.swap(records_);
  return out;
}

}  // namespace seedumi
