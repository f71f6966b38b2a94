// halfdr render: simulate a scene along its orbit and write a dataset directory.

#include <array>
#include <cstdio>
#include <map>
#include <memory>

#include "cli_checks.h"
#include "commands.h"
#include "halfdr/input/dataset.h"
#include "halfdr/common/error.h"
#include "halfdr/sim/render/simulator.h"
#include "halfdr/sim/truth/simulated_dataset.h"
#include "frame_range.h"
#include "progress.h"
#include "stop_signals.h"

namespace halfdr::cli {

namespace {

// One warning per (link, body) pair: when the contact starts and ends and how deep it gets.
struct ContactSpan {
  double first_s = 0;
  double last_s = 0;
  double deepest_m = 0;
  double deepest_at_s = 0;
};

}  // namespace

namespace {

struct RenderOptions {
  std::string scene;
  std::string out;
  std::string frames;
  int every = 1;
  bool overwrite = false;
};

// What render reports of the frames it wrote: the arm's contacts, and the true classes of
// the center view's pixels.
struct RenderTally {
  std::map<std::pair<std::string, std::string>, ContactSpan> contacts;
  std::array<std::int64_t, 6> class_pixels{};  // by OcclusionClass, center camera
  int frames_with_arm = 0;

  void Add(const sim::SimulatedFrame& frame) {
    std::array<std::int64_t, 6> counts{};
    for (auto it = frame.truth_class.begin<std::uint8_t>(); it != frame.truth_class.end<std::uint8_t>(); ++it) {
      ++counts[std::min<std::size_t>(*it, counts.size() - 1)];
    }
    for (std::size_t k = 0; k < counts.size(); ++k) class_pixels[k] += counts[k];
    if (frame.truth_class.total() > static_cast<std::size_t>(counts[0])) ++frames_with_arm;
    for (const sim::ArmContact& contact : frame.contacts) {
      auto [it, inserted] = contacts.try_emplace({contact.arm_link, contact.body});
      ContactSpan& span = it->second;
      if (inserted) span.first_s = frame.t_s;
      span.last_s = frame.t_s;
      if (contact.penetration_m > span.deepest_m) {
        span.deepest_m = contact.penetration_m;
        span.deepest_at_s = frame.t_s;
      }
    }
  }

  void PrintContacts() const {
    for (const auto& [pair, span] : contacts) {
      std::fprintf(stderr,
                   "halfdr: warning: arm link %s hits %s from t = %.2f s to %.2f s (deepest %.0f mm at t = %.2f s)\n",
                   pair.first.c_str(), pair.second.c_str(), span.first_s, span.last_s, 1e3 * span.deepest_m,
                   span.deepest_at_s);
    }
  }

  void PrintClasses(const sim::Scene& scene, int frames_written) const {
    std::int64_t arm_pixels = 0;
    for (std::size_t k = 1; k < class_pixels.size(); ++k) arm_pixels += class_pixels[k];
    const double image_pixels = static_cast<double>(scene.rig.center().width() * scene.rig.center().height());
    std::printf("center view: the arm is in %d of %d frames, %.1f%% of their pixels on average\n", frames_with_arm,
                frames_written,
                frames_with_arm > 0 ? 100.0 * static_cast<double>(arm_pixels) / (static_cast<double>(frames_with_arm) * image_pixels)
                                    : 0.0);
    if (arm_pixels > 0) {
      std::printf("behind the arm:");
      for (std::size_t k = 1; k < class_pixels.size(); ++k) {
        std::printf(" %s %.1f%%", ToString(static_cast<OcclusionClass>(k)),
                    100.0 * static_cast<double>(class_pixels[k]) / static_cast<double>(arm_pixels));
      }
      std::printf("\n");
    }
  }
};

void RunRender(const RenderOptions& options) {
  const sim::Scene scene = sim::Scene::Load(options.scene);
  const FrameRange range = ParseFrames(options.frames, scene.orbit.num_frames());
  sim::Simulator simulator(scene);

  const DatasetInfo info = sim::SimulatedDatasetInfo(simulator);
  DatasetWriter writer(options.out, scene.rig, scene.robot.urdf_path(), info, options.overwrite);
  writer.WritePastView({simulator.past_view().color_bgr, simulator.past_view().depth_mm, cv::Mat()});

  RenderTally tally;
  const int count = (range.end - range.begin + options.every - 1) / options.every;
  Progress progress("render", count);
  int done = 0;
  const StopOnSignals stop_on_signals;
  for (int index = range.begin; index < range.end; index += options.every) {
    ThrowIfStopped(std::to_string(writer.frames_written()) + " of " + std::to_string(count) + " frames written to " +
                   options.out + ", each whole");
    const sim::SimulatedFrame frame = simulator.Render(index);
    sim::WriteSimulatedFrame(frame, &writer);
    tally.Add(frame);
    progress.Update(++done);
  }
  progress.Finish();
  tally.PrintContacts();
  std::printf("wrote %d frames of scene \"%s\" to %s in %.1f s\n", writer.frames_written(), scene.name.c_str(),
              options.out.c_str(), progress.Elapsed());
  tally.PrintClasses(scene, writer.frames_written());
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* render = app.add_subcommand(
      "render", "Simulate a scene along its orbit and write a dataset directory (RGB-D triplets, arm-free views, ground truth)");
  render->add_option("--scene", options->scene, "Scene file")->required();
  render->add_option("--out", options->out, "Output dataset directory")->required();
  render->add_option("--frames", options->frames, "Frames A:B (A to B-1), A: or A; default all");
  render->add_option("--every", options->every, "Keep every N-th frame")->check(AtLeast(1, true));
  render->add_flag("--overwrite", options->overwrite, "Replace a dataset already in --out");
  render->callback([options] { RunRender(*options); });
}

}  // namespace halfdr::cli
