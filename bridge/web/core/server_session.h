#pragma once
// The server's connections (server.cc has the server): an HTTP session per accepted socket, which
// becomes a WebSocket session on an upgrade, over plain TCP (server_http.cc) or TLS
// (server_https.cc). The two are instantiated in separate files, so that a build compiles them
// side by side: together they were a third of the web bridge's compile time, in one unit.

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>

#include <atomic>
#include <cctype>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "web/protocol.h"
#include "web/server.h"

namespace devre::web {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace detail {

constexpr std::size_t kHttpLimit = 64 * 1024;
constexpr std::size_t kReadPiece = 64 * 1024;  // a WebSocket message is read this much at a time

using TlsStream = beast::ssl_stream<beast::tcp_stream>;

// A WebSocket connection, over plain TCP or TLS (WsSessionOn<Stream>), as the server's API sees it.
class WsSession {
 public:
  virtual ~WsSession() = default;
  virtual bool enqueue(std::string text, Server::Frame frame, bool droppable) = 0;
  virtual void request_close(const std::string& reason,
                             websocket::close_code code = websocket::close_code::policy_error) = 0;
};

// Starts a session on an accepted connection: server_http.cc, server_https.cc.
void start_http(tcp::socket socket, Server::Impl& impl);
void start_https(tcp::socket socket, Server::Impl& impl, net::ssl::context& tls);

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

namespace detail {

template <class Stream>
class WsSessionOn final : public WsSession, public std::enable_shared_from_this<WsSessionOn<Stream>> {
  using std::enable_shared_from_this<WsSessionOn<Stream>>::shared_from_this;
  using std::enable_shared_from_this<WsSessionOn<Stream>>::weak_from_this;

 public:
  WsSessionOn(Stream stream, Server::Impl& impl, ConnectionId id) : ws_(std::move(stream)), impl_(impl), id_(id) {}

