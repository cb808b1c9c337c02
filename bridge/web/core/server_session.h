#pragma once
// The server's state (server.cc has the server) and its connections (server_session.cc): an HTTP
// session per accepted socket, which becomes a WebSocket session on an upgrade. Both are written
// once, against AnyStream (any_stream.h), for plain TCP and TLS alike.

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl/context.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "any_stream.h"
#include "web/protocol.h"
#include "web/server.h"

namespace devre::web {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace detail {

// A WebSocket connection as the server's API sees it.
class WsSession {
 public:
  virtual ~WsSession() = default;
  virtual bool enqueue(std::string text, Server::Frame frame, bool droppable) = 0;
  virtual void request_close(const std::string& reason,
                             websocket::close_code code = websocket::close_code::policy_error) = 0;
};

// Starts the HTTP session of an accepted connection (after the TLS handshake, over TLS).
void start_session(AnyStream stream, Server::Impl& impl);

}  // namespace detail

struct Server::Impl {
  Impl(ServerOptions o, ServerHandler& h) : options(std::move(o)), handler(h) {}
  ServerOptions options;
  ServerHandler& handler;
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  mutable std::mutex mutex;
  std::map<ConnectionId, std::weak_ptr<detail::WsSession>> sessions;
  std::atomic<ConnectionId> next_id{1};
  std::atomic<bool> stopping{false};
  std::atomic<std::uint64_t> dropped{0}, http_requests{0};
  std::optional<net::ssl::context> tls;  // https and wss when the options name a certificate

  std::shared_ptr<detail::WsSession> find(ConnectionId id) const {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = sessions.find(id);
    return it == sessions.end() ? nullptr : it->second.lock();
  }
  void accept();
};

}  // namespace devre::web
