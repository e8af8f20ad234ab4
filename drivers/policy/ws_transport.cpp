// C++17 on purpose: see ws_transport.hpp.
#include "drivers/policy/ws_transport.hpp"

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

namespace seedumi::ws {
namespace {

using Client = websocketpp::client<websocketpp::config::asio_client>;
// How long a failed send waits for a closing connection to report its close code.
constexpr std::chrono::milliseconds kCloseGrace{500};

class WsppConnection final : public Connection {
 public:
  WsppConnection() {
    client_.clear_access_channels(websocketpp::log::alevel::all);
    client_.clear_error_channels(websocketpp::log::elevel::all);
    client_.init_asio();
    // openpi's server sends unlimited frames (224x224 images go the other way, but
    // a long chunk or big metadata must not be cut off).
    client_.set_max_message_size(std::size_t{1} << 30);
  }

  void connect(const std::string& uri, std::chrono::milliseconds timeout) {
    websocketpp::lib::error_code ec;
    Client::connection_ptr con = client_.get_connection(uri, ec);
    if (ec) throw TransportError("policy server " + uri + ": " + ec.message());
    con->set_open_handshake_timeout(static_cast<long>(timeout.count()));
    con->set_open_handler([this](websocketpp::connection_hdl) { set_state(State::Open, ""); });
    con->set_fail_handler([this, uri](websocketpp::connection_hdl h) {
      const auto c = client_.get_con_from_hdl(h);
      set_state(State::Closed, "cannot connect to " + uri + ": " + c->get_ec().message());
    });
    con->set_close_handler([this](websocketpp::connection_hdl h) {
      const auto c = client_.get_con_from_hdl(h);
      std::string why =
          "closed by the server with code " + std::to_string(c->get_remote_close_code());
      if (!c->get_remote_close_reason().empty()) why += " (" + c->get_remote_close_reason() + ")";
      set_state(State::Closed, why);
    });
    con->set_message_handler([this](websocketpp::connection_hdl, Client::message_ptr msg) {
      Frame f;
      f.kind = msg->get_opcode() == websocketpp::frame::opcode::text ? FrameKind::Text
                                                                     : FrameKind::Binary;
      f.payload = std::move(msg->get_raw_payload());
      {
        std::lock_guard<std::mutex> lock(mutex_);
        frames_.push_back(std::move(f));
      }
      cv_.notify_all();
    });
    hdl_ = con->get_handle();
    client_.connect(con);
    io_ = std::thread([this] { client_.run(); });
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, timeout + std::chrono::milliseconds(100),
                      [this] { return state_ != State::Connecting; })) {
      lock.unlock();
      throw TransportError("policy server " + uri + ": no handshake within " +
                           std::to_string(timeout.count()) + " ms");
    }
    if (state_ != State::Open) throw TransportError(reason_);
  }

