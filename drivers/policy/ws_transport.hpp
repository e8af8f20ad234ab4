#pragma once
// A blocking websocket client connection (RFC 6455, ws:// only) and a plain
// HTTP GET, for the openpi policy client. Implemented with websocketpp over
// standalone asio (docs/POLICY.md says why). websocketpp 0.8 does not compile
// as C++20 (template-id constructors), so ws_transport.cpp is built as C++17
// on its own: this header must stay C++17 and free of other studio headers.
#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace seedumi::ws {

// Connecting, sending or reading failed; the message says what and where.
struct TransportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class FrameKind : std::uint8_t { Binary = 1, Text };

struct Frame {
  FrameKind kind = FrameKind::Binary;
  std::string payload;
};

enum class ReceiveStatus : std::uint8_t {
  Received = 1,  // `out` holds the next frame
  TimedOut,      // nothing within the timeout; the connection is still open
  Closed,        // the peer closed or the connection broke: close_reason() says how
};

class Connection {
 public:
  // Connects and completes the handshake within `timeout`; TransportError otherwise.
  static std::unique_ptr<Connection> open(const std::string& uri,
                                          std::chrono::milliseconds timeout);
  virtual ~Connection() = default;
  virtual void send_binary(const std::string& payload) = 0;  // TransportError if closed
  virtual ReceiveStatus receive(Frame& out, std::chrono::milliseconds timeout) = 0;
  // "closed by the server with code 1011 (reason)", "connection lost (...)"; empty while open.
  virtual std::string close_reason() const = 0;
  // Any thread: closes the connection now; a receive() waiting returns Closed.
  virtual void abort(const std::string& reason) = 0;
};

struct HttpReply {
  int status = 0;
  std::string body;
};
// GET http://host:port/path; TransportError when it cannot connect or read a reply in time.
HttpReply http_get(const std::string& host, const std::string& port, const std::string& path,
                   std::chrono::milliseconds timeout);

}  // namespace seedumi::ws
