#pragma once

// --frames A:B for the commands that go through an orbit's frames: the simulation
// library's FrameRange, which a sweep grid's frames: uses too.

#include "halfdr/sim/scene/frame_range.h"

namespace halfdr::cli {

using sim::FrameRange;
using sim::ParseFrames;

}  // namespace halfdr::cli