  void run(http::request<http::string_body> request) {
    target_ = std::string(request.target());
    beast::error_code ec;
    const auto endpoint = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
    remote_ = ec ? "?" : endpoint.address().to_string();
    // Many small frames: Nagle's algorithm would hold them for the peer's delayed ACK (tens of ms).
    beast::get_lowest_layer(ws_).socket().set_option(tcp::no_delay(true), ec);
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, "devre-bridge");
    }));
    ws_.read_message_max(0);  // no limit in Beast: on_read() bounds messages
    ws_.async_accept(request, beast::bind_front_handler(&WsSessionOn::on_accept, shared_from_this()));
  }

  bool enqueue(std::string text, Server::Frame frame, bool droppable) override {
    const std::size_t size = frame ? frame->size() : text.size();
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_ || close_requested_) return false;
    if (droppable && queued_bytes_ + size > impl_.options.max_queue_bytes) return false;
    const bool is_text = frame == nullptr;
    queue_.push_back(Out{std::move(text), std::move(frame), is_text});
    queued_bytes_ += size;
    kick_locked();
    return true;
  }

  void request_close(const std::string& reason, websocket::close_code code) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_ || close_requested_) return;
    close_requested_ = true;
    close_code_ = code;
    close_reason_ = reason.substr(0, 120);  // a close frame's reason fits in 123 bytes
    kick_locked();
  }

 private:
  struct Out {
    std::string text;
    Server::Frame frame;
    bool is_text = false;
  };

  void kick_locked() {
    if (writing_) return;
    writing_ = true;
    net::post(ws_.get_executor(), beast::bind_front_handler(&WsSessionOn::write_next, shared_from_this()));
  }

  void on_accept(beast::error_code ec) {
    if (ec) return;  // the handshake failed; nothing was opened
    {
      std::lock_guard<std::mutex> lock(impl_.mutex);
      impl_.sessions[id_] = weak_from_this();
    }
    opened_ = true;
    impl_.handler.on_open(id_, target_, remote_);
    read();
  }

  // Messages are read in pieces and bounded here, not by Beast's read_message_max: Beast fails
  // the connection with a teardown that resets it while the peer is still sending, so the peer
  // never sees the close frame. Here an oversized message is read to its end and discarded, and
  // the connection is closed with 1009 after a proper closing handshake.
  void read() {
    ws_.async_read_some(buffer_, kReadPiece, beast::bind_front_handler(&WsSessionOn::on_read, shared_from_this()));
  }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      if (too_big_) finish(ServerHandler::Close::kTooBig, "a message larger than " + std::to_string(impl_.options.max_frame_bytes) + " bytes");
      else if (ec == websocket::error::closed) finish(ServerHandler::Close::kNormal, "");
      else finish(ServerHandler::Close::kError, ec.message());
      return;
    }
    if (oversized_ || buffer_.size() > impl_.options.max_frame_bytes) {
      oversized_ = true;
      buffer_.consume(buffer_.size());
    }
    if (!ws_.is_message_done()) {
      read();
      return;
    }
    if (oversized_) {
      oversized_ = false;
      too_big_ = true;
      request_close("message larger than " + std::to_string(impl_.options.max_frame_bytes) + " bytes",
                    websocket::close_code::too_big);
      read();  // until the peer's close frame ends it
      return;
    }
    if (ws_.got_text()) {
      impl_.handler.on_text(id_, beast::buffers_to_string(buffer_.data()));
    } else {
      const auto data = buffer_.data();
      std::vector<std::uint8_t> bytes(net::buffer_size(data));
      net::buffer_copy(net::buffer(bytes), data);
      impl_.handler.on_binary(id_, std::move(bytes));
    }
    buffer_.consume(buffer_.size());
    read();
  }

  void write_next() {
    net::const_buffer buffer;
    bool text = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (closed_) return;
      if (queue_.empty()) {
        writing_ = false;
        if (close_requested_ && !close_sent_) {
          close_sent_ = true;
          writing_ = true;
          ws_.async_close(websocket::close_reason(close_code_, close_reason_), [self = shared_from_this()](beast::error_code) {
            if (self->too_big_) self->finish(ServerHandler::Close::kTooBig, self->close_reason_);
            else self->finish(ServerHandler::Close::kNormal, "");
          });
        }
        return;
      }
      const Out& front = queue_.front();
      text = front.is_text;
      buffer = text ? net::buffer(front.text) : net::buffer(*front.frame);
    }
    ws_.text(text);
    ws_.async_write(buffer, beast::bind_front_handler(&WsSessionOn::on_write, shared_from_this()));
  }

  void on_write(beast::error_code ec, std::size_t) {
    if (ec) {
      finish(ServerHandler::Close::kError, ec.message());
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const Out& front = queue_.front();
      queued_bytes_ -= front.frame ? front.frame->size() : front.text.size();
      queue_.pop_front();
    }
    write_next();
  }

  void finish(ServerHandler::Close how, const std::string& why) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (closed_) return;
      closed_ = true;
      queue_.clear();
      queued_bytes_ = 0;
    }
    {
      std::lock_guard<std::mutex> lock(impl_.mutex);
      impl_.sessions.erase(id_);
    }
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
    if (opened_) impl_.handler.on_close(id_, how, why);
  }

  websocket::stream<Stream> ws_;
  Server::Impl& impl_;
  ConnectionId id_;
  std::string target_, remote_;
  beast::flat_buffer buffer_;
  std::mutex mutex_;
  std::deque<Out> queue_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false, closed_ = false, close_requested_ = false, close_sent_ = false, opened_ = false;
  std::string close_reason_;
  websocket::close_code close_code_ = websocket::close_code::policy_error;
  bool oversized_ = false;  // the message being read is over the limit (its rest is discarded)
  bool too_big_ = false;    // the connection is closing for that
};

template <class Stream>
class HttpSession : public std::enable_shared_from_this<HttpSession<Stream>> {
  using std::enable_shared_from_this<HttpSession<Stream>>::shared_from_this;

 public:
  HttpSession(tcp::socket socket, Server::Impl& impl) : stream_(std::move(socket)), impl_(impl) {}
  HttpSession(tcp::socket socket, Server::Impl& impl, net::ssl::context& tls)
      : stream_(std::move(socket), tls), impl_(impl) {}

