#pragma once
// The bridge's network side: one TCP port that serves the console's files over HTTP, answers
// the handler's API paths (/api/...), and upgrades WebSocket requests that offer the Foxglove
// subprotocol. Boost.Beast on one I/O thread of its own; no DDS here. With a certificate in the
// options everything is over TLS (https and wss) and nothing in clear is accepted.
//
// The handler's callbacks run on the I/O thread and must return quickly (the console component
// queues what arrives and wakes its own thread). send_*() may be called from any thread.
//
// Bounds, so that no client can hurt the others or the bus:
//   incoming  a WebSocket message larger than max_frame_bytes closes that connection (1009,
//             "message too big"); an HTTP request header or body over 64 KiB is refused
//   outgoing  per connection at most max_queue_bytes wait to be sent; beyond that, data frames
//             (droppable) are dropped and counted, a slow client never blocks the bus side

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace devre::web {

struct ServerOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8765;                   // 0: any free port (port() says which)
  std::filesystem::path www;                   // static files; "" serves none
  std::size_t max_frame_bytes = 1 << 20;       // incoming WebSocket message limit
  std::size_t max_queue_bytes = 16u << 20;     // outgoing bytes waiting per connection
  // https and wss (TLS 1.2 or later) with this certificate chain and key (PEM); both empty: plain
  std::filesystem::path tls_cert;
  std::filesystem::path tls_key;
  bool tls() const { return !tls_cert.empty(); }
};

using ConnectionId = std::uint64_t;

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
};

class ServerHandler {
 public:
  virtual ~ServerHandler() = default;
  // A WebSocket connection is open. `target` is the request target (path and query), `remote`
  // the peer's address.
  virtual void on_open(ConnectionId id, const std::string& target, const std::string& remote) = 0;
  virtual void on_text(ConnectionId id, std::string text) = 0;
  virtual void on_binary(ConnectionId id, std::vector<std::uint8_t> data) = 0;
  // The connection is gone: closed by either side, a message over max_frame_bytes (the server
  // closed it with 1009), or a network error (`why` says which).
  enum class Close { kNormal, kTooBig, kError };
  virtual void on_close(ConnectionId id, Close how, const std::string& why) = 0;
  // GET of a path under /api/ (target with its query); nullopt answers 404.
  virtual std::optional<HttpResponse> on_api(const std::string& target) = 0;
};

class Server {
 public:
  // Binds and listens at once; throws std::runtime_error "cannot listen on ADDR:PORT: why".
  Server(ServerOptions options, ServerHandler& handler);
  ~Server();  // closes every connection and joins the I/O thread
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  std::uint16_t port() const { return port_; }
  const std::string& address() const { return options_.address; }

  using Frame = std::shared_ptr<const std::vector<std::uint8_t>>;
  // Queues a text frame (never dropped). False if the connection is gone.
  bool send_text(ConnectionId id, std::string text);
  // Queues a binary frame; one Frame may go to many connections. A droppable frame is dropped
  // (false) when the connection's queue is full.
  bool send_binary(ConnectionId id, Frame frame, bool droppable = true);
  // Sends a close frame with `reason` after what is queued.
  void close(ConnectionId id, const std::string& reason);

  std::size_t connections() const;
  // Data frames dropped because a client read too slowly; HTTP requests served.
  std::uint64_t dropped_frames() const;
  std::uint64_t http_requests() const;

  struct Impl;

 private:
  ServerOptions options_;
  std::unique_ptr<Impl> impl_;
  std::uint16_t port_ = 0;
  std::thread io_thread_;
};

// The MIME type the console's files are served with.
std::string content_type_for(const std::filesystem::path& file);

// True for 127.0.0.0/8, ::1 and "localhost".
bool is_loopback(const std::string& address);

// The value of `key` in a request target's query ("/?token=abc&x=1" -> "abc"), percent-decoded;
// nullopt if absent.
std::optional<std::string> query_value(const std::string& target, const std::string& key);

}  // namespace devre::web
