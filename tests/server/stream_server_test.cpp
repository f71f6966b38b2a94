#include "halfdr/server/stream_server.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "halfdr/common/error.h"

namespace halfdr {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using ::testing::HasSubstr;

constexpr char kPage[] = "<!DOCTYPE html><title>the page</title>";

StreamServerOptions AnyPort() {
  StreamServerOptions options;
  options.port = 0;
  return options;
}

// One HTTP request to the server on loopback.
http::response<http::string_body> Request(int port, http::verb verb, const std::string& target,
                                          const std::string& body = "", const std::string& origin = "") {
  asio::io_context io;
  tcp::socket socket(io);
  socket.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)));
  http::request<http::string_body> request{verb, target, 11};
  request.set(http::field::host, "127.0.0.1:" + std::to_string(port));
  if (!origin.empty()) request.set(http::field::origin, origin);
  request.body() = body;
  request.prepare_payload();
  http::write(socket, request);
  beast::flat_buffer buffer;
  http::response<http::string_body> response;
  http::read(socket, buffer, response);
  return response;
}

TEST(StreamServerTest, ServesItsPageAndNothingElse) {
  StreamServer server(AnyPort(), kPage);
  const auto page = Request(server.port(), http::verb::get, "/");
  EXPECT_EQ(page.result(), http::status::ok);
  EXPECT_EQ(page.body(), kPage);
  for (const char* target : {"/etc/passwd", "/../README.md", "/index.html/../x"}) {
    const auto other = Request(server.port(), http::verb::get, target);
    EXPECT_EQ(other.result(), http::status::not_found) << target;
    EXPECT_THAT(other.body(), HasSubstr("the page is at /"));
  }
  EXPECT_EQ(Request(server.port(), http::verb::delete_, "/").result(), http::status::method_not_allowed);
  EXPECT_EQ(Request(server.port(), http::verb::get, "/ws").result(), http::status::bad_request);
}

TEST(StreamServerTest, WithATokenEveryRequestNeedsIt) {
  StreamServerOptions options = AnyPort();
  options.token = "0123abcd";
  StreamServer server(options, kPage);
  EXPECT_THAT(server.Url(), HasSubstr("?token=0123abcd"));
  for (const char* target : {"/", "/?token=0123abcc", "/?token=", "/?tok=0123abcd", "/ws"}) {
    const auto refused = Request(server.port(), http::verb::get, target);
    EXPECT_EQ(refused.result(), http::status::forbidden) << target;
    EXPECT_THAT(refused.body(), HasSubstr("needs its token"));
  }
  EXPECT_EQ(Request(server.port(), http::verb::get, "/?token=0123abcd").result(), http::status::ok);
  EXPECT_EQ(Request(server.port(), http::verb::post, "/control?token=0123abcd", R"({"alpha": 0.2})").result(),
            http::status::no_content);
}

TEST(StreamServerTest, ControlsAreCheckedAndHandedOnInOrder) {
  StreamServerOptions options = AnyPort();
  // The user's check (halfdr serve's comes from the parameter table).
  options.check_control = [](const std::string& key, const std::string& value) -> std::string {
    if (key == "alpha") return std::stod(value) >= 0 && std::stod(value) <= 1 ? "" : "expected a number from 0 to 1";
    return value == "paper" || value == "zero-crossing" ? "" : "expected \"paper\" or \"zero-crossing\"";
  };
  StreamServer server(options, kPage);
  const int port = server.port();
  EXPECT_EQ(Request(port, http::verb::post, "/control", R"({"alpha": 0.25})").result(), http::status::no_content);
  EXPECT_EQ(Request(port, http::verb::post, "/control", R"({"mode": "paper"})").result(), http::status::no_content);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"not json", "expected a JSON object"},
      {R"({"alpha": 2})", "alpha 2: expected a number from 0 to 1"},
      {R"({"alpha": "x"})", "alpha \"x\": expected a number"},
      {R"({"mode": "magic"})", "mode \"magic\": expected \"paper\" or \"zero-crossing\""},
      {R"({"view": "class"})", "view: expected \"client\""},
      {R"({"speed": 3})", "unknown control \"speed\""}};
  for (const auto& [body, message] : bad) {
    const auto response = Request(port, http::verb::post, "/control", body);
    EXPECT_EQ(response.result(), http::status::bad_request) << body;
    EXPECT_THAT(response.body(), HasSubstr(message)) << body;
  }
  EXPECT_EQ(Request(port, http::verb::get, "/control").result(), http::status::method_not_allowed);
  // A page of another site is refused.
  EXPECT_EQ(Request(port, http::verb::post, "/control", R"({"alpha": 1})", "http://elsewhere.example").result(),
            http::status::forbidden);
  const std::vector<StreamControl> controls = server.TakeControls();
  ASSERT_EQ(controls.size(), 2u);
  EXPECT_EQ(controls[0].key, "alpha");
  EXPECT_EQ(controls[0].value, "0.25");
  EXPECT_EQ(controls[1].key, "mode");
  EXPECT_EQ(controls[1].value, "paper");
  EXPECT_TRUE(server.TakeControls().empty());
}

