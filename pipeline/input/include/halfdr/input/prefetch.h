#pragma once

// A frame source read one frame ahead on a thread of its own: while the pipeline runs a
// frame, the next is read (a dataset's images decoded) or simulated. The frames, their
// order and every byte of them are the source's own; an error the source throws reaches the
// caller at the frame it belongs to. For sources that are not live: a live source's frames
// come when the sensors give them, and reading ahead would only age them.

#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "halfdr/input/frame_source.h"

namespace halfdr {

class PrefetchFrameSource final : public FrameSource {
 public:
  // Reads `source` ahead (it must outlive this object) from the first call to Next.
  explicit PrefetchFrameSource(FrameSource* source);
  // Waits for the frame being read, then ends the thread.
  ~PrefetchFrameSource() override;
  PrefetchFrameSource(const PrefetchFrameSource&) = delete;
  PrefetchFrameSource& operator=(const PrefetchFrameSource&) = delete;

  const Rig& rig() const override { return source_->rig(); }
  std::filesystem::path urdf_path() const override { return source_->urdf_path(); }
  Eigen::Isometry3d X_WBase() const override { return source_->X_WBase(); }
  RgbdView PastView() const override { return source_->PastView(); }
  int num_frames() const override { return source_->num_frames(); }
  // The source's next triplet, as its own Next gives it (a copy, in buffers of this
  // object's); the one after starts being read. The images `triplet` held before are
  // reused for a later frame: nothing of them may be kept (a copy, cv::Mat::clone, may).
  bool Next(Triplet* triplet) override;

 private:
  void Loop();

  FrameSource* source_;
  std::mutex mutex_;
  std::condition_variable changed_;
  Triplet read_;             // what the source gave, perhaps in its own buffers
  Triplet ahead_;            // a copy of it in buffers of ours, when ready_
  bool wanted_ = false;      // the thread is to read the next frame into ahead_
  bool ready_ = false;       // ahead_ holds the next frame (or its end, or its error)
  bool more_ = true;         // the source's Next gave a frame
  bool finished_ = false;    // the source ended or failed: the thread has stopped
  bool closing_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace halfdr
