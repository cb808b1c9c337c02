// The web bridge's core without DDS: the Foxglove protocol's parsing of client input (every kind
// of bad input is a ProtocolError naming what is wrong), the server frames byte by byte, and the
// HTTP side of the real server on a free port (files, API paths, path traversal, the subprotocol
// a WebSocket must offer).
#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "eventually.h"
#include "web/protocol.h"
#include "web/server.h"

namespace devre::web {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
using tcp = net::ip::tcp;

std::string field_of(const std::string& text) {
  try {
    parse_client_text(text);
  } catch (const ProtocolError& e) {
    return e.field();
  }
  return "(accepted)";
}

TEST(Protocol, ParsesTheClientOperations) {
  auto s = std::get<Subscribe>(parse_client_text(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":7,"channelId":4294967295}]})"));
  ASSERT_EQ(s.subscriptions.size(), 2u);
  EXPECT_EQ(s.subscriptions[0], std::make_pair(0u, 3u));
  EXPECT_EQ(s.subscriptions[1], std::make_pair(7u, 4294967295u));
  auto u = std::get<Unsubscribe>(parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[0,7]})"));
  EXPECT_EQ(u.subscription_ids, (std::vector<std::uint32_t>{0, 7}));
  auto a = std::get<ClientAdvertise>(parse_client_text(
      R"({"op":"advertise","channels":[{"id":2,"topic":"demo/teleop","encoding":"cdr","schemaName":"devre::control::Teleop"}]})"));
  ASSERT_EQ(a.channels.size(), 1u);
  EXPECT_EQ(a.channels[0].id, 2u);
  EXPECT_EQ(a.channels[0].topic, "demo/teleop");
  EXPECT_EQ(a.channels[0].schema_name, "devre::control::Teleop");
  auto ua = std::get<ClientUnadvertise>(parse_client_text(R"({"op":"unadvertise","channelIds":[2]})"));
  EXPECT_EQ(ua.channel_ids, (std::vector<std::uint32_t>{2}));
}

TEST(Protocol, EveryKindOfBadTextNamesWhatIsWrong) {
  EXPECT_EQ(field_of("{not json"), "message");
  EXPECT_EQ(field_of("[1,2]"), "message");
  EXPECT_EQ(field_of("{}"), "op");
  EXPECT_EQ(field_of(R"({"op":5})"), "op");
  EXPECT_EQ(field_of(R"({"op":"fly"})"), "op");
  EXPECT_EQ(field_of(R"({"op":"getParameters","parameterNames":[]})"), "op");
  EXPECT_EQ(field_of(R"({"op":"subscribe"})"), "subscriptions");
  EXPECT_EQ(field_of(R"({"op":"subscribe","subscriptions":{}})"), "subscriptions");
  EXPECT_EQ(field_of(R"({"op":"subscribe","subscriptions":[3]})"), "subscriptions[0]");
  EXPECT_EQ(field_of(R"({"op":"subscribe","subscriptions":[{"id":1}]})"), "subscriptions[0].channelId");
  EXPECT_EQ(field_of(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})"), "subscriptions[0].id");
  EXPECT_EQ(field_of(R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})"), "subscriptions[0].id");
  EXPECT_EQ(field_of(R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})"), "subscriptions[0].id");
  EXPECT_EQ(field_of(R"({"op":"unsubscribe","subscriptionIds":["a"]})"), "subscriptionIds[0]");
  EXPECT_EQ(field_of(R"({"op":"advertise","channels":[{"id":1,"encoding":"cdr"}]})"), "channels[0].topic");
  EXPECT_EQ(field_of(R"({"op":"advertise","channels":[{"id":1,"topic":3,"encoding":"cdr"}]})"), "channels[0].topic");
  EXPECT_EQ(field_of(R"({"op":"unadvertise"})"), "channelIds");
  try {
    parse_client_text(R"({"op":"fly"})");
  } catch (const ProtocolError& e) {
    EXPECT_STREQ(e.what(), "op: unknown operation 'fly'");
  }
}