TEST(StreamServerTest, StreamsFramesAndTellsTheClientPastTheLimit) {
  StreamServerOptions options = AnyPort();
  options.max_clients = 1;
  StreamServer server(options, kPage);
  const std::string host = "127.0.0.1:" + std::to_string(server.port());
  const tcp::endpoint endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(server.port()));
  asio::io_context io;
  websocket::stream<tcp::socket> first(io);
  first.next_layer().connect(endpoint);
  first.handshake(host, "/ws");
  while (server.clients() < 1) std::this_thread::sleep_for(std::chrono::milliseconds(1));

  auto frame = std::make_shared<StreamFrame>();
  frame->sequence = 1;
  frame->status_json = R"({"frame":7})";
  frame->half_dr_jpeg = "not really a jpeg";
  frame->arrived = std::chrono::steady_clock::now();
  server.Publish(frame);
  beast::flat_buffer buffer;
  first.read(buffer);
  EXPECT_TRUE(first.got_text());
  EXPECT_THAT(beast::buffers_to_string(buffer.data()), HasSubstr(R"("frame":7,"client":1,"clients":1)"));
  buffer.consume(buffer.size());
  first.read(buffer);
  EXPECT_TRUE(first.got_binary());
  EXPECT_EQ(beast::buffers_to_string(buffer.data()), "not really a jpeg");

  websocket::stream<tcp::socket> second(io);
  second.next_layer().connect(endpoint);
  second.handshake(host, "/ws");
  beast::error_code ec;
  second.read(buffer, ec);
  EXPECT_EQ(ec, websocket::error::closed);
  EXPECT_EQ(second.reason().code, websocket::close_code::try_again_later);
  EXPECT_EQ(std::string(second.reason().reason.c_str()),
            "halfdr serve: 1 clients are watching, the most --max-clients allows");
  // A WebSocket from another site's page is refused before it opens.
  websocket::stream<tcp::socket> foreign(io);
  foreign.next_layer().connect(endpoint);
  foreign.set_option(websocket::stream_base::decorator(
      [](websocket::request_type& request) { request.set(http::field::origin, "http://elsewhere.example"); }));
  foreign.handshake(host, "/ws", ec);
  EXPECT_TRUE(ec);
  first.close(websocket::close_code::normal);
}

TEST(StreamServerTest, BadOptionsAreNamed) {
  StreamServerOptions options = AnyPort();
  options.bind = "nowhere";
  EXPECT_THROW(
      {
        try {
          StreamServer server(options, kPage);
        } catch (const InputError& e) {
          EXPECT_THAT(e.what(), HasSubstr("--bind nowhere: expected an IP address"));
          throw;
        }
      },
      InputError);
  // A port in use.
  StreamServer first(AnyPort(), kPage);
  StreamServerOptions same = AnyPort();
  same.port = first.port();
  try {
    StreamServer second(same, kPage);
    ADD_FAILURE() << "a second server listened on port " << first.port();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--port " + std::to_string(first.port()) + ": cannot listen there"));
  }
  EXPECT_TRUE(IsLoopback("127.0.0.1"));
  EXPECT_TRUE(IsLoopback("::1"));
  EXPECT_FALSE(IsLoopback("0.0.0.0"));
  EXPECT_FALSE(IsLoopback("192.168.1.4"));
}

}  // namespace
}  // namespace halfdr