  // Over TLS the handshake first, then the requests.
  void start() {
    if constexpr (std::is_same_v<Stream, TlsStream>) {
      beast::get_lowest_layer(stream_).expires_after(std::chrono::seconds(30));
      stream_.async_handshake(net::ssl::stream_base::server, [self = shared_from_this()](beast::error_code ec) {
        if (!ec) self->read();
      });
    } else {
      read();
    }
  }

  void read() {
    parser_.emplace();
    parser_->header_limit(kHttpLimit);
    parser_->body_limit(kHttpLimit);
    beast::get_lowest_layer(stream_).expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
  }

 private:
  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      beast::error_code ignored;
      beast::get_lowest_layer(stream_).socket().shutdown(tcp::socket::shutdown_both, ignored);
      return;
    }
    auto request = parser_->release();
    impl_.http_requests.fetch_add(1, std::memory_order_relaxed);
    if (websocket::is_upgrade(request)) {
      const std::string offered(request[http::field::sec_websocket_protocol]);
      if (offered.find(kSubprotocol) == std::string::npos) {
        reply(request, 400, "text/plain", std::string("a WebSocket here speaks the subprotocol ") + kSubprotocol + "\n");
        return;
      }
      beast::get_lowest_layer(stream_).expires_never();
      const ConnectionId id = impl_.next_id.fetch_add(1);
      std::make_shared<WsSessionOn<Stream>>(std::move(stream_), impl_, id)->run(std::move(request));
      return;
    }
    if (request.method() != http::verb::get && request.method() != http::verb::head) {
      reply(request, 405, "text/plain", "only GET\n");
      return;
    }
    const std::string target(request.target());
    if (target.rfind("/api/", 0) == 0) {
      std::optional<HttpResponse> r;
      try {
        r = impl_.handler.on_api(target);
      } catch (const std::exception& e) {
        r = HttpResponse{500, "text/plain", std::string(e.what()) + "\n"};
      }
      if (!r) reply(request, 404, "text/plain", "no such API path: " + target + "\n");
      else reply(request, r->status, r->content_type, std::move(r->body));
      return;
    }
    serve_file(request, target);
  }

  void serve_file(const http::request<http::string_body>& request, const std::string& target) {
    std::string path = target.substr(0, target.find_first_of("?#"));
    if (path.empty() || path.back() == '/') path += "index.html";
    if (impl_.options.www.empty() || path.find("..") != std::string::npos || path.find('\\') != std::string::npos) {
      reply(request, 404, "text/plain", "not found: " + path + "\n");
      return;
    }
    const std::filesystem::path file = impl_.options.www / path.substr(1);
    std::error_code fec;
    if (!std::filesystem::is_regular_file(file, fec)) {
      const bool page = path == "/index.html";
      reply(request, 404, "text/plain",
            page ? "the console's page is not built in " + impl_.options.www.string() +
                       " (deploy/setup.sh deps installs its npm packages, the build bundles it)\n"
                 : "not found: " + path + "\n");
      return;
    }
    std::ifstream in(file, std::ios::binary);
    std::ostringstream body;
    body << in.rdbuf();
    reply(request, 200, content_type_for(file), body.str());
  }

  void reply(const http::request<http::string_body>& request, int status, const std::string& type, std::string body) {
    auto res = std::make_shared<http::response<http::string_body>>(static_cast<http::status>(status), request.version());
    res->set(http::field::server, "devre-bridge");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->keep_alive(request.keep_alive());
    if (request.method() == http::verb::head) {
      res->content_length(body.size());
    } else {
      res->body() = std::move(body);
      res->prepare_payload();
    }
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      if (ec || !res->keep_alive()) {
        beast::error_code ignored;
        beast::get_lowest_layer(self->stream_).socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      self->read();
    });
  }

  Stream stream_;
  Server::Impl& impl_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};


}  // namespace detail
}  // namespace devre::web
