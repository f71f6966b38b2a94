#pragma once

// glibc picks its libm functions (sin, cos, exp, log, pow, atan2, ...) by processor: with
// FMA and AVX2 it runs variants that round differently in the last place from the baseline
// ones. OpenCV's calibration (halfdr calibrate) iterates on such values, and its results
// differed by ~1e-15 with and without them; the rest of halfdr's outputs do not depend on
// them (docs/method.md#the-same-bytes-on-every-machine).
//
// RestartWithPortableLibm starts the program again (execv of /proc/self/exe with the same
// arguments) with glibc's tunables set so that it picks the baseline variants on every
// processor (GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4, added to the caller's own),
// unless that was already done (HALFDR_PORTABLE_LIBM set). glibc reads its tunables only
// when a program starts, hence the restart; call it first thing in main, before any thread.
// Returns only when no restart was needed or the restart failed (then nothing changes).

namespace halfdr {

void RestartWithPortableLibm(char** argv);

// Whether this process runs with the portable variants (after RestartWithPortableLibm).
bool PortableLibm();

}  // namespace halfdr
