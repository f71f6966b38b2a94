#pragma once

// A frame source read one frame ahead on a thread of its own (read_ahead.h): while the
// pipeline runs a frame, the next is read (a dataset's images decoded) or simulated. For
// sources that are not live: a live source's frames come when the sensors give them, and
// reading ahead would only age them.

#include "halfdr/common/read_ahead.h"
#include "halfdr/input/frame_source.h"

namespace halfdr {

// `from` into `to`, images and all, in to's own memory where its images have the size and
// type already.
void CopyTriplet(const Triplet& from, Triplet* to);

class PrefetchFrameSource final : public FrameSource {
 public:
  // Reads `source` ahead (it must outlive this object) from the first call to Next.
  explicit PrefetchFrameSource(FrameSource* source);

  const Rig& rig() const override { return source_->rig(); }
  std::filesystem::path urdf_path() const override { return source_->urdf_path(); }
  Eigen::Isometry3d X_WBase() const override { return source_->X_WBase(); }
  RgbdView PastView() const override { return source_->PastView(); }
  int num_frames() const override { return source_->num_frames(); }
  // The source's next triplet, as its own Next gives it (a copy, in buffers of this
  // object's); the one after starts being read. The images `triplet` held before are
  // reused for a later frame: nothing of them may be kept (a copy, cv::Mat::clone, may).
  bool Next(Triplet* triplet) override { return ahead_.Next(triplet); }

 private:
  FrameSource* source_;
  ReadAhead<Triplet> ahead_;
};

}  // namespace halfdr
