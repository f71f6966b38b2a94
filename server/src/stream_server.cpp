#include "halfdr/server/stream_server.h"

#include <sys/socket.h>

#include <cstdio>
#include <map>
#include <optional>
#include <string_view>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "halfdr/common/error.h"

namespace halfdr {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

namespace {

// A request's header and body must arrive within this time, or its connection is closed.
constexpr auto kRequestTimeout = std::chrono::seconds(10);
// Connections beside the streams: page loads and controls.
constexpr int kExtraConnections = 4;
// How often a stream looks for a closing client while no frame comes.
constexpr auto kPoll = std::chrono::milliseconds(50);

// The value of `name` in a request target's query (/ws?token=...), as it is written.
std::string QueryValue(std::string_view target, std::string_view name) {
  const std::size_t q = target.find('?');
  if (q == std::string_view::npos) return "";
  std::string_view query = target.substr(q + 1);
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const std::size_t eq = pair.find('=');
    if (pair.substr(0, eq) == name) return eq == std::string_view::npos ? "" : std::string(pair.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return "";
}

// Compares in time that does not depend on where the strings first differ.
bool SameToken(const std::string& given, const std::string& expected) {
  unsigned difference = given.size() == expected.size() ? 0u : 1u;
  for (std::size_t i = 0; i < given.size(); ++i) {
    difference |= static_cast<unsigned char>(given[i]) ^ static_cast<unsigned char>(expected[i % expected.size()]);
  }
  return difference == 0;
}

Response Reply(const Request& request, http::status status, std::string body,
               const char* type = "text/plain; charset=utf-8") {
  Response response{status, request.version()};
  response.set(http::field::server, "halfdr serve");
  response.set(http::field::content_type, type);
  response.set(http::field::cache_control, "no-store");
  response.set("X-Content-Type-Options", "nosniff");
  response.keep_alive(false);
  response.body() = std::move(body);
  response.prepare_payload();
  return response;
}

}  // namespace

void CheckStreamServerOptions(const StreamServerOptions& options) {
  beast::error_code ec;
  asio::ip::make_address(options.bind, ec);
  if (ec) throw InputError("--bind " + options.bind + ": expected an IP address (127.0.0.1, ::1, 0.0.0.0, ...)");
  if (options.port < 0 || options.port > 65535) {
    throw InputError("--port " + std::to_string(options.port) + ": expected 0 (any free port) to 65535");
  }
  if (options.max_clients < 1) {
    throw InputError("--max-clients " + std::to_string(options.max_clients) + ": expected at least 1");
  }
}

bool IsLoopback(const std::string& bind) {
  beast::error_code ec;
  const asio::ip::address address = asio::ip::make_address(bind, ec);
  return !ec && address.is_loopback();
}

struct StreamServer::Impl {
  asio::io_context io;
  tcp::acceptor acceptor{io};
  // The open connections' sockets and the time by which each must have sent its request
  // (the maximum once it streams): the watchdog shuts down those past it, and all at stop.
  std::map<int, Clock::time_point> deadlines;
  std::map<std::int64_t, bool> shows_class;  // stream (client id) -> the class map instead

