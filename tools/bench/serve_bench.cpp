// Benchmarks of halfdr serve's delivery (Google Benchmark; run them with `halfdr bench`).
//
// BM_ServeDelivery/clients/pipeline: one frame from its arrival to its delivery on
// loopback to every one of `clients` WebSocket clients (Boost.Beast, in this process): with
// pipeline:1 the frame of the paper scene goes through the half-DR pipeline and is encoded
// as serve does (JPEG, quality 85) before it is published; with pipeline:0 the encoded
// image is published as it is, which is the delivery alone. Each iteration is one frame,
// so the time per iteration is the latency (goal: under one frame period at 30 Hz, 33.3
// ms) and the counter frames_per_s the frames delivered to all clients per second.

#include <benchmark/benchmark.h>

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <opencv2/imgcodecs.hpp>

#include "halfdr/common/benchmark_main.h"
#include "halfdr/method/half_dr.h"
#include "halfdr/sim/render/simulator_frame_source.h"
#include "halfdr/server/stream_server.h"

namespace halfdr::cli {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

// The paper scene's frame 135, rendered once.
struct PaperFrame {
  sim::Scene scene = sim::Scene::Load(std::filesystem::path(HALFDR_SOURCE_DIR) / "scenes/paper_debris.yaml");
  sim::SimulatorFrameSource source{scene, 135, 136};
  RobotModel robot = RobotModel::Load(source.urdf_path());
  Triplet triplet;
  RgbdView past = source.PastView();
  PaperFrame() { source.Next(&triplet); }
};

const PaperFrame& Frame() {
  static const PaperFrame frame;
  return frame;
}

std::string Jpeg(const cv::Mat& bgr) {
  std::vector<unsigned char> bytes;
  cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, 85});
  return std::string(bytes.begin(), bytes.end());
}

// WebSocket clients that count the images they receive.
class Clients {
 public:
  Clients(int n, int port) : received_(static_cast<std::size_t>(n)) {
    for (int i = 0; i < n; ++i) {
      threads_.emplace_back([this, i, port] { Read(i, port); });
    }
  }
  ~Clients() {
    for (std::thread& t : threads_) t.join();
  }
  // Waits until every client has received `count` images.
  void WaitFor(std::int64_t count) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] {
      for (const std::int64_t r : received_) {
        if (r < count) return false;
      }
      return true;
    });
  }

 private:
  void Read(int i, int port) {
    asio::io_context io;
    websocket::stream<tcp::socket> ws(io);
    beast::error_code ec;
    ws.next_layer().connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(port)), ec);
    if (!ec) ws.handshake("127.0.0.1:" + std::to_string(port), "/ws", ec);
    beast::flat_buffer buffer;
    while (!ec) {
      ws.read(buffer, ec);
      if (ec) break;
      const bool image = ws.got_binary();
      buffer.consume(buffer.size());
      if (!image) continue;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++received_[static_cast<std::size_t>(i)];
      }
      changed_.notify_all();
    }
  }

  std::vector<std::int64_t> received_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::thread> threads_;
};

void BM_ServeDelivery(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool with_pipeline = state.range(1) != 0;
  const PaperFrame& paper = Frame();
  HalfDrPipeline pipeline(paper.source.rig(), &paper.robot, paper.source.X_WBase(), HalfDrParams{});
  HalfDrResult result;
  pipeline.Process(paper.triplet, paper.past, &result);
  const std::string encoded = Jpeg(result.half_dr_bgr);
  StreamServerOptions options;
  options.port = 0;
  options.max_clients = n;
  auto server = std::make_unique<StreamServer>(options, "<!DOCTYPE html><title>bench</title>");
  auto clients = std::make_unique<Clients>(n, server->port());
  while (server->clients() < n) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::int64_t sequence = 0;
  for (auto _ : state) {
    auto frame = std::make_shared<StreamFrame>();
    frame->arrived = std::chrono::steady_clock::now();
    if (with_pipeline) {
      pipeline.Process(paper.triplet, paper.past, &result);
      frame->half_dr_jpeg = Jpeg(result.half_dr_bgr);
    } else {
      frame->half_dr_jpeg = encoded;
    }
    frame->status_json = "{\"frame\":135}";
    frame->sequence = ++sequence;
    server->Publish(std::move(frame));
    clients->WaitFor(sequence);
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["jpeg_kb"] = static_cast<double>(encoded.size()) / 1e3;
  // The server closes the clients' streams as it stops; then they end.
  server.reset();
  clients.reset();
}
BENCHMARK(BM_ServeDelivery)
    ->ArgNames({"clients", "pipeline"})
    ->Args({1, 0})
    ->Args({4, 0})
    ->Args({1, 1})
    ->Args({4, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace halfdr::cli

HALFDR_BENCHMARK_MAIN()
