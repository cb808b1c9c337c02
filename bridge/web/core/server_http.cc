// The server's sessions over plain TCP (server_session.h).
#include "server_session.h"

namespace devre::web::detail {

void start_http(tcp::socket socket, Server::Impl& impl) {
  std::make_shared<HttpSession<beast::tcp_stream>>(std::move(socket), impl)->start();
}

}  // namespace devre::web::detail