  static void AcceptLoop(StreamServer& s);
  static void Watchdog(StreamServer& s);
  static void Session(StreamServer& s, tcp::socket socket);
  static Response Route(StreamServer& s, tcp::socket& socket, const Request& request, bool* streamed);
  static void Stream(StreamServer& s, tcp::socket& socket, const Request& request);
  static Response Control(StreamServer& s, const Request& request);
  static void CountClassViewers(StreamServer& s) {
    int n = 0;
    for (const auto& [id, shows] : s.impl_->shows_class) n += shows ? 1 : 0;
    s.class_viewers_ = n;
  }
};

StreamServer::StreamServer(const StreamServerOptions& options, std::string page_html)
    : options_(options), page_(std::move(page_html)), impl_(std::make_unique<Impl>()) {
  CheckStreamServerOptions(options);
  beast::error_code ec;
  const asio::ip::address address = asio::ip::make_address(options.bind, ec);
  const tcp::endpoint endpoint(address, static_cast<unsigned short>(options.port));
  tcp::acceptor& acceptor = impl_->acceptor;
  acceptor.open(endpoint.protocol(), ec);
  if (!ec) acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor.bind(endpoint, ec);
  if (!ec) acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw InputError("--bind " + options.bind + " --port " + std::to_string(options.port) + ": cannot listen there (" +
                     ec.message() + ")");
  }
  port_ = acceptor.local_endpoint().port();
  acceptor_ = std::thread([this] { Impl::AcceptLoop(*this); });
  watchdog_ = std::thread([this] { Impl::Watchdog(*this); });
}

StreamServer::~StreamServer() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    // Wakes the accept, the reads and the writes; the sessions then end.
    ::shutdown(impl_->acceptor.native_handle(), SHUT_RDWR);
    for (const auto& [fd, deadline] : impl_->deadlines) ::shutdown(fd, SHUT_RDWR);
  }
  frame_ready_.notify_all();
  sessions_done_.notify_all();
  acceptor_.join();
  watchdog_.join();
  std::unique_lock<std::mutex> lock(mutex_);
  sessions_done_.wait(lock, [this] { return connections_.load() == 0; });
}

std::string StreamServer::Url() const {
  const bool v6 = options_.bind.find(':') != std::string::npos;
  std::string url = "http://" + (v6 ? "[" + options_.bind + "]" : options_.bind) + ":" + std::to_string(port_) + "/";
  if (!options_.token.empty()) url += "?token=" + options_.token;
  return url;
}

void StreamServer::Publish(std::shared_ptr<const StreamFrame> frame) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    frame_ = std::move(frame);
  }
  frame_ready_.notify_all();
}

std::vector<StreamControl> StreamServer::TakeControls() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<StreamControl> taken;
  taken.swap(controls_);
  return taken;
}

void StreamServer::Impl::AcceptLoop(StreamServer& s) {
  while (!s.stopping_) {
    tcp::socket socket(s.impl_->io);
    beast::error_code ec;
    s.impl_->acceptor.accept(socket, ec);
    if (s.stopping_) break;
    if (ec) continue;
    if (s.connections_.load() >= s.options_.max_clients + kExtraConnections) {
      const std::string refusal =
          "HTTP/1.1 503 Service Unavailable\r\nContent-Type: text/plain\r\nConnection: close\r\nContent-Length: 53\r\n\r\n"
          "halfdr serve: too many connections at once; try again";
      asio::write(socket, asio::buffer(refusal), ec);
      continue;
    }
    ++s.connections_;
    std::thread([&s, socket = std::move(socket)]() mutable { Session(s, std::move(socket)); }).detach();
  }
}

void StreamServer::Impl::Watchdog(StreamServer& s) {
  std::unique_lock<std::mutex> lock(s.mutex_);
  while (!s.stopping_) {
    s.sessions_done_.wait_for(lock, std::chrono::milliseconds(200));
    const Clock::time_point now = Clock::now();
    for (const auto& [fd, deadline] : s.impl_->deadlines) {
      if (now > deadline) ::shutdown(fd, SHUT_RDWR);
    }
  }
}

