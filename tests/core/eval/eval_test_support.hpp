#pragma once
// A small valid campaign definition for the core/eval tests, and rollout
// episodes filed straight into a catalog.
#include <string>

#include "core/catalog/catalog.hpp"
#include "core/eval/campaign.hpp"

namespace seedumi::eval_test {

inline constexpr TimeNs kT0 = 1'797'051'012'123'000'000;  // 2026-12-12T04:50:12.123Z

// 2 tasks x 1 backbone x 2 conditions (T, P+), 3 rollouts a cell.
inline std::string campaign_json(const std::string& name = "c1") {
  return R"({"name": ")" + name + R"(",
    "tasks": ["ball_throwing", "air_freshener_spray"],
    "backbones": ["act"],
    "conditions": [{"condition": "T"}, {"condition": "P+", "mapping": "map-1"}],
    "rollouts_per_cell": 3, "seed": 7, "duration_s": 1.5,
    "cells": [
      {"task": "ball_throwing", "backbone": "act", "condition": "T", "policy": "replay:ep-a"},
      {"task": "ball_throwing", "backbone": "act", "condition": "P+", "policy": "p.pt",
       "dataset": "ds"},
      {"task": "air_freshener_spray", "backbone": "act", "condition": "P+",
       "policy": "ws://127.0.0.1:8000"},
      {"task": "air_freshener_spray", "backbone": "act", "condition": "T", "policy": "replay:ep-b"}
    ]})";
}

// A rollout episode, index-th of the test, finished with `status`.
inline std::string add_rollout(Catalog& c, int index, const std::string& task,
                               EpisodeStatus status = EpisodeStatus::Complete) {
  EpisodeRecord e;
  e.uid = make_episode_uid(kT0 + index * kNsPerSecond, static_cast<std::uint32_t>(index));
  e.kind = EpisodeKind::Rollout;
  e.task = task;
  e.started_ns = kT0 + index * 10 * kNsPerSecond;
  c.begin_episode(e);
  if (status != EpisodeStatus::Recording)
    c.finish_episode(e.uid, status, e.started_ns + 2 * kNsPerSecond, "sessions/s/" + e.uid);
  return e.uid;
}

}  // namespace seedumi::eval_test
