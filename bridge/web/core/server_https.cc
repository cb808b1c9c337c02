// The server's sessions over TLS (server_session.h).
#include "server_session.h"

namespace devre::web::detail {

void start_https(tcp::socket socket, Server::Impl& impl, net::ssl::context& tls) {
  std::make_shared<HttpSession<TlsStream>>(std::move(socket), impl, tls)->start();
}

}  // namespace devre::web::detail
