#include "drivers/policy/openpi_policy.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "drivers/policy/ws_transport.hpp"

namespace seedumi {

WsAddress parse_ws_uri(const std::string& uri) {
  const std::string scheme = "ws://";
  if (uri.rfind(scheme, 0) != 0)
    throw ConfigError("policy uri '" + uri + "': expected ws://HOST:PORT (wss is not supported)");
  const std::string rest = uri.substr(scheme.size());
  const std::string hostport = rest.substr(0, rest.find('/'));
  const auto colon = hostport.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == hostport.size())
    throw ConfigError("policy uri '" + uri + "': expected ws://HOST:PORT");
  WsAddress a{hostport.substr(0, colon), hostport.substr(colon + 1)};
  if (!std::all_of(a.port.begin(), a.port.end(), [](unsigned char c) { return std::isdigit(c); }))
    throw ConfigError("policy uri '" + uri + "': port '" + a.port + "' is not a number");
  return a;
}

bool openpi_healthy(const std::string& uri, std::chrono::milliseconds timeout) {
  const WsAddress a = parse_ws_uri(uri);
  try {
    const ws::HttpReply r = ws::http_get(a.host, a.port, "/healthz", timeout);
    std::string body = r.body;
    while (!body.empty() && std::isspace(static_cast<unsigned char>(body.back()))) body.pop_back();
    std::transform(body.begin(), body.end(), body.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    return r.status == 200 && body == "OK";
  } catch (const ws::TransportError&) {
    return false;
  }
}

OpenpiPolicy::OpenpiPolicy(OpenpiConfig config) : config_(std::move(config)) {
  parse_ws_uri(config_.uri);
  try {
    connection_ = ws::Connection::open(config_.uri, config_.connect_timeout);
  } catch (const ws::TransportError& e) {
    throw PolicyError(PolicyFailure::Disconnected, e.what());
  }
  const ws::Frame frame = receive_binary(config_.connect_timeout, PolicyFailure::Protocol,
                                         "metadata (sent on connect)");
  const openpi::Message m = openpi::read_message(frame.payload, "policy server metadata");
  server_metadata_ = m.fields;
  for (const auto& [k, a] : m.arrays)
    server_metadata_[k] = {{"__ndarray__", true}, {"dtype", a.dtype}, {"shape", a.shape}};
  metadata_.kind = "openpi";
  metadata_.policy_id = config_.uri;
  const auto text = [this](const char* key) {
    const auto it = server_metadata_.find(key);
    return it != server_metadata_.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  metadata_.backbone = text("backbone");
  metadata_.checkpoint_hash = text("checkpoint_hash");
  if (const auto it = server_metadata_.find("action_dim");
      it != server_metadata_.end() && it->is_number_unsigned())
    metadata_.action_width = it->get<std::size_t>();
  metadata_.raw_json = server_metadata_.dump();
}

OpenpiPolicy::~OpenpiPolicy() = default;

void OpenpiPolicy::interrupt() {
  connection_->abort("interrupted by the studio (the rollout was stopped)");
}

std::string OpenpiPolicy::pack_observation(const PolicyObservation& obs) {
  const ObservationSample& s = obs.sample;
  const std::size_t expected =
      static_cast<std::size_t>(s.image_width) * static_cast<std::size_t>(s.image_height) * 3;
  if (s.image_rgb.size() != expected)
    throw PolicyError(PolicyFailure::BadObservation,
                      "observation image has " + std::to_string(s.image_rgb.size()) +
                          " bytes, not " + std::to_string(expected) + " for " +
                          std::to_string(s.image_width) + "x" + std::to_string(s.image_height) +
                          " RGB");
  const std::size_t image_shape[] = {static_cast<std::size_t>(s.image_height),
                                     static_cast<std::size_t>(s.image_width), 3};
  writer_.array(config_.keys.image, "|u1", image_shape, s.image_rgb);
  const std::vector<double> state = s.state();
  const std::size_t state_shape[] = {state.size()};
  writer_.array_f32(config_.keys.state, state_shape, state);
  if (!obs.prompt.empty()) writer_.string(config_.keys.prompt, obs.prompt);
  return writer_.finish();
}

openpi::Message OpenpiPolicy::call(const std::string& packed) {
  try {
    connection_->send_binary(packed);
  } catch (const ws::TransportError& e) {
    throw PolicyError(PolicyFailure::Disconnected,
                      "policy server " + config_.uri + ": " + e.what());
  }
  const ws::Frame frame =
      receive_binary(config_.reply_timeout, PolicyFailure::Disconnected, "reply");
  return openpi::read_message(frame.payload, "policy server reply");
}

ws::Frame OpenpiPolicy::receive_binary(std::chrono::milliseconds timeout, PolicyFailure on_timeout,
                                       const std::string& waiting_for) {
  ws::Frame frame;
  const auto status = connection_->receive(frame, timeout);
  if (status == ws::ReceiveStatus::TimedOut)
    throw PolicyError(on_timeout, "policy server " + config_.uri + ": no " + waiting_for +
                                      " within " + std::to_string(timeout.count()) + " ms");
  if (status == ws::ReceiveStatus::Closed)
    throw PolicyError(PolicyFailure::Disconnected,
                      "policy server " + config_.uri + ": " + connection_->close_reason());
  // openpi's client: "we're expecting bytes; if the server sends a string, it's an error".
  if (frame.kind == ws::FrameKind::Text)
    throw PolicyError(PolicyFailure::ServerError,
                      "policy server " + config_.uri + " failed:\n" + frame.payload);
  return frame;
}

PolicyReply OpenpiPolicy::infer(const PolicyObservation& obs) {
  const openpi::Message m = call(pack_observation(obs));
  const openpi::NdArray* actions = m.array("actions");
  if (!actions)
    throw PolicyError(PolicyFailure::Protocol,
                      "policy server " + config_.uri + ": the reply has no 'actions' array");
  PolicyReply r;
  if (actions->shape.size() == 2) {
    r.chunk.horizon = actions->shape[0];
    r.chunk.width = actions->shape[1];
  } else if (actions->shape.size() == 1) {
    r.chunk.horizon = 1;
    r.chunk.width = actions->shape[0];
  } else {
    throw PolicyError(PolicyFailure::Protocol, "policy server " + config_.uri + ": 'actions' has " +
                                                   std::to_string(actions->shape.size()) +
                                                   " dimensions, expected (H, A)");
  }
  r.chunk.values = actions->to_doubles();
  if (r.chunk.horizon == 0 || r.chunk.width == 0)
    throw PolicyError(PolicyFailure::Protocol,
                      "policy server " + config_.uri + ": 'actions' is empty");
  if (!std::all_of(r.chunk.values.begin(), r.chunk.values.end(),
                   [](double v) { return std::isfinite(v); }))
    throw PolicyError(PolicyFailure::Protocol,
                      "policy server " + config_.uri + ": 'actions' holds NaN or Inf");
  r.infer_ms = std::nan("");
  if (const auto t = m.fields.find("server_timing"); t != m.fields.end() && t->is_object())
    if (const auto i = t->find("infer_ms"); i != t->end() && i->is_number())
      r.infer_ms = i->get<double>();
  return r;
}

}  // namespace seedumi
