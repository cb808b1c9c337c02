#pragma once
// A connection's byte stream, over plain TCP or over TLS, as one type. The HTTP and WebSocket
// sessions (server_session.cc) are written against it, so Beast's protocol operations are
// instantiated once instead of once per transport: the two instantiations were a quarter of the
// devre executable's code and its longest compile. What differs, the read, the write, the TLS
// handshake and the WebSocket teardown, is dispatched at run time in any_stream.cc, which alone
// instantiates the TCP and the TLS layers' operations, on one handler type each (Completion).
//
// It is an Asio AsyncStream (async_read_some, async_write_some, get_executor), with the hooks a
// beast::websocket::stream asks of its next layer (teardown, async_teardown, beast_close_socket).
// Each operation allocates its erased handler (a few hundred bytes): the console's rates make
// that nothing. At most one read and one write are outstanding at a time, as Asio's streams
// require of their callers.

#include <boost/asio/async_result.hpp>
#include <boost/asio/buffer.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/core/role.hpp>
#include <boost/beast/core/tcp_stream.hpp>

#include <cstddef>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace boost::asio::ssl {
class context;
}

namespace devre::web::detail {

// A completion handler of signature void(Args...), whatever its type: moved onto the heap.
template <class... Args>
class Completion {
 public:
  template <class Handler, class = std::enable_if_t<!std::is_same_v<std::decay_t<Handler>, Completion>>>
  explicit Completion(Handler&& handler)
      : box_(std::make_unique<Box<std::decay_t<Handler>>>(std::forward<Handler>(handler))) {}

  // Invokes the handler once; the box is freed when the handler returns.
  void operator()(Args... args) {
    std::unique_ptr<Base> box = std::move(box_);
    box->call(std::move(args)...);
  }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual void call(Args... args) = 0;
  };
  template <class Handler>
  struct Box final : Base {
    template <class H>
    explicit Box(H&& h) : handler(std::forward<H>(h)) {}
    void call(Args... args) override {
      Handler local(std::move(handler));
      local(std::move(args)...);
    }
    Handler handler;
  };
  std::unique_ptr<Base> box_;
};

using IoCompletion = Completion<boost::beast::error_code, std::size_t>;
using DoneCompletion = Completion<boost::beast::error_code>;

class AnyStream {
 public:
  using executor_type = boost::beast::tcp_stream::executor_type;

  explicit AnyStream(boost::asio::ip::tcp::socket socket);                                // plain TCP
  AnyStream(boost::asio::ip::tcp::socket socket, boost::asio::ssl::context& tls);         // TLS
  AnyStream(AnyStream&&) noexcept;
  AnyStream& operator=(AnyStream&&) noexcept;
  ~AnyStream();

  bool is_tls() const noexcept { return tls_ != nullptr; }
  executor_type get_executor() noexcept { return tcp().get_executor(); }
  // The lowest layer: the socket and the timeouts of the reads and writes on it.
  boost::beast::tcp_stream& tcp() noexcept;

  // The server's side of the TLS handshake; over plain TCP it completes at once, with no error.
  void async_handshake(DoneCompletion done);

  template <class MutableBuffers, class ReadHandler>
  auto async_read_some(const MutableBuffers& buffers, ReadHandler&& handler) {
    return boost::asio::async_initiate<ReadHandler, void(boost::beast::error_code, std::size_t)>(
        [this, &buffers](auto&& h) {
          read_buffers_.assign(boost::asio::buffer_sequence_begin(buffers), boost::asio::buffer_sequence_end(buffers));
          start_read(IoCompletion(std::forward<decltype(h)>(h)));
        },
        handler);
  }

  template <class ConstBuffers, class WriteHandler>
  auto async_write_some(const ConstBuffers& buffers, WriteHandler&& handler) {
    return boost::asio::async_initiate<WriteHandler, void(boost::beast::error_code, std::size_t)>(
        [this, &buffers](auto&& h) {
          write_buffers_.assign(boost::asio::buffer_sequence_begin(buffers), boost::asio::buffer_sequence_end(buffers));
          start_write(IoCompletion(std::forward<decltype(h)>(h)));
        },
        handler);
  }

  // The WebSocket closing handshake's last step (RFC 6455 7.1.1), found by beast::websocket::stream.
  friend void teardown(boost::beast::role_type role, AnyStream& stream, boost::beast::error_code& ec);
  template <class TeardownHandler>
  friend void async_teardown(boost::beast::role_type role, AnyStream& stream, TeardownHandler&& handler) {
    stream.start_teardown(role, DoneCompletion(std::forward<TeardownHandler>(handler)));
  }
  // What a WebSocket's timeout does: close the socket.
  friend void beast_close_socket(AnyStream& stream) { stream.close(); }

 private:
  struct Tls;
  void start_read(IoCompletion done);
  void start_write(IoCompletion done);
  void start_teardown(boost::beast::role_type role, DoneCompletion done);
  void close();

  std::unique_ptr<boost::beast::tcp_stream> tcp_;  // plain TCP
  std::unique_ptr<Tls> tls_;                       // or TLS, over its own tcp_stream
  std::vector<boost::asio::mutable_buffer> read_buffers_;
  std::vector<boost::asio::const_buffer> write_buffers_;
};

}  // namespace devre::web::detail
