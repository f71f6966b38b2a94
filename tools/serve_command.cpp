// halfdr serve: the half-DR stream in a web browser, from any input `halfdr run` takes.
// The server is stream_server.h; the page is serve_page.html, embedded at build time.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "frame_range.h"
#include "halfdr/common/files.h"
#include "halfdr/common/error.h"
#include "halfdr/common/version.h"
#include "halfdr/display/palette.h"
#include "halfdr/input/playback_clock.h"
#include "halfdr/method/half_dr.h"
#include "halfdr/method/params.h"
#include "halfdr/sim/render/simulator_frame_source.h"
#include "pipeline_options.h"
#include "run_input.h"
#include "stop_signals.h"
#include "halfdr/server/stream_server.h"

namespace halfdr::cli {

extern const char kServePage[];  // serve_page.html (generated serve_page.cpp)

namespace {

using Clock = std::chrono::steady_clock;

struct ServeOptions {
  RunOptions run;
  StreamServerOptions server;
  bool loop = false;
  int quality = 85;
  std::string port_file;
};

// 128 random bits from the system's entropy source, as hexadecimal.
std::string RandomToken() {
  std::random_device entropy;
  std::string token;
  for (int i = 0; i < 4; ++i) {
    char word[9];
    std::snprintf(word, sizeof word, "%08x", static_cast<unsigned>(entropy()));
    token += word;
  }
  return token;
}


std::string Jpeg(const cv::Mat& bgr, int quality) {
  std::vector<unsigned char> bytes;
  cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality});
  return std::string(bytes.begin(), bytes.end());
}

// Opens the dataset or the scene from its first frame again (--loop).
std::unique_ptr<FrameSource> Reopen(const RunOptions& options, const RunInput& in) {
  if (in.scene) {
    const FrameRange range = ParseFrames(options.frames, in.scene->orbit.num_frames());
    return std::make_unique<sim::SimulatorFrameSource>(*in.scene, range.begin, range.end);
  }
  return std::make_unique<DatasetFrameSource>(options.input, options.use_masks);
}

// The page with the class map's legend in the palette's colors.
std::string Page() {
  std::string legend;
  for (const Swatch& s : CoverClassSwatches()) {
    legend += "<div><span class=\"swatch\" style=\"background:" + HexColor(s.bgr) + "\"></span>" + s.name + ": " + s.meaning +
              "</div>\n";
  }
  std::string page = kServePage;
  const std::string placeholder = "<!--LEGEND-->";
  page.replace(page.find(placeholder), placeholder.size(), legend);
  return page;
}

// The status message of one frame: what the page shows beside the image.
std::string Status(const Triplet& triplet, const HalfDrResult& result, const HalfDrPipeline& pipeline,
                   const LiveFrameSource* live, double fps, const std::vector<std::string>& messages) {
  nlohmann::json sensors = nlohmann::json::object();
  for (CameraRole role : kCameraRoles) {
    const bool present = !triplet.views[role].color_bgr.empty();
    const bool active = live == nullptr || !live->rig().has(role) || live->active()[role];  // a camera the rig lacks is not lost
    sensors[ToString(role)] = !active ? "lost" : present ? "ok" : "absent";
  }
  const StageTimes& t = result.times;
  nlohmann::json status = {
      {"frame", triplet.index},
      {"t_s", static_cast<double>(triplet.timestamp_us) / 1e6},
      {"fps", fps},
      {"alpha", pipeline.params().alpha},
      {"mode", ToString(pipeline.params().hidden.mode)},
      {"sensors", sensors},
      {"ms", {{"arm_area", t.arm_area_ms}, {"hidden_area", t.hidden_area_ms}, {"fill_blend", t.fill_blend_ms},
              {"class_image", t.class_image_ms}, {"memory", t.memory_ms}, {"color_transfer", t.color_ms},
              {"total", t.total_ms()}}},
      {"notes", result.notes},
      {"messages", messages}};
  StampVersion(&status);
  return status.dump();
}

// The browser's controls, checked as the command line's options are: alpha's range from
// the parameter table, the mode by its name.
std::string CheckControl(const std::string& key, const std::string& value) {
  if (key == "mode") {
    try {
      ParseHiddenAreaMode(value);
      return "";
    } catch (const InputError& e) {
      return e.what();
    }
  }
  for (const NumericParam& p : NumericParams()) {
    if (key == p.name) return p.Problem(std::stod(value)).empty() ? "" : "expected a number in " + p.range();
  }
  return "not a control of halfdr serve";
}

// Where the page is, and the port in --port-file when asked.
void Announce(const StreamServer& server, const ServeOptions& options) {
  Announce(server, options);
}

// Frames per second over the last second of publish times (now appended), which it trims.
double PublishRate(std::deque<Clock::time_point>* recent) {
  recent->push_back(Clock::now());
  while (recent->front() < recent->back() - std::chrono::seconds(1)) recent->pop_front();
  const double span_s = std::chrono::duration<double>(recent->back() - recent->front()).count();
  return recent->size() > 1 && span_s > 0 ? static_cast<double>(recent->size() - 1) / span_s : 0.0;
}

// The browser's controls, in the order they came, on the pipeline.
void ApplyControls(const std::vector<StreamControl>& controls, HalfDrPipeline* pipeline) {
  for (const StreamControl& control : controls) {
    if (control.key == "alpha") pipeline->set_alpha(std::stod(control.value));
    if (control.key == "mode") pipeline->set_mode(ParseHiddenAreaMode(control.value));
  }
}

