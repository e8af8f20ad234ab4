#pragma once
// The openpi websocket policy client (how pi0.5 is served; openpi's
// src/openpi/serving/websocket_policy_server.py and
// packages/openpi-client/.../websocket_client_policy.py):
//   - on connect the server sends one binary msgpack map: its metadata;
//   - each request is a binary msgpack map (the observation, arrays encoded
//     as msgpack_numpy.hpp says); the reply is a binary map with "actions"
//     (H x A, or A for one step) and "server_timing" {"infer_ms", ...};
//   - a text frame is the server's traceback: the server failed, and closes
//     the connection (1011) after it;
//   - GET /healthz answers 200 OK.
// The observation keys are the policy config's (openpi has none of its own):
// OpenpiKeys maps them.
#include <chrono>
#include <memory>
#include <string>

#include "core/policy/policy.hpp"
#include "drivers/policy/msgpack_numpy.hpp"

namespace seedumi {

namespace ws {
class Connection;
struct Frame;
}  // namespace ws

struct OpenpiKeys {
  std::string image = "observation/image";  // uint8 (H, W, 3) RGB
  std::string state = "observation/state";  // float32 (state_width)
  std::string prompt = "prompt";            // str; left out when the prompt is empty
};

struct OpenpiConfig {
  std::string uri;  // ws://HOST:PORT
  OpenpiKeys keys;
  std::chrono::milliseconds connect_timeout{5000};
  // No reply within this: the server is taken as gone (Disconnected). The
  // executor holds the robot long before this; it only bounds a hung server.
  std::chrono::milliseconds reply_timeout{10000};
};

// HOST and PORT of "ws://HOST:PORT[/...]"; ConfigError for anything else.
struct WsAddress {
  std::string host;
  std::string port;
};
WsAddress parse_ws_uri(const std::string& uri);

// GET /healthz on the policy server: true for 200 with body "OK" (any case,
// trailing newline). Never throws for a server that is down: false.
bool openpi_healthy(const std::string& uri, std::chrono::milliseconds timeout);

class OpenpiPolicy final : public Policy {
 public:
  // Connects and reads the metadata. PolicyError(Disconnected) when the server
  // cannot be reached, PolicyError(Protocol) when its metadata is not a map.
  explicit OpenpiPolicy(OpenpiConfig config);
  ~OpenpiPolicy() override;

  const PolicyMetadata& metadata() const override { return metadata_; }
  const nlohmann::json& server_metadata() const { return server_metadata_; }
  PolicyReply infer(const PolicyObservation& observation) override;
  void reset() override {}
  void interrupt() override;

  // One raw request / reply: the packed map in, the decoded reply out, with
  // the protocol's error handling. For tests and the benchmark.
  openpi::Message call(const std::string& packed_request);
  // The observation as the request infer() sends.
  std::string pack_observation(const PolicyObservation& observation);

 private:
  // The next binary frame within `timeout`: a text frame is the server's error, a close is a
  // disconnect, and no frame is `on_timeout` with "no <waiting_for> within N ms".
  ws::Frame receive_binary(std::chrono::milliseconds timeout, PolicyFailure on_timeout,
                           const std::string& waiting_for);

  OpenpiConfig config_;
  std::unique_ptr<ws::Connection> connection_;
  PolicyMetadata metadata_;
  nlohmann::json server_metadata_;
  openpi::MapWriter writer_;
};

}  // namespace seedumi
