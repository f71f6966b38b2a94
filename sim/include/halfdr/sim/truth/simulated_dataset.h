#pragma once

// The simulated dataset: what `halfdr render` writes into a dataset directory (dataset.h)
// beyond the sensors' views, and what `halfdr eval --dataset` reads back as the ground
// truth. This file owns the image names; a new render output is added here only.
//
// Per frame, besides the dataset's own CAMERA_color and CAMERA_depth:
//   CAMERA_label           16-bit label image (Simulator::labels())
//   CAMERA_arm_mask        255 where the arm is in that camera
//   armfree_CAMERA_color   the same instant without the arm
//   armfree_CAMERA_depth
//   truth_class            center camera, an OcclusionClass per pixel
//   changed_center         255 where the arm-free view is not what the past image shows
//                          (all zeros while nothing has changed)

#include <string>
#include <vector>

#include "halfdr/input/dataset.h"
#include "halfdr/input/frame_source.h"
#include "halfdr/sim/render/simulator.h"

namespace halfdr::sim {

// What dataset.yaml says of a simulated scene: its name, rate, robot, labels, truth
// classes and the list of images above.
DatasetInfo SimulatedDatasetInfo(const Simulator& simulator);

// Writes a rendered frame's views, arm-free views, masks and truth.
void WriteSimulatedFrame(const SimulatedFrame& frame, DatasetWriter* writer);

// Frame i of a dataset written by WriteSimulatedFrame, in the simulator's form: the views
// from `triplet` (read from the same dataset), the arm masks, the center's arm-free view,
// the truth classes and the changed region (empty when nothing has changed). Throws
// InputError naming the file when an image is missing.
void ReadSimulatedFrame(const DatasetReader& reader, int i, const Triplet& triplet, SimulatedFrame* frame);

}  // namespace halfdr::sim
