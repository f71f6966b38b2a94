// halfdr serve in a real browser: Debian's headless Chromium, driven through its DevTools
// protocol over a pipe (--remote-debugging-pipe: JSON messages ending in a NUL byte on file
// descriptors 3 and 4), against `halfdr serve` started by this program.
//
//   serve_browser SCENARIO HALFDR SOURCE_DIR WORK_DIR
//
//   controls     one frame of a scene, shown again as the controls change: the page loads,
//                the frame arrives, the same settings give the same picture, and the alpha
//                control and the class map change it as a user sees it.
//   sensor_lost  the simulated OpenNI2 sensors with the right one unplugged at its 30th
//                frame: the page shows the banner and the frames keep coming, one-sided.
//
// Exits 0 when all holds, 1 with what went wrong, 77 when there is no Chromium (CTest
// skips). HALFDR_SCREENSHOT=FILE also saves a screenshot of the page (the README's).

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A child process, ended (SIGINT, then SIGKILL) when this goes.
class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::vector<std::string>& env, const fs::path& out,
        const fs::path& err, int to_child = -1, int from_child = -1) {
    pid_ = fork();
    if (pid_ < 0) throw Failure("fork failed");
    if (pid_ == 0) {
      // A process group of its own, ended whole: Debian's chromium-headless-shell is a
      // script that starts the browser as its child.
      setpgid(0, 0);
      // The DevTools pipe: the browser reads on 3 and writes on 4.
      if (to_child >= 0) {
        dup2(to_child, 3);
        dup2(from_child, 4);
      }
      const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(o, 1);
      dup2(e, 2);
      for (const std::string& kv : env) putenv(const_cast<char*>(kv.c_str()));
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execvp(args[0], args.data());
      _exit(127);
    }
    setpgid(pid_, pid_);  // also here, so that it holds before the child gets to it
  }
  ~Child() { Stop(); }
  // SIGINT to its process group, as Ctrl-C; the exit status (or -1 when it had to be
  // killed). The group's other processes are killed after it has ended.
  int Stop() {
    if (pid_ <= 0) return status_;
    kill(-pid_, SIGINT);
    for (int i = 0; i < 100; ++i) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        kill(-pid_, SIGKILL);
        pid_ = 0;
        status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return status_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    kill(-pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = 0;
    status_ = -1;
    return status_;
  }
  bool Running() const { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }

 private:
  pid_t pid_ = 0;
  int status_ = 0;
};

// Decodes standard base64 (a screenshot as DevTools sends it).
std::string Base64Decode(const std::string& text) {
  std::string out;
  unsigned buffer = 0;
  int bits = 0;
  for (const char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    if (c >= '0' && c <= '9') v = c - '0' + 52;
    if (c == '+') v = 62;
    if (c == '/') v = 63;
    if (v < 0) continue;
    buffer = (buffer << 6) | static_cast<unsigned>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((buffer >> bits) & 0xFF));
    }
  }
  return out;
}

class DevTools {
 public:
  DevTools(int to_browser, int from_browser) : to_(to_browser), from_(from_browser) {}

  json Call(const std::string& method, const json& params = json::object(), const std::string& session = "") {
    const int id = next_id_++;
    json message = {{"id", id}, {"method", method}, {"params", params}};
    if (!session.empty()) message["sessionId"] = session;
    const std::string text = message.dump() + std::string(1, '\0');
    if (write(to_, text.data(), text.size()) != static_cast<ssize_t>(text.size())) throw Failure("cannot write to Chromium");
    while (true) {
      const json reply = Read();
      if (!reply.contains("id") || reply["id"] != id) continue;  // an event, or another reply
      if (reply.contains("error")) throw Failure(method + ": " + reply["error"].dump());
      return reply["result"];
    }
  }