  ~WsppConnection() override {
    bool open = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      open = state_ == State::Open;
    }
    if (open) {
      websocketpp::lib::error_code ec;
      client_.close(hdl_, websocketpp::close::status::normal, "client done", ec);
    }
    // The close handshake gets a moment; then the loop is stopped regardless.
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, std::chrono::milliseconds(500), [this] { return state_ != State::Open; });
    lock.unlock();
    client_.stop();
    if (io_.joinable()) io_.join();
  }

  void send_binary(const std::string& payload) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (state_ != State::Open) throw TransportError("policy server connection " + reason_);
    }
    websocketpp::lib::error_code ec;
    client_.send(hdl_, payload, websocketpp::frame::opcode::binary, ec);
    if (ec) {
      // A server that just closed (after an error frame, say) leaves the connection closing
      // for a moment before its close handler records the code: wait for that, so the error
      // names the server's close code rather than websocketpp's "invalid state".
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait_for(lock, kCloseGrace, [this] { return state_ == State::Closed; });
      if (state_ == State::Closed) throw TransportError("policy server connection " + reason_);
      throw TransportError("sending to the policy server: " + ec.message());
    }
  }

  ReceiveStatus receive(Frame& out, std::chrono::milliseconds timeout) override {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [this] { return !frames_.empty() || state_ == State::Closed; });
    // Frames that arrived before the close are still delivered (the error text first).
    if (!frames_.empty()) {
      out = std::move(frames_.front());
      frames_.pop_front();
      return ReceiveStatus::Received;
    }
    return state_ == State::Closed ? ReceiveStatus::Closed : ReceiveStatus::TimedOut;
  }

  void abort(const std::string& reason) override {
    set_state(State::Closed, reason);
    websocketpp::lib::error_code ec;
    client_.close(hdl_, websocketpp::close::status::going_away, reason, ec);
  }

  std::string close_reason() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    return state_ == State::Closed ? reason_ : std::string();
  }

 private:
  enum class State { Connecting, Open, Closed };
  void set_state(State s, const std::string& reason) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (state_ == State::Closed) return;
      state_ = s;
      if (!reason.empty()) reason_ = reason;
    }
    cv_.notify_all();
  }

  Client client_;
  websocketpp::connection_hdl hdl_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  State state_ = State::Connecting;
  std::string reason_ = "is not open";
  std::deque<Frame> frames_;
  std::thread io_;
};

}  // namespace

std::unique_ptr<Connection> Connection::open(const std::string& uri,
                                             std::chrono::milliseconds timeout) {
  auto c = std::make_unique<WsppConnection>();
  c->connect(uri, timeout);
  return c;
}

HttpReply http_get(const std::string& host, const std::string& port, const std::string& path,
                   std::chrono::milliseconds timeout) {
  asio::io_context io;
  asio::ip::tcp::socket socket(io);
  asio::ip::tcp::resolver resolver(io);
  asio::error_code ec;
  std::string response;
  asio::steady_timer timer(io, timeout);
  bool timed_out = false;
  timer.async_wait([&](const asio::error_code& e) {
    if (!e) {
      timed_out = true;
      socket.close();
    }
  });
  const std::string where = "http://" + host + ":" + port + path;
  const auto endpoints = resolver.resolve(host, port, ec);
  if (ec) throw TransportError(where + ": " + ec.message());
  const std::string request =
      "GET " + path + " HTTP/1.1\r\nHost: " + host + "\r\nConnection: close\r\n\r\n";
  std::array<char, 4096> buf{};
  std::function<void(const asio::error_code&, std::size_t)> on_read = [&](const asio::error_code& e,
                                                                          std::size_t n) {
    response.append(buf.data(), n);
    if (e) {
      if (e != asio::error::eof) ec = e;
      timer.cancel();
      return;
    }
    socket.async_read_some(asio::buffer(buf), on_read);
  };
  asio::async_connect(socket, endpoints, [&](const asio::error_code& e, const auto&) {
    if (e) {
      ec = e;
      timer.cancel();
      return;
    }
    asio::async_write(socket, asio::buffer(request), [&](const asio::error_code& w, std::size_t) {
      if (w) {
        ec = w;
        timer.cancel();
        return;
      }
      socket.async_read_some(asio::buffer(buf), on_read);
    });
  });
  io.run();
  if (timed_out)
    throw TransportError(where + ": no reply within " + std::to_string(timeout.count()) + " ms");
  if (ec) throw TransportError(where + ": " + ec.message());
  HttpReply reply;
  // "HTTP/1.1 200 OK\r\n...\r\n\r\nbody"
  const auto sp = response.find(' ');
  if (response.rfind("HTTP/", 0) != 0 || sp == std::string::npos)
    throw TransportError(where + ": not an HTTP reply");
  reply.status = std::atoi(response.c_str() + sp + 1);
  const auto body = response.find("\r\n\r\n");
  if (body != std::string::npos) reply.body = response.substr(body + 4);
  return reply;
}

}  // namespace seedumi::ws
