#pragma once

// The largest inputs halfdr accepts, checked when a file or an option is read, before
// anything is allocated for it. Each limit's error names it; docs/formats.md, "Limits", lists
// them all.

#include <cstdint>

namespace halfdr::limits {

// A text input (YAML, URDF, CSV) read whole.
inline constexpr std::int64_t kMaxTextFileBytes = 64LL << 20;
// A camera image's width or height, in pixels (the Xtion's largest mode is 1280x1024).
inline constexpr int kMaxImageSide = 8192;
// Frames of an orbit, a dataset or a sweep's run.
inline constexpr std::int64_t kMaxFrames = 1000000;
// An orbit's frame rate and length.
inline constexpr double kMaxRateHz = 1000;
inline constexpr double kMaxOrbitSeconds = 86400;
// A scene: its static bodies, its debris blocks, the triangles of all its meshes and the
// arm's, and how far from the world origin anything may lie or reach (a metre scale;
// Embree traces in single precision).
inline constexpr int kMaxBodies = 1000;
inline constexpr int kMaxDebris = 200;
inline constexpr std::int64_t kMaxTriangles = 10000000;
inline constexpr double kMaxExtentM = 1000;

// A lens distortion coefficient's magnitude (OpenCV's k1.., p1, p2): real lenses, the rational
// model's wide angles included, stay well within it.
inline constexpr double kMaxDistortion = 100;

}  // namespace halfdr::limits