 private:
  json Read() {
    while (true) {
      const std::size_t end = pending_.find('\0');
      if (end != std::string::npos) {
        const std::string text = pending_.substr(0, end);
        pending_.erase(0, end + 1);
        return json::parse(text);
      }
      pollfd p{from_, POLLIN, 0};
      if (poll(&p, 1, 30000) <= 0) throw Failure("Chromium did not answer within 30 s");
      char chunk[65536];
      const ssize_t n = read(from_, chunk, sizeof chunk);
      if (n <= 0) throw Failure("Chromium closed its DevTools pipe");
      pending_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  int to_, from_;
  int next_id_ = 1;
  std::string pending_;
};

// The page in one Chromium tab.
class Page {
 public:
  Page(DevTools* tools, const std::string& url) : tools_(tools) {
    const json target = tools_->Call("Target.createTarget", {{"url", "about:blank"}});
    session_ = tools_->Call("Target.attachToTarget", {{"targetId", target["targetId"]}, {"flatten", true}})["sessionId"];
    tools_->Call("Page.enable", json::object(), session_);
    tools_->Call("Emulation.setDeviceMetricsOverride",
                 {{"width", 1000}, {"height", 600}, {"deviceScaleFactor", 1}, {"mobile", false}}, session_);
    tools_->Call("Page.navigate", {{"url", url}}, session_);
  }

  json Eval(const std::string& expression) {
    const json r = tools_->Call("Runtime.evaluate",
                                {{"expression", expression}, {"returnByValue", true}, {"awaitPromise", true}}, session_);
    if (r.contains("exceptionDetails")) throw Failure("page: " + expression + ": " + r["exceptionDetails"].dump());
    return r["result"].contains("value") ? r["result"]["value"] : json();
  }

  // Waits until `condition` (JavaScript) is true; fails after `timeout_s` saying `what`.
  void WaitFor(const std::string& condition, double timeout_s, const std::string& what) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (Eval("Boolean(" + condition + ")") == true) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    throw Failure("timed out after " + std::to_string(static_cast<int>(timeout_s)) + " s waiting for " + what +
                  " (page state: " + Eval("JSON.stringify({frames: window.halfdr && halfdr.frames, closed: "
                                          "window.halfdr && halfdr.closed, banner: "
                                          "document.getElementById('banner').textContent})").dump() + ")");
  }

  // Waits for `n` more frames drawn.
  void WaitFrames(int n, const std::string& what) {
    const int start = Eval("halfdr.frames").get<int>();
    WaitFor("halfdr.frames >= " + std::to_string(start + n), 60, what);
  }

  void Screenshot(const fs::path& file) {
    const json shot = tools_->Call("Page.captureScreenshot", {{"format", "png"}}, session_);
    std::ofstream(file, std::ios::binary) << Base64Decode(shot["data"].get<std::string>());
  }

 private:
  DevTools* tools_;
  std::string session_;
};

std::string FindChromium() {
  if (const char* given = std::getenv("HALFDR_CHROMIUM"); given != nullptr && *given != '\0') return given;
  for (const char* name : {"chromium-headless-shell", "chromium", "chromium-browser"}) {
    for (const char* dir : {"/usr/bin", "/usr/local/bin"}) {
      const fs::path path = fs::path(dir) / name;
      if (fs::exists(path)) return path.string();
    }
  }
  return "";
}

// Waits for serve's port file; fails when serve has stopped.
int WaitForPort(const fs::path& file, const Child& serve, const fs::path& err) {
  for (int i = 0; i < 600; ++i) {
    std::ifstream in(file);
    int port = 0;
    if (in >> port && port > 0) return port;
    if (!serve.Running()) {
      std::ifstream e(err);
      throw Failure("halfdr serve stopped before listening: " + std::string(std::istreambuf_iterator<char>(e), {}));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  throw Failure("halfdr serve did not listen within 60 s");
}

// The share of pixels whose color differs by more than 30 levels (summed over B, G, R)
// between two canvas snapshots the page holds.
constexpr const char* kHelpers = R"js(
window.test = {
  snap() {
    const c = document.getElementById('view');
    return c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  },
  differ(a, b) {
    let n = 0;
    for (let i = 0; i < a.length; i += 4) {
      if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 30) n++;
    }
    return n / (a.length / 4);
  },
  alpha(v) {
    const a = document.getElementById('alpha');
    a.focus();
    a.value = v;
    a.dispatchEvent(new Event('input'));
  }
};
true
)js";

// Sets the alpha control as a user drags it, and waits for the frame drawn with it.
void SetAlpha(Page& page, const char* value) {
  const int before = page.Eval("halfdr.frames").get<int>();
  page.Eval(std::string("test.alpha(") + value + ")");
  page.WaitFor(std::string("halfdr.status.alpha === ") + value + " && halfdr.frames > " + std::to_string(before), 30,
               std::string("the frame drawn at alpha ") + value);
}

// The scene's frame 135 alone: once the input has ended, serve shows its last frame again
// whenever a control changes, so each picture below is of the same frame.
void Controls(Page& page) {
  page.WaitFor("window.halfdr && halfdr.frames >= 1", 90, "the first frame on the canvas");
  std::printf("ok: the page loads and the frame arrives\n");
  page.Eval(kHelpers);

  SetAlpha(page, "0");
  page.Eval("test.a0 = test.snap(); true");
  SetAlpha(page, "0.05");
  SetAlpha(page, "0");
  const double same = page.Eval("test.differ(test.a0, test.snap())").get<double>();
  if (same > 0.005) throw Failure("the same frame at the same alpha changed " + std::to_string(100 * same) + " % of the pixels");
  std::printf("ok: the same frame at alpha 0 gives the same picture (%.3f %% of the pixels differ)\n", 100 * same);

  SetAlpha(page, "1");
  const double changed = page.Eval("test.differ(test.a0, test.snap())").get<double>();
  // The arm covers 7.8 % of the center view at this frame.
  if (changed < 0.03) throw Failure("alpha 0 to 1 changed only " + std::to_string(100 * changed) + " % of the pixels");
  std::printf("ok: the alpha control changes the image (%.1f %% of the pixels from alpha 0 to 1)\n", 100 * changed);

  const int before = page.Eval("halfdr.frames").get<int>();
  page.Eval("test.a1 = test.snap(); document.getElementById('classmap').click(); true");
  page.WaitFor("halfdr.frames > " + std::to_string(before), 30, "the frame drawn as the class map");
  const double class_changed = page.Eval("test.differ(test.a1, test.snap())").get<double>();
  const bool legend = page.Eval("getComputedStyle(document.getElementById('legend')).display !== 'none'").get<bool>();
  if (class_changed < 0.3 || !legend) {
    throw Failure("the class map changed " + std::to_string(100 * class_changed) + " % of the pixels, legend " +
                  (legend ? "shown" : "hidden"));
  }
  std::printf("ok: the class map replaces the image (%.0f %% of the pixels) and shows its legend\n", 100 * class_changed);
  // Back to the half-DR image at opacity 0.3, for the screenshot.
  const int shown = page.Eval("halfdr.frames").get<int>();
  page.Eval("document.getElementById('classmap').click(); true");
  page.WaitFor("halfdr.frames > " + std::to_string(shown), 30, "the half-DR image again");
  SetAlpha(page, "0.3");
  page.Eval("document.getElementById('alpha').blur(); true");
}

void SensorLost(Page& page) {
  page.WaitFor("window.halfdr && halfdr.frames >= 3", 90, "three frames on the canvas");
  std::printf("ok: frames arrive from the simulated sensors\n");
  page.WaitFor("document.getElementById('banner').textContent.includes('right sensor is lost')", 90,
               "the banner of the lost right sensor");
  std::printf("ok: the banner says: %s\n", page.Eval("document.getElementById('banner').textContent").get<std::string>().c_str());
  page.WaitFrames(5, "frames after the right sensor was lost");
  const json sensors = page.Eval("halfdr.status.sensors");
  if (sensors["right"] != "lost" || sensors["left"] != "ok") throw Failure("sensors: " + sensors.dump());
  std::printf("ok: the stream goes on one-sided (sensors %s)\n", sensors.dump().c_str());
}

int Main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: serve_browser controls|sensor_lost HALFDR SOURCE_DIR WORK_DIR\n");
    return 2;
  }
  const std::string scenario = argv[1];
  const std::string halfdr = argv[2];
  const fs::path src = argv[3];
  const fs::path work = argv[4];
  const std::string chromium = FindChromium();
  if (chromium.empty()) {
    std::printf("skipped: no Chromium (tools/setup test installs chromium-headless-shell)\n");
    return 77;
  }
  fs::remove_all(work);
  fs::create_directories(work);
  const fs::path port_file = work / "port";
  std::vector<std::string> args = {halfdr, "serve", "--port", "0", "--port-file", port_file.string()};
  std::vector<std::string> env;
  if (scenario == "controls") {
    for (const char* a : {"--scene", "", "--frames", "135:136"}) args.emplace_back(a);
    args[args.size() - 3] = (src / "scenes/paper_debris.yaml").string();
  } else if (scenario == "sensor_lost") {
    for (const std::string& a : {std::string("--driver"), std::string("openni2"), std::string("--uris"),
                                 std::string("halfdr-sim://left,halfdr-sim://center,halfdr-sim://right"),
                                 std::string("--rig"), (src / "scenes/rigs/paper_rig.yaml").string(),
                                 std::string("--joints"), (src / "robots/hp3j/debris_removal_orbit.yaml").string()}) {
      args.push_back(a);
    }
    env = {"HALFDR_SIM_SCENE=" + (src / "scenes/paper_debris.yaml").string(), "HALFDR_SIM_FPS=10",
           "HALFDR_SIM_FRAMES=100:220", "HALFDR_SIM_UNPLUG=right@130"};
  } else {
    std::fprintf(stderr, "serve_browser: unknown scenario %s\n", scenario.c_str());
    return 2;
  }
  Child serve(args, env, work / "serve.out", work / "serve.err");
  const int port = WaitForPort(port_file, serve, work / "serve.err");

  int to_browser[2], from_browser[2];
  if (pipe(to_browser) != 0 || pipe(from_browser) != 0) throw Failure("pipe failed");
  Child browser({chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--remote-debugging-pipe",
                 "--user-data-dir=" + (work / "chromium").string(), "about:blank"},
                {}, work / "chromium.out", work / "chromium.err", to_browser[0], from_browser[1]);
  close(to_browser[0]);
  close(from_browser[1]);
  DevTools tools(to_browser[1], from_browser[0]);
  Page page(&tools, "http://127.0.0.1:" + std::to_string(port) + "/");
  if (scenario == "controls") Controls(page);
  if (scenario == "sensor_lost") SensorLost(page);
  if (const char* shot = std::getenv("HALFDR_SCREENSHOT"); shot != nullptr && *shot != '\0') {
    page.Screenshot(shot);
    std::printf("wrote %s\n", shot);
  }
  close(to_browser[1]);
  browser.Stop();
  const int status = serve.Stop();
  if (status != 0) throw Failure("halfdr serve exited with " + std::to_string(status) + " on SIGINT");
  std::printf("ok: halfdr serve stopped on SIGINT with status 0\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::printf("FAIL: %s\n", e.what());
    return 1;
  }
}