TEST(Protocol, BinaryFramesBothWays) {
  const std::uint8_t payload[] = {0, 1, 0, 0, 42};
  const auto f = message_frame(0x01020304u, 0x1122334455667788ull, payload, sizeof payload);
  const std::vector<std::uint8_t> want = {0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11, 0, 1, 0, 0, 42};
  EXPECT_EQ(f, want);
  EXPECT_EQ(time_frame(1), (std::vector<std::uint8_t>{0x02, 1, 0, 0, 0, 0, 0, 0, 0}));

  const std::uint8_t in[] = {0x01, 0x05, 0x00, 0x00, 0x01, 9, 8};
  const ClientData d = parse_client_binary(in, sizeof in);
  EXPECT_EQ(d.channel_id, 0x01000005u);
  EXPECT_EQ(d.size, 2u);
  EXPECT_EQ(d.payload[0], 9);
  const std::uint8_t shorter[] = {0x01, 0x05, 0x00, 0x00};
  EXPECT_THROW(parse_client_binary(shorter, sizeof shorter), ProtocolError);
  const std::uint8_t unknown[] = {0x07, 0, 0, 0, 0};
  EXPECT_THROW(parse_client_binary(unknown, sizeof unknown), ProtocolError);
  const std::uint8_t service[] = {0x02, 0, 0, 0, 0};
  EXPECT_THROW(parse_client_binary(service, sizeof service), ProtocolError);
  EXPECT_THROW(parse_client_binary(in, 0), ProtocolError);
}

TEST(Protocol, ServerMessagesAreTheProtocolsJson) {
  const std::string info = server_info_json("devre console", {"clientPublish", "time"}, "7", {{"k", "v"}});
  EXPECT_NE(info.find(R"("op":"serverInfo")"), std::string::npos);
  EXPECT_NE(info.find(R"("capabilities":["clientPublish","time"])"), std::string::npos);
  EXPECT_NE(info.find(R"("supportedEncodings":["cdr"])"), std::string::npos);
  const std::string ad = advertise_json({Channel{3, "demo/state", "cdr", "devre::nav::NavState", "module devre {};", "omgidl"}});
  EXPECT_NE(ad.find(R"("schemaEncoding":"omgidl")"), std::string::npos);
  EXPECT_NE(ad.find(R"("id":3)"), std::string::npos);
  // A status carries the client's own bad bytes back; invalid UTF-8 must not throw.
  EXPECT_NO_THROW(status_json(StatusLevel::kError, std::string("bad \xff\xfe byte")));
}

TEST(Server, QueryAndAddressHelpers) {
  EXPECT_EQ(query_value("/?token=abc&x=1", "token").value_or("-"), "abc");
  EXPECT_EQ(query_value("/?x=1&token=a%20b", "token").value_or("-"), "a b");
  EXPECT_FALSE(query_value("/?tokens=abc", "token").has_value());
  EXPECT_FALSE(query_value("/", "token").has_value());
  EXPECT_TRUE(is_loopback("127.0.0.1"));
  EXPECT_TRUE(is_loopback("127.3.2.1"));
  EXPECT_TRUE(is_loopback("::1"));
  EXPECT_TRUE(is_loopback("localhost"));
  EXPECT_FALSE(is_loopback("0.0.0.0"));
  EXPECT_FALSE(is_loopback("192.168.1.4"));
  EXPECT_EQ(content_type_for("a/console.js"), "text/javascript; charset=utf-8");
}

class Recorder : public ServerHandler {
 public:
  void on_open(ConnectionId id, const std::string& target, const std::string&) override {
    std::lock_guard<std::mutex> l(m);
    opened.emplace_back(id, target);
  }
  void on_text(ConnectionId, std::string text) override {
    std::lock_guard<std::mutex> l(m);
    texts.push_back(std::move(text));
  }
  void on_binary(ConnectionId, std::vector<std::uint8_t>) override {}
  void on_close(ConnectionId, Close how, const std::string&) override {
    std::lock_guard<std::mutex> l(m);
    closes.push_back(how);
  }
  std::optional<HttpResponse> on_api(const std::string& target) override {
    if (target.rfind("/api/hello", 0) == 0) return HttpResponse{200, "application/json", R"({"hello":1})"};
    return std::nullopt;
  }
  std::mutex m;
  std::vector<std::pair<ConnectionId, std::string>> opened;
  std::vector<std::string> texts;
  std::vector<Close> closes;
};

http::response<http::string_body> get(std::uint16_t port, const std::string& target) {
  net::io_context ioc;
  tcp::socket socket(ioc);
  socket.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> req(http::verb::get, target, 11);
  req.set(http::field::host, "127.0.0.1");
  http::write(socket, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(socket, buffer, res);
  return res;
}

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    www = std::filesystem::temp_directory_path() / ("devre-www-" + std::to_string(::getpid()));
    std::filesystem::create_directories(www / "sub");
    std::ofstream(www / "index.html") << "<html>console</html>";
    std::ofstream(www / "sub" / "a.js") << "export const a = 1;";
    std::ofstream(www.parent_path() / "secret.txt") << "secret";
    ServerOptions o;
    o.port = 0;
    o.www = www;
    o.max_frame_bytes = 1024;
    server = std::make_unique<Server>(o, handler);
  }
  void TearDown() override {
    server.reset();
    std::filesystem::remove_all(www);
  }
  std::filesystem::path www;
  Recorder handler;
  std::unique_ptr<Server> server;
};