void StreamServer::Impl::Session(StreamServer& s, tcp::socket socket) {
  const int fd = socket.native_handle();
  // A frame is two messages, the status and the image: sent at once, not held back for
  // the acknowledgement of the first (Nagle's algorithm).
  beast::error_code no_delay;
  socket.set_option(tcp::no_delay(true), no_delay);
  bool stopping = false;
  {
    std::lock_guard<std::mutex> lock(s.mutex_);
    s.impl_->deadlines[fd] = Clock::now() + kRequestTimeout;
    stopping = s.stopping_;
  }
  if (!stopping) {
    beast::error_code ec;
    beast::flat_buffer buffer;
    http::request_parser<http::string_body> parser;
    parser.body_limit(4096);
    http::read(socket, buffer, parser, ec);
    if (!ec) {
      bool streamed = false;
      Response response = Route(s, socket, parser.get(), &streamed);
      if (!streamed) http::write(socket, response, ec);
    } else if (ec == http::error::body_limit || ec == http::error::header_limit) {
      Request request;
      http::write(socket, Reply(request, http::status::payload_too_large, "halfdr serve: request too large\n"), ec);
    }
  }
  {
    // Forgotten before the socket closes: the watchdog never shuts down a reused descriptor.
    std::lock_guard<std::mutex> lock(s.mutex_);
    s.impl_->deadlines.erase(fd);
  }
  beast::error_code ignored;
  socket.shutdown(tcp::socket::shutdown_both, ignored);
  socket.close(ignored);
  // The last touch of the server: its destructor may go on as soon as the lock is free.
  std::lock_guard<std::mutex> lock(s.mutex_);
  --s.connections_;
  s.sessions_done_.notify_all();
}

Response StreamServer::Impl::Route(StreamServer& s, tcp::socket& socket, const Request& request, bool* streamed) {
  const std::string_view target(request.target().data(), request.target().size());
  const std::string_view path = target.substr(0, target.find('?'));
  if (!s.options_.token.empty() && !SameToken(QueryValue(target, "token"), s.options_.token)) {
    return Reply(request, http::status::forbidden,
                 "halfdr serve: this server needs its token: open the address it printed when it started "
                 "(ending in ?token=...)\n");
  }
  // Only the server's own page may use the stream and the controls (a page of another site
  // that the operator has open could otherwise reach a server on loopback).
  const auto origin = request.find(http::field::origin);
  const auto host = request.find(http::field::host);
  if (origin != request.end() &&
      (host == request.end() || origin->value() != "http://" + std::string(host->value()))) {
    return Reply(request, http::status::forbidden,
                 "halfdr serve: refused a request from the page at " + std::string(origin->value()) +
                     ": only the server's own page may use it\n");
  }
  if (path == "/ws") {
    if (!websocket::is_upgrade(request)) {
      return Reply(request, http::status::bad_request, "halfdr serve: /ws: expected a WebSocket upgrade\n");
    }
    *streamed = true;
    Stream(s, socket, request);
    return Response{};
  }
  if (path == "/control") {
    if (request.method() != http::verb::post) {
      return Reply(request, http::status::method_not_allowed, "halfdr serve: /control: expected a POST\n");
    }
    return Control(s, request);
  }
  if (request.method() != http::verb::get && request.method() != http::verb::head) {
    return Reply(request, http::status::method_not_allowed, "halfdr serve: expected GET\n");
  }
  if (path == "/" || path == "/index.html") {
    Response page = Reply(request, http::status::ok, s.page_, "text/html; charset=utf-8");
    page.set("Content-Security-Policy",
             "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src blob: data:; "
             "connect-src 'self'");
    return page;
  }
  return Reply(request, http::status::not_found,
               "halfdr serve: nothing at " + std::string(path) + "; the page is at /\n");
}

