// The TCP and TLS layers under a session (any_stream.h): the one unit that instantiates their
// operations, each on the erased handler types.
#include "any_stream.h"

#include <boost/asio/post.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <boost/beast/websocket/teardown.hpp>

namespace devre::web::detail {

namespace beast = boost::beast;
namespace net = boost::asio;

struct AnyStream::Tls {
  Tls(net::ip::tcp::socket socket, net::ssl::context& context) : stream(std::move(socket), context) {}
  beast::ssl_stream<beast::tcp_stream> stream;
};

AnyStream::AnyStream(net::ip::tcp::socket socket) : tcp_(std::make_unique<beast::tcp_stream>(std::move(socket))) {}

AnyStream::AnyStream(net::ip::tcp::socket socket, net::ssl::context& tls)
    : tls_(std::make_unique<Tls>(std::move(socket), tls)) {}

AnyStream::AnyStream(AnyStream&&) noexcept = default;
AnyStream& AnyStream::operator=(AnyStream&&) noexcept = default;
AnyStream::~AnyStream() = default;

beast::tcp_stream& AnyStream::tcp() noexcept { return tls_ ? tls_->stream.next_layer() : *tcp_; }

void AnyStream::async_handshake(DoneCompletion done) {
  if (tls_) {
    tls_->stream.async_handshake(net::ssl::stream_base::server, std::move(done));
  } else {
    net::post(get_executor(), [done = std::move(done)]() mutable { done(beast::error_code{}); });
  }
}

void AnyStream::start_read(IoCompletion done) {
  if (tls_) tls_->stream.async_read_some(read_buffers_, std::move(done));
  else tcp_->async_read_some(read_buffers_, std::move(done));
}

void AnyStream::start_write(IoCompletion done) {
  if (tls_) tls_->stream.async_write_some(write_buffers_, std::move(done));
  else tcp_->async_write_some(write_buffers_, std::move(done));
}

void AnyStream::start_teardown(beast::role_type role, DoneCompletion done) {
  using beast::websocket::async_teardown;
  if (tls_) async_teardown(role, tls_->stream, std::move(done));
  else async_teardown(role, *tcp_, std::move(done));
}

void teardown(beast::role_type role, AnyStream& stream, beast::error_code& ec) {
  using beast::websocket::teardown;
  if (stream.tls_) teardown(role, stream.tls_->stream, ec);
  else teardown(role, *stream.tcp_, ec);
}

void AnyStream::close() {
  beast::error_code ignored;
  tcp().socket().close(ignored);
}

}  // namespace devre::web::detail