TEST_F(ServerTest, ServesFilesAndApiPathsAndNothingOutsideItsDirectory) {
  ASSERT_GT(server->port(), 0);
  auto index = get(server->port(), "/");
  EXPECT_EQ(index.result_int(), 200);
  EXPECT_EQ(index.body(), "<html>console</html>");
  EXPECT_EQ(index[http::field::content_type], "text/html; charset=utf-8");
  auto js = get(server->port(), "/sub/a.js?v=2");
  EXPECT_EQ(js.result_int(), 200);
  EXPECT_EQ(js[http::field::content_type], "text/javascript; charset=utf-8");
  EXPECT_EQ(get(server->port(), "/../secret.txt").result_int(), 404);
  EXPECT_EQ(get(server->port(), "/sub/../../secret.txt").result_int(), 404);
  EXPECT_EQ(get(server->port(), "/nothing.js").result_int(), 404);
  auto api = get(server->port(), "/api/hello?x=1");
  EXPECT_EQ(api.result_int(), 200);
  EXPECT_EQ(api.body(), R"({"hello":1})");
  EXPECT_EQ(get(server->port(), "/api/other").result_int(), 404);
  EXPECT_EQ(server->http_requests(), 7u);
}

TEST_F(ServerTest, AWebSocketMustOfferTheFoxgloveSubprotocolAndMessagesAreBounded) {
  namespace websocket = beast::websocket;
  {
    net::io_context ioc;
    websocket::stream<tcp::socket> ws(ioc);
    ws.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), server->port()));
    beast::error_code ec;
    ws.handshake("127.0.0.1", "/", ec);  // no subprotocol offered
    EXPECT_TRUE(ec) << "a handshake without foxglove.websocket.v1 must be refused";
  }
  net::io_context ioc;
  websocket::stream<tcp::socket> ws(ioc);
  ws.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), server->port()));
  ws.set_option(websocket::stream_base::decorator(
      [](websocket::request_type& req) { req.set(http::field::sec_websocket_protocol, kSubprotocol); }));
  websocket::response_type res;
  ws.handshake(res, "127.0.0.1", "/?token=t");
  EXPECT_EQ(res[http::field::sec_websocket_protocol], kSubprotocol);
  ws.write(net::buffer(std::string(R"({"op":"subscribe","subscriptions":[]})")));
  // the server's thread hands the text to the handler
  devre::test::eventually(
      [&] {
        std::lock_guard<std::mutex> l(handler.m);
        return !handler.texts.empty();
      },
      std::chrono::seconds(5));
  {
    std::lock_guard<std::mutex> l(handler.m);
    ASSERT_EQ(handler.opened.size(), 1u);
    EXPECT_EQ(handler.opened[0].second, "/?token=t");
    ASSERT_EQ(handler.texts.size(), 1u);
  }
  EXPECT_EQ(server->connections(), 1u);
  EXPECT_TRUE(server->send_text(handler.opened[0].first, "hello"));
  beast::flat_buffer buffer;
  ws.read(buffer);
  EXPECT_EQ(beast::buffers_to_string(buffer.data()), "hello");
  // Over the 1 KiB limit: the server closes with 1009.
  ws.binary(true);
  ws.write(net::buffer(std::vector<std::uint8_t>(4096, 1)));
  beast::error_code ec;
  buffer.consume(buffer.size());
  ws.read(buffer, ec);
  // The server's close frame arrives first; answering it may find the socket already torn down
  // (closed, broken pipe, reset or not connected, by timing): the close code is what counts.
  EXPECT_TRUE(ec) << "the connection must end";
  EXPECT_EQ(ws.reason().code, websocket::close_code::too_big) << ws.reason().reason;
  // the server's thread drops the connection and tells the handler once its side of the close
  // is done
  devre::test::eventually(
      [&] {
        std::lock_guard<std::mutex> l(handler.m);
        return server->connections() == 0 && !handler.closes.empty();
      },
      std::chrono::seconds(5));
  EXPECT_EQ(server->connections(), 0u);
  std::lock_guard<std::mutex> l(handler.m);
  ASSERT_EQ(handler.closes.size(), 1u);
  EXPECT_EQ(handler.closes[0], ServerHandler::Close::kTooBig);
}

}  // namespace
}  // namespace devre::web
