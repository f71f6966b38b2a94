#include "stop_signals.h"

#include <atomic>
#include <csignal>

namespace halfdr::cli {

namespace {

std::atomic<LiveFrameSource*> g_source{nullptr};
std::atomic<int> g_signal{0};
// Guards alive, so that one held inside another (a sweep's evaluations) leaves the
// handlers to the outermost. Guards are made and ended on the main thread.
int g_depth = 0;

extern "C" void HandleStopSignal(int signal_number) {
  int none = 0;
  if (!g_signal.compare_exchange_strong(none, signal_number)) {
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
    return;
  }
  if (LiveFrameSource* source = g_source.load()) source->RequestStop();
}

}  // namespace

StopOnSignals::StopOnSignals(LiveFrameSource* source) : previous_source_(g_source.load()) {
  if (source != nullptr) g_source.store(source);
  if (g_depth++ == 0) {
    std::signal(SIGINT, HandleStopSignal);
    std::signal(SIGTERM, HandleStopSignal);
  }
}

StopOnSignals::~StopOnSignals() {
  g_source.store(previous_source_);
  if (--g_depth == 0) {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  }
}

bool StopOnSignals::stopped() { return g_signal.load() != 0; }

int StopOnSignals::signal_number() { return g_signal.load(); }

Interrupted::Interrupted(int signal_number, const std::string& what_was_done)
    : std::runtime_error(std::string("stopped by ") + (signal_number == SIGINT ? "SIGINT" : "SIGTERM") + ": " +
                         what_was_done),
      signal_number_(signal_number) {}

void ThrowIfStopped(const std::string& what_was_done) {
  if (StopOnSignals::stopped()) throw Interrupted(StopOnSignals::signal_number(), what_was_done);
}

}  // namespace halfdr::cli
