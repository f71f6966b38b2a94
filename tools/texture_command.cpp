// halfdr texture: generate the simulator's textures.

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "cli_checks.h"
#include "commands.h"
#include "halfdr/common/images.h"
#include "halfdr/common/error.h"
#include "halfdr/sim/scene/texture.h"

namespace halfdr::cli {

void AddTextureCommand(CLI::App& app) {
  struct Options {
    std::string out;
    sim::BrickWallSpec spec;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand("texture", "Generate the simulator's textures");
  command->require_subcommand(1);
  CLI::App* brick = command->add_subcommand(
      "brick",
      "Write the brick wall of the paper's board; the defaults make "
      "scenes/textures/brick_wall.png (1 px per mm of the 1000 x 800 mm board)");
  brick->add_option("--out", options->out, "PNG file to write")->required();
  brick->add_option("--seed", options->spec.seed, "Seed of the wall's random layout and colors")
      ->capture_default_str();
  brick->add_option("--width", options->spec.width_px, "Width in pixels")
      ->capture_default_str()
      ->check(InRange(1, 16384, true));
  brick->add_option("--height", options->spec.height_px, "Height in pixels")
      ->capture_default_str()
      ->check(InRange(1, 16384, true));
  brick->callback([options] {
    // The extension picks OpenCV's encoder; anything but PNG would be lossy or unknown.
    std::string extension = std::filesystem::path(options->out).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension != ".png") {
      throw InputError(options->out +
                       ": cannot write the image (expected a file name ending in .png)");
    }
    const cv::Mat wall = sim::GenerateBrickWall(options->spec);
    WritePng(options->out, wall);
    std::printf("wrote %s: brick wall, %d x %d px, seed %llu\n", options->out.c_str(), wall.cols,
                wall.rows, static_cast<unsigned long long>(options->spec.seed));
  });
}

}  // namespace halfdr::cli