// What the live input said since the last frame: on stderr, and kept for the page.
void KeepMessages(LiveFrameSource* live, std::vector<std::string>* messages) {
  for (std::string& m : live->TakeMessages()) {
    std::fprintf(stderr, "halfdr: %s\n", m.c_str());
    messages->push_back(std::move(m));
  }
}

void Serve(ServeOptions& options) {
  const StopOnSignals stop_early;
  CheckRunInputOptions(options.run, "serve");
  CheckStreamServerOptions(options.server);
  if (options.quality < 1 || options.quality > 100) {
    throw InputError("--quality " + std::to_string(options.quality) + ": expected a JPEG quality from 1 to 100");
  }
  if (!IsLoopback(options.server.bind) && options.server.token.empty()) options.server.token = RandomToken();
  options.server.check_control = CheckControl;
  const HalfDrParams params = ResolvePipelineParams(options.run.pipeline).params;
  RunInput in = OpenRunInput(options.run);
  HalfDrPipeline pipeline(in.source->rig(), in.robot.get(), in.source->X_WBase(), params);
  for (const std::string& warning : pipeline.warnings()) std::fprintf(stderr, "halfdr: warning: %s\n", warning.c_str());

  StreamServer server(options.server, Page());
  std::printf("halfdr serve: open %s in a browser (Ctrl-C stops)\n", server.Url().c_str());
  if (!IsLoopback(options.server.bind)) {
    std::printf("halfdr serve: listening beyond this machine; requests without the token are refused\n");
  }
  std::fflush(stdout);
  if (!options.port_file.empty()) {
    WriteTextFile(options.port_file, std::to_string(server.port()) + "\n", "the port file (--port-file)");
  }

  const StopOnSignals stop_live(in.live);
  Triplet triplet;
  HalfDrResult result;
  std::deque<Clock::time_point> recent;  // publish times of the last second, for the rate
  std::vector<std::string> messages;     // what the live input said, kept for the page
  std::int64_t sequence = 0;
  // A dataset or a scene plays at its own rate (playback_clock.h).
  PlaybackClock playback(in.scene ? std::llround(1e6 / in.scene->orbit.rate_hz()) : 33333);
  bool restarted = false;
  bool ended = false;
  bool class_sent = false;  // whether the last frame went out with its class map
  while (!StopOnSignals::stopped()) {
    if (!ended && !in.source->Next(&triplet)) {
      if (options.loop && in.live == nullptr) {
        in.source = Reopen(options.run, in);
        restarted = true;
        continue;
      }
      ended = true;
      if (sequence == 0) throw InputError("serve: the input holds no frames");
      std::printf("halfdr serve: the input ended after frame %d; its image stays on the page until Ctrl-C\n",
                  triplet.index);
      std::fflush(stdout);
    }
    std::vector<StreamControl> controls;
    if (ended) {
      // The last frame is shown again when a control changes what it should look like.
      controls = server.TakeControls();
      if (controls.empty() && server.AnyClientShowsClassMap() == class_sent) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
    } else if (in.live == nullptr) {
      playback.WaitFor(triplet.timestamp_us, restarted);
      restarted = false;
    } else {
      KeepMessages(in.live, &messages);
    }
    auto frame = std::make_shared<StreamFrame>();
    frame->arrived = Clock::now();
    for (StreamControl& control : server.TakeControls()) controls.push_back(std::move(control));
    ApplyControls(controls, &pipeline);
    pipeline.Process(triplet, in.past, &result);
    const double fps = PublishRate(&recent);
    frame->sequence = ++sequence;
    frame->status_json = Status(triplet, result, pipeline, in.live, fps, messages);
    frame->half_dr_jpeg = Jpeg(result.half_dr_bgr, options.quality);
    class_sent = server.AnyClientShowsClassMap();
    if (class_sent) frame->class_jpeg = Jpeg(result.class_bgr, options.quality);
    server.Publish(std::move(frame));
  }
  if (in.live != nullptr) std::fprintf(stderr, "%s", in.live->Report().c_str());
  std::printf("halfdr serve: stopped after %lld frames, %lld deliveries\n", static_cast<long long>(sequence),
              static_cast<long long>(server.frames_delivered()));
}

}  // namespace

void AddServeCommand(CLI::App& app) {
  auto options = std::make_shared<ServeOptions>();
  CLI::App* serve = app.add_subcommand(
      "serve", "Stream the half-DR image to a web browser, from any input halfdr run takes");
  AddRunInputOptions(serve, &options->run);
  serve->add_option("--bind", options->server.bind,
                    "Address to listen on (default 127.0.0.1: this machine only; any other needs the token)");
  serve->add_option("--port", options->server.port, "TCP port (default 8080; 0: any free one, printed at start)");
  serve->add_option("--max-clients", options->server.max_clients, "Browsers watching at once (default 4)");
  serve->add_option("--token", options->server.token,
                    "The token every request must carry (default: none on loopback, a random one printed at start otherwise)");
  serve->add_flag("--loop", options->loop, "Start a dataset or a scene again at its end");
  serve->add_option("--quality", options->quality, "JPEG quality of the stream, 1 to 100 (default 85)");
  serve->add_option("--port-file", options->port_file, "Write the port to this file once listening (for scripts)");
  serve->callback([options] { Serve(*options); });
}

}  // namespace halfdr::cli
