#pragma once
// A ReplayLauncher double over a real catalog: each step() "replays" the next
// human episode, recording a robot_replay episode and linking it, as the real
// launcher does, but at the pace the test chooses instead of the robot's.
#include <cstddef>
#include <string>
#include <vector>

#include "core/catalog/catalog.hpp"
#include "core/errors.hpp"
#include "widgets/browser/episode_backend.hpp"

namespace seedumi::test {

class FakeReplayLauncher final : public ReplayLauncher {
 public:
  explicit FakeReplayLauncher(Catalog& catalog, std::string mapping = "map-test-1")
      : catalog_(catalog), mapping_(std::move(mapping)) {}

  std::string active_mapping() const override { return mapping_; }
  void set_mapping(std::string mapping) { mapping_ = std::move(mapping); }

  void start(const std::vector<std::string>& human_uids, ProgressFn progress,
             FinishedFn finished) override {
    if (running_) throw ConfigError("a paired replay is already running");
    if (mapping_.empty()) throw ConfigError("no active mapping");
    for (const std::string& uid : human_uids) {
      const auto e = catalog_.get_episode(uid);
      if (!e || e->kind != EpisodeKind::HumanDemo) {
        throw ConfigError("episode '" + uid + "' is not a human demo");
      }
    }
    pending_ = human_uids;
    total_ = human_uids.size();
    done_.clear();
    progress_ = std::move(progress);
    finished_ = std::move(finished);
    running_ = true;
    cancel_requested_ = false;
    ++starts_;
    progress_({0, total_, 0.0, pending_.front(), ""});
  }

  void cancel() override {
    if (running_) cancel_requested_ = true;
  }
  bool running() const override { return running_; }

  // The robot finishes the episode in progress; then stops if cancelled.
  void step() {
    if (!running_) return;
    const std::string human = pending_.front();
    pending_.erase(pending_.begin());
    const EpisodeRecord source = *catalog_.get_episode(human);
    EpisodeRecord replay;
    replay.uid = "rp-" + human;
    replay.kind = EpisodeKind::RobotReplay;
    replay.task = source.task;
    replay.object = source.object;
    replay.mapping_uid = mapping_;
    replay.started_ns = source.started_ns + 3'600'000'000'000;  // an hour later
    catalog_.begin_episode(replay);
    catalog_.finish_episode(replay.uid, EpisodeStatus::Complete,
                            replay.started_ns + *source.ended_ns - source.started_ns,
                            "episodes/" + replay.uid);
    catalog_.link_replay(human, replay.uid, mapping_);
    done_.push_back(replay.uid);
    const bool last = pending_.empty() || cancel_requested_;
    progress_({done_.size(), total_, double(done_.size()) / double(total_),
               last ? "" : pending_.front(), replay.uid});
    if (last) finish(cancel_requested_ ? ReplayResult::Cancelled : ReplayResult::Finished);
  }

  // The robot faults: the batch ends with an error.
  void fail(const std::string& error) {
    if (running_) finish(ReplayResult::Failed, error);
  }

  bool cancel_requested() const { return cancel_requested_; }
  int starts() const { return starts_; }
  const std::vector<std::string>& pending() const { return pending_; }

 private:
  void finish(ReplayResult result, std::string error = {}) {
    running_ = false;
    finished_({result, done_, std::move(error)});
  }

  Catalog& catalog_;
  std::string mapping_;
  std::vector<std::string> pending_;
  std::vector<std::string> done_;
  std::size_t total_ = 0;
  ProgressFn progress_;
  FinishedFn finished_;
  bool running_ = false;
  bool cancel_requested_ = false;
  int starts_ = 0;
};

}  // namespace seedumi::test