void StreamServer::Impl::Stream(StreamServer& s, tcp::socket& socket, const Request& request) {
  websocket::stream<tcp::socket&> ws(socket);
  ws.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& response) { response.set(http::field::server, "halfdr serve"); }));
  beast::error_code ec;
  ws.accept(request, ec);
  if (ec) return;
  const int fd = socket.native_handle();
  std::int64_t id = 0;
  {
    std::lock_guard<std::mutex> lock(s.mutex_);
    s.impl_->deadlines[fd] = Clock::time_point::max();
    if (s.clients_.load() < s.options_.max_clients) {
      ++s.clients_;
      id = s.next_client_++;
      s.impl_->shows_class[id] = false;
    }
  }
  if (id == 0) {
    const std::string reason = "halfdr serve: " + std::to_string(s.options_.max_clients) +
                               " clients are watching, the most --max-clients allows";
    ws.close(websocket::close_reason(websocket::close_code::try_again_later, reason), ec);
    return;
  }
  std::int64_t sent = 0;
  double last_delivery_ms = 0;
  beast::flat_buffer incoming;
  while (!s.stopping_) {
    // The client sends nothing but its closing: the controls come by POST.
    if (socket.available(ec) > 0 || ec) {
      ws.read(incoming, ec);
      if (ec) break;
      incoming.consume(incoming.size());
    }
    std::shared_ptr<const StreamFrame> frame;
    bool shows_class = false;
    {
      std::unique_lock<std::mutex> lock(s.mutex_);
      s.frame_ready_.wait_for(lock, kPoll, [&] { return s.stopping_ || (s.frame_ && s.frame_->sequence > sent); });
      frame = s.frame_;
      shows_class = s.impl_->shows_class[id];
    }
    if (!frame || frame->sequence <= sent || s.stopping_) continue;
    char extra[96];
    std::snprintf(extra, sizeof extra, ",\"client\":%lld,\"clients\":%d,\"delivery_ms\":%.2f",
                  static_cast<long long>(id), s.clients_.load(), last_delivery_ms);
    std::string status = frame->status_json;
    status.insert(status.size() - 1, extra);
    ws.text(true);
    ws.write(asio::buffer(status), ec);
    if (ec) break;
    const std::string& image = shows_class && !frame->class_jpeg.empty() ? frame->class_jpeg : frame->half_dr_jpeg;
    ws.binary(true);
    ws.write(asio::buffer(image), ec);
    if (ec) break;
    sent = frame->sequence;
    const auto took = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - frame->arrived).count();
    last_delivery_ms = static_cast<double>(took) / 1e3;
    s.last_delivery_us_ = took;
    ++s.delivered_;
  }
  std::lock_guard<std::mutex> lock(s.mutex_);
  s.impl_->shows_class.erase(id);
  CountClassViewers(s);
  --s.clients_;
}

Response StreamServer::Impl::Control(StreamServer& s, const Request& request) {
  const nlohmann::json body = nlohmann::json::parse(request.body(), nullptr, /*allow_exceptions=*/false);
  const auto bad = [&](const std::string& why) {
    return Reply(request, http::status::bad_request, "halfdr serve: /control: " + why + "\n");
  };
  if (!body.is_object() || body.empty()) {
    return bad("expected a JSON object such as {\"alpha\": 0.4}, {\"mode\": \"paper\"} or {\"client\": 1, \"view\": \"class\"}");
  }
  std::vector<StreamControl> controls;
  std::optional<bool> view;
  for (const auto& [key, value] : body.items()) {
    if (key == "alpha" || key == "mode") {
      const bool number = key == "alpha";
      if (number ? !value.is_number() : !value.is_string()) {
        return bad(key + " " + value.dump() + (number ? ": expected a number" : ": expected a name"));
      }
      const std::string text = number ? value.dump() : value.get<std::string>();
      const std::string problem = s.options_.check_control ? s.options_.check_control(key, text) : "";
      if (!problem.empty()) return bad(key + " " + value.dump() + ": " + problem);
      controls.push_back({key, text});
    } else if (key == "view") {
      if (!value.is_string() || (value != "half_dr" && value != "class")) {
        return bad("view " + value.dump() + ": expected \"half_dr\" or \"class\"");
      }
      view = value == "class";
    } else if (key != "client") {
      return bad("unknown control \"" + key + "\": expected alpha, mode or view");
    }
  }
  std::lock_guard<std::mutex> lock(s.mutex_);
  if (view) {
    const auto client = body.find("client");
    if (client == body.end() || !client->is_number_integer() || s.impl_->shows_class.count(client->get<std::int64_t>()) == 0) {
      return bad("view: expected \"client\": the ID of a stream that is open (its status messages give it)");
    }
    s.impl_->shows_class[client->get<std::int64_t>()] = *view;
    CountClassViewers(s);
  }
  for (StreamControl& c : controls) s.controls_.push_back(std::move(c));
  return Reply(request, http::status::no_content, "");
}

}  // namespace halfdr
