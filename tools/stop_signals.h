#pragma once

// Stopping cleanly on Ctrl-C (SIGINT) or SIGTERM. A command that writes frames holds a
// StopOnSignals while it runs and asks stopped() once per frame: it finishes the frame it
// is writing, so that everything written stays whole, and stops. A second signal kills
// the process at once. Outside a StopOnSignals the signals keep their default action;
// guards may nest (the outermost one installs and restores the handlers).

#include <stdexcept>
#include <string>

#include "halfdr/input/openni2_source.h"

namespace halfdr::cli {

class StopOnSignals {
 public:
  // `source`, when given, is asked to stop handing out frames (its Next() returns false).
  explicit StopOnSignals(LiveFrameSource* source = nullptr);
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

  static bool stopped();
  // The signal that asked to stop, 0 when none did.
  static int signal_number();

 private:
  LiveFrameSource* previous_source_;
};

// Thrown by a command a signal stopped before it finished; main prints the message and
// exits with 128 + the signal's number, as a shell reports a process the signal ended.
class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal_number, const std::string& what_was_done);
  int signal_number() const { return signal_number_; }

 private:
  int signal_number_;
};

// Throws Interrupted, saying what_was_done ("12 of 271 frames written to ds"), when a
// signal asked to stop.
void ThrowIfStopped(const std::string& what_was_done);

}  // namespace halfdr::cli
