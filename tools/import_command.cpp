// halfdr import stereo: a stereo benchmark pair with true disparities as a one-sided
// dataset with truth (halfdr/eval/stereo_import.h), ready for `halfdr run --use-masks` and
// `halfdr eval --dataset --use-masks`.

#include <cstdio>
#include <memory>

#include "commands.h"
#include "halfdr/eval/stereo_import.h"

namespace halfdr::cli {

void AddImportCommand(CLI::App& app) {
  CLI::App* import = app.add_subcommand("import", "Turn other data into halfdr datasets");
  import->require_subcommand(1);
  auto options = std::make_shared<StereoImportOptions>();
  CLI::App* stereo = import->add_subcommand(
      "stereo", "A rectified stereo pair with true disparities (Middlebury layout) as a one-sided dataset: center = "
                "the right view with an arm painted in, left = the left view");
  stereo->add_option("--left", options->left_image, "Left view (e.g. im2.png)")->required();
  stereo->add_option("--right", options->right_image, "Right view (e.g. im6.png): the center camera")->required();
  stereo->add_option("--left-disparity", options->left_disparity, "Left view's true disparity map (e.g. disp2.pgm)")->required();
  stereo->add_option("--right-disparity", options->right_disparity, "Right view's true disparity map (e.g. disp6.pgm)")->required();
  stereo->add_option("--disparity-scale", options->disparity_scale, "Stored value per pixel of disparity (0 = unknown)")
      ->capture_default_str();
  stereo->add_option("--focal-px", options->focal_px, "Focal length f in pixels (depth z = f b / d)")->capture_default_str();
  stereo->add_option("--baseline-mm", options->baseline_mm, "Baseline b in millimetres")->capture_default_str();
  stereo->add_option("--arm-mask", options->arm_mask, "The arm's mask in the right view (8-bit, 255 = arm); default a synthetic arm");
  stereo->add_option("--seed", options->seed, "Seed of the synthetic arm")->capture_default_str();
  stereo->add_option("--arm-disparity-margin-px", options->arm_disparity_margin_px,
                     "The arm's disparity above the largest of the background it covers")
      ->capture_default_str();
  stereo->add_option("--truth-tolerance-px", options->truth_tolerance_px,
                     "True classes: the left view sees a point when its disparity there agrees within this")
      ->capture_default_str();
  stereo->add_flag("--past", options->past_image, "Also write the right view as the past image (a static scene seen before the arm came)");
  stereo->add_option("--name", options->name, "The dataset's scene name (default: the right view's file name)");
  stereo->add_option("--out", options->out, "Output dataset directory")->required();
  stereo->add_flag("--overwrite", options->overwrite, "Replace a dataset already in --out");
  stereo->callback([options] {
    const StereoImportReport r = ImportStereoPair(*options);
    const auto share = [&](std::int64_t k) { return 100.0 * static_cast<double>(k) / static_cast<double>(r.arm_pixels); };
    std::printf("imported %dx%d: %lld arm pixels (arm disparity %.2f px): the left view sees %.1f%%, hides %.1f%%, "
                "%.1f%% without true disparity\nwrote %s\n",
                r.width, r.height, static_cast<long long>(r.arm_pixels), r.arm_disparity_px, share(r.left_sees),
                share(r.hidden), share(r.unknown), options->out.string().c_str());
  });
}

}  // namespace halfdr::cli
