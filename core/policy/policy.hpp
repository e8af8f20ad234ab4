#pragma once
// The one policy interface of the studio: an observation in (built by the
// export's ObservationBuilder, so a policy sees at rollout exactly what it was
// trained on), an action chunk out (H steps x A values, the sample contract's
// action layout), metadata, reset. Implementations: the openpi websocket
// client (drivers/policy), the in-process TorchScript policy (core/learn) and
// the replay policy (core/policy/replay_policy.hpp). docs/POLICY.md.
//
// infer() blocks for as long as the policy needs; the rollout calls it off the
// control thread (InferenceWorker), never from the loop that commands the hand.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.hpp"
#include "core/export/sample_contract.hpp"

namespace seedumi {

struct PolicyObservation {
  std::int64_t step = 0;  // k: the policy tick this observation belongs to (0 at policy start)
  ObservationSample sample;
  std::string prompt;  // the task in words, for language-conditioned policies (pi0.5)
};

// horizon x width values, row-major: row i is the action for step start + i.
struct ActionChunk {
  std::size_t horizon = 0;
  std::size_t width = 0;
  std::vector<double> values;
  std::span<const double> row(std::size_t i) const {
    return std::span<const double>(values).subspan(i * width, width);
  }
};

struct PolicyReply {
  ActionChunk chunk;
  // The policy's own inference time as it reports it (openpi: server_timing.infer_ms;
  // in-process policies: measured around the forward pass). NaN when unknown.
  double infer_ms = 0.0;
};

struct PolicyMetadata {
  std::string kind;             // "openpi", "torchscript", "replay"
  std::string policy_id;        // the endpoint, file or episode uid
  std::string checkpoint_hash;  // sha256 of the file; the server's own id for openpi, if it says
  std::string backbone;         // "act", "dp", "pi05", "replay", or what the server's metadata says
  std::size_t action_width = 0;  // 0 when the policy does not say before the first chunk
  std::string raw_json;          // everything the policy reported, as JSON, for the episode header
};

enum class PolicyFailure : std::uint8_t {
  Disconnected = 1,  // the server went away or never answered: the rollout stops
  ServerError,       // the server sent an error (openpi: a text frame with its traceback)
  Protocol,          // a reply that is not what the protocol says
  BadObservation,    // the policy refuses this observation (wrong sizes)
};
std::string_view policy_failure_name(PolicyFailure failure);

struct PolicyError : Error {
  PolicyError(PolicyFailure failure_kind, const std::string& what)
      : Error(what), failure(failure_kind) {}
  PolicyFailure failure;
};

class Policy {
 public:
  virtual ~Policy() = default;
  virtual const PolicyMetadata& metadata() const = 0;
  // Throws PolicyError.
  virtual PolicyReply infer(const PolicyObservation& observation) = 0;
  // A new episode begins: forget any state kept between calls.
  virtual void reset() = 0;
  // Any thread: makes an infer() in progress end soon with PolicyError(Disconnected), for a
  // rollout that is being stopped while a server hangs. The policy may be unusable afterwards
  // (openpi: the connection is closed). Default: nothing (in-process policies return soon).
  virtual void interrupt() {}
};

}  // namespace seedumi
