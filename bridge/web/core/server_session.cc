// The server's connections (server_session.h): the HTTP session of each accepted connection and,
// after an upgrade, its WebSocket session, over plain TCP or TLS alike (AnyStream).
#include "server_session.h"

#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace devre::web {

namespace http = beast::http;

namespace detail {
namespace {

constexpr std::size_t kHttpLimit = 64 * 1024;
constexpr std::size_t kReadPiece = 64 * 1024;  // a WebSocket message is read this much at a time

class WebSocketSession final : public WsSession, public std::enable_shared_from_this<WebSocketSession> {
 public:
  WebSocketSession(AnyStream stream, Server::Impl& impl, ConnectionId id) : ws_(std::move(stream)), impl_(impl), id_(id) {}

  void run(http::request<http::string_body> request) {
    target_ = std::string(request.target());
    beast::error_code ec;
    const auto endpoint = ws_.next_layer().tcp().socket().remote_endpoint(ec);
    remote_ = ec ? "?" : endpoint.address().to_string();
    // Many small frames: Nagle's algorithm would hold them for the peer's delayed ACK (tens of ms).
    ws_.next_layer().tcp().socket().set_option(tcp::no_delay(true), ec);
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, "devre-bridge");
    }));
    ws_.read_message_max(0);  // no limit in Beast: on_read() bounds messages
    ws_.async_accept(request, beast::bind_front_handler(&WebSocketSession::on_accept, shared_from_this()));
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
    net::post(ws_.get_executor(), beast::bind_front_handler(&WebSocketSession::write_next, shared_from_this()));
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
    ws_.async_read_some(buffer_, kReadPiece, beast::bind_front_handler(&WebSocketSession::on_read, shared_from_this()));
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
    ws_.async_write(buffer, beast::bind_front_handler(&WebSocketSession::on_write, shared_from_this()));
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
    ws_.next_layer().tcp().socket().close(ec);
    if (opened_) impl_.handler.on_close(id_, how, why);
  }

  websocket::stream<AnyStream> ws_;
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

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(AnyStream stream, Server::Impl& impl) : stream_(std::move(stream)), impl_(impl) {}

  // Over TLS the handshake first, then the requests.
  void start() {
    stream_.tcp().expires_after(std::chrono::seconds(30));
    stream_.async_handshake(DoneCompletion([self = shared_from_this()](beast::error_code ec) {
      if (!ec) self->read();
    }));
  }

  void read() {
    parser_.emplace();
    parser_->header_limit(kHttpLimit);
    parser_->body_limit(kHttpLimit);
    stream_.tcp().expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
  }

 private:
  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      beast::error_code ignored;
      stream_.tcp().socket().shutdown(tcp::socket::shutdown_both, ignored);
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
      stream_.tcp().expires_never();
      const ConnectionId id = impl_.next_id.fetch_add(1);
      std::make_shared<WebSocketSession>(std::move(stream_), impl_, id)->run(std::move(request));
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
        self->stream_.tcp().socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      self->read();
    });
  }

  AnyStream stream_;
  Server::Impl& impl_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};


}  // namespace

void start_session(AnyStream stream, Server::Impl& impl) {
  std::make_shared<HttpSession>(std::move(stream), impl)->start();
}

}  // namespace detail
}  // namespace devre::web
