// The server (web/server.h): its acceptor, TLS context and I/O thread; the connections are
// server_session.cc.
#include "server_session.h"

#include <boost/asio/post.hpp>

#include <chrono>
#include <thread>
#include <vector>

namespace devre::web {

void Server::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (stopping.load()) return;
    if (!ec && tls) {
      detail::start_session(detail::AnyStream(std::move(socket), *tls), *this);
    } else if (!ec) {
      detail::start_session(detail::AnyStream(std::move(socket)), *this);
    }
    accept();
  });
}

Server::Server(ServerOptions options, ServerHandler& handler) : options_(std::move(options)) {
  impl_ = std::make_unique<Impl>(options_, handler);
  if (!options_.tls_cert.empty() || !options_.tls_key.empty()) {
    if (options_.tls_cert.empty() || options_.tls_key.empty()) {
      throw std::runtime_error("TLS needs both a certificate and its key (--tls-cert and --tls-key)");
    }
    auto& tls = impl_->tls.emplace(net::ssl::context::tls_server);
    tls.set_options(net::ssl::context::default_workarounds | net::ssl::context::no_sslv2 | net::ssl::context::no_sslv3 |
                    net::ssl::context::no_tlsv1 | net::ssl::context::no_tlsv1_1);
    try {
      tls.use_certificate_chain_file(options_.tls_cert.string());
    } catch (const std::exception& e) {
      throw std::runtime_error("cannot load the TLS certificate " + options_.tls_cert.string() + ": " + e.what());
    }
    try {
      tls.use_private_key_file(options_.tls_key.string(), net::ssl::context::pem);
    } catch (const std::exception& e) {
      throw std::runtime_error("cannot load the TLS key " + options_.tls_key.string() + ": " + e.what());
    }
  }
  const std::string where = options_.address + ":" + std::to_string(options_.port);
  try {
    const std::string host = options_.address == "localhost" ? "127.0.0.1" : options_.address;
    const tcp::endpoint endpoint(net::ip::make_address(host), options_.port);
    impl_->acceptor.open(endpoint.protocol());
    impl_->acceptor.set_option(net::socket_base::reuse_address(true));
    impl_->acceptor.bind(endpoint);
    impl_->acceptor.listen(net::socket_base::max_listen_connections);
    port_ = impl_->acceptor.local_endpoint().port();
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot listen on " + where + ": " + e.what());
  }
  impl_->accept();
  io_thread_ = std::thread([this] { impl_->ioc.run(); });
}

Server::~Server() {
  impl_->stopping = true;
  net::post(impl_->ioc, [this] {
    beast::error_code ec;
    impl_->acceptor.close(ec);
  });
  std::vector<std::shared_ptr<detail::WsSession>> open;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    for (auto& [id, weak] : impl_->sessions) {
      if (auto s = weak.lock()) open.push_back(s);
    }
  }
  for (auto& s : open) s->request_close("server shutting down", websocket::close_code::going_away);
  open.clear();
  // Close frames out, within a second; then whatever is left is cut.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (connections() > 0 && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  impl_->ioc.stop();
  if (io_thread_.joinable()) io_thread_.join();
}

std::uint64_t Server::dropped_frames() const { return impl_->dropped.load(); }
std::uint64_t Server::http_requests() const { return impl_->http_requests.load(); }

bool Server::send_text(ConnectionId id, std::string text) {
  auto s = impl_->find(id);
  return s && s->enqueue(std::move(text), nullptr, false);
}

bool Server::send_binary(ConnectionId id, Frame frame, bool droppable) {
  auto s = impl_->find(id);
  if (!s) return false;
  if (s->enqueue({}, std::move(frame), droppable)) return true;
  impl_->dropped.fetch_add(1, std::memory_order_relaxed);
  return false;
}

void Server::close(ConnectionId id, const std::string& reason) {
  if (auto s = impl_->find(id)) s->request_close(reason);
}

std::size_t Server::connections() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->sessions.size();
}

}  // namespace devre::web
