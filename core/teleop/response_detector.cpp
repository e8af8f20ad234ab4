#include "core/teleop/response_detector.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace seedumi {

void ResponseDetectorConfig::validate() const {
  if (!(still_band_rad > 0.0)) throw ConfigError("response detector: still_band_rad must be > 0");
  if (quiet_ns <= 0) throw ConfigError("response detector: quiet_ns must be > 0");
  if (!(onset_rad > still_band_rad))
    throw ConfigError("response detector: onset_rad must be > still_band_rad");
  if (!(response_rad > 0.0)) throw ConfigError("response detector: response_rad must be > 0");
  if (timeout_ns <= 0) throw ConfigError("response detector: timeout_ns must be > 0");
}

ResponseDetector::ResponseDetector(ResponseDetectorConfig config) : config_(config) {
  config_.validate();
}

void ResponseDetector::reset() {
  joints_ = {};
  has_encoder_ = false;
  command_to_response_.clear();
  sample_to_response_.clear();
  onsets_ = 0;
  timeouts_ = 0;
}

void ResponseDetector::reanchor(Joint& j) {
  j.probing = false;
  j.confirmed = false;
  j.responded = false;
  j.crossed = false;
  j.anchor_rad = j.last_command_rad;
  j.still_since_ns = j.last_command_ns;
}

void ResponseDetector::finish(Joint& j) {
  // A robot that moved before the command crossed moved for another reason (contact, noise).
  if (j.response_ns >= j.crossed_ns) {
    command_to_response_.add(j.response_ns - j.crossed_ns);
    sample_to_response_.add(j.response_ns - j.origin_ns);
  }
  reanchor(j);
}

void ResponseDetector::on_command(const JointVector& command_rad, TimeNs issued_ns,
                                  TimeNs origin_ns) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    Joint& j = joints_[i];
    const double c = command_rad[i];
    if (!std::isfinite(c)) continue;
    j.last_command_rad = c;
    j.last_command_ns = issued_ns;
    if (!j.has_anchor) {
      j.has_anchor = true;
      j.anchor_rad = c;
      j.still_since_ns = issued_ns;
      continue;
    }
    const double moved = std::abs(c - j.anchor_rad);
    if (j.probing) {
      if (issued_ns - j.issued_ns > config_.timeout_ns) {
        ++timeouts_;
        reanchor(j);
        continue;
      }
      if (!j.crossed && moved > config_.response_rad) {
        j.crossed = true;
        j.crossed_ns = issued_ns;
        j.origin_ns = origin_ns;
      }
      if (moved > config_.onset_rad) {
        j.confirmed = true;
        if (j.responded) finish(j);
      } else if (!j.confirmed && moved <= config_.still_band_rad) {
        // Back in the band before it became a motion: mapping noise, not an onset.
        j.probing = false;
        j.responded = false;
        j.crossed = false;
        --onsets_;
      }
      continue;
    }
    if (moved <= config_.still_band_rad) continue;
    if (has_encoder_ && issued_ns - j.still_since_ns >= config_.quiet_ns) {
      j.probing = true;
      j.confirmed = false;
      j.responded = false;
      j.crossed = false;
      j.issued_ns = issued_ns;
      j.baseline_rad = latest_position_rad_[i];
      if (moved > config_.response_rad) {  // a jump: the onset is its own crossing
        j.crossed = true;
        j.crossed_ns = issued_ns;
        j.origin_ns = origin_ns;
      }
      ++onsets_;
    } else {
      j.anchor_rad = c;  // moving: the anchor follows until the command settles
      j.still_since_ns = issued_ns;
    }
  }
}

void ResponseDetector::on_robot_position(const JointVector& position_rad, TimeNs host_ns) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    Joint& j = joints_[i];
    if (!j.probing || j.responded || host_ns <= j.issued_ns) continue;
    if (!std::isfinite(position_rad[i])) continue;
    if (host_ns - j.issued_ns > config_.timeout_ns) {
      ++timeouts_;
      reanchor(j);
      continue;
    }
    if (std::abs(position_rad[i] - j.baseline_rad) > config_.response_rad) {
      if (!j.crossed) {  // moved before the command did: not this command's response
        reanchor(j);
        --onsets_;
        continue;
      }
      j.responded = true;
      j.response_ns = host_ns;
      if (j.confirmed) finish(j);
    }
  }
  latest_position_rad_ = position_rad;
  has_encoder_ = true;
}

}  // namespace seedumi
