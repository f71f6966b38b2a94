#pragma once

// The simulated dataset: what `halfdr render` writes into a dataset directory (dataset.h)
// beyond the sensors' views. `halfdr eval --dataset` reads its truth back through
// DatasetTruthSource (halfdr/eval/dataset_truth.h), whose names (halfdr/eval/truth.h) it
// writes; the label images are the simulator's own.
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

}  // namespace halfdr::sim
