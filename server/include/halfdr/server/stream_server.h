#pragma once

// The HTTP and WebSocket server of `halfdr serve` (Boost.Beast; docs/commands.md, "halfdr serve").
// It serves one page, embedded in the program, at `/`; the stream at `/ws`, per frame a
// status message (JSON text) and the image (JPEG, binary); and takes controls as a JSON
// POST to `/control`: {"alpha": 0.4}, {"mode": "paper"}, or {"client": ID, "view":
// "half_dr" | "class"} for the one stream whose first status message gave it that ID.
//
// Security: the address to bind is the caller's choice (serve binds loopback unless told
// otherwise); with a token, every request must carry it (?token=...); a WebSocket from a
// page of another origin is refused; at most max_clients streams at once, a client past
// that is told so in the close reason; nothing is read from disk.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace halfdr {

struct StreamServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;        // 0: any free port (port() says which)
  int max_clients = 4;    // streams at once
  std::string token;      // when not empty, required of every request
  // What the server's user accepts for a control ("alpha" with a number, "mode" with a
  // name, as text): empty when it takes it, else why not, which the request is refused
  // with. None: every number and name is handed on. The ranges and names are the user's
  // (halfdr serve gives the parameter table's, params.h), not the server's.
  std::function<std::string(const std::string& key, const std::string& value)> check_control;
};

// Throws InputError naming the option for a bind address that is not an IP address, a
// port outside 0 to 65535 and fewer than one client.
void CheckStreamServerOptions(const StreamServerOptions& options);
// Whether the address is a loopback one (127.0.0.0/8, ::1).
bool IsLoopback(const std::string& bind);

// One frame as it goes out.
struct StreamFrame {
  std::int64_t sequence = 0;  // increasing; clients skip to the newest
  std::string status_json;    // without the delivery fields, which each client's copy adds
  std::string half_dr_jpeg;
  std::string class_jpeg;     // empty when no client showed the class map
  std::chrono::steady_clock::time_point arrived;  // when the frame's triplet arrived
};

// What a client asked for, applied by the loop that owns the pipeline.
struct StreamControl {
  std::string key;    // "alpha" or "mode"
  std::string value;  // as the client sent it (a number, a mode's name)
};

class StreamServer {
 public:
  // Binds and listens. Throws InputError naming the address and port when they cannot be
  // used, and for a bind address that is not an IP address.
  StreamServer(const StreamServerOptions& options, std::string page_html);
  ~StreamServer();
  StreamServer(const StreamServer&) = delete;
  StreamServer& operator=(const StreamServer&) = delete;

  int port() const { return port_; }
  // The page's address, with the token when there is one.
  std::string Url() const;

  // Sends the frame to every client (each gets the newest it has not sent yet).
  void Publish(std::shared_ptr<const StreamFrame> frame);
  // The controls received since the last call, in order.
  std::vector<StreamControl> TakeControls();
  bool AnyClientShowsClassMap() const { return class_viewers_.load() > 0; }
  int clients() const { return clients_.load(); }
  // Frames written to clients so far, and the latest one's time from arrival to the end of
  // its write (milliseconds).
  std::int64_t frames_delivered() const { return delivered_.load(); }
  double last_delivery_ms() const { return static_cast<double>(last_delivery_us_.load()) / 1e3; }

 private:
  struct Impl;  // the sockets and the sessions (stream_server.cpp)

  StreamServerOptions options_;
  std::string page_;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
  std::thread acceptor_;
  std::thread watchdog_;
  std::atomic<bool> stopping_{false};
  std::atomic<int> clients_{0};
  std::atomic<int> connections_{0};
  std::atomic<int> class_viewers_{0};
  std::atomic<std::int64_t> delivered_{0};
  std::atomic<std::int64_t> last_delivery_us_{0};

  mutable std::mutex mutex_;
  std::condition_variable frame_ready_;
  std::shared_ptr<const StreamFrame> frame_;
  std::condition_variable sessions_done_;
  std::vector<StreamControl> controls_;
  std::int64_t next_client_ = 1;
};

}  // namespace halfdr
