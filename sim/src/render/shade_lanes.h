#pragma once

// Shading of a packet's hits on one textured material under flat lighting, lane-parallel
// (private to sim/src/render). The same arithmetic as Shader::Shade, in the same order, so
// the bytes are the same whatever the instruction set (docs/method.md#simulator). Highway
// compiles it for several x86 instruction sets, and the widest the processor has runs
// (halfdr/common/simd.h); HALFDR_SIMD=baseline, or SetShadeLanesPortable, picks the build
// for baseline x86-64.

#include <array>
#include <cstdint>

#include "embree_scene.h"
#include "halfdr/sim/scene/texture.h"

namespace halfdr::sim {

// Up to kPacketSize hits in structure-of-arrays form; lanes past `count` are ignored.
struct TexturedHits {
  int count = 0;
  // The ray (origin + t dir, t the depth in metres) and the hit triangle's unit normal.
  alignas(64) std::array<float, kPacketSize> t{}, dir_x{}, dir_y{}, dir_z{}, n_x{}, n_y{}, n_z{};
  // The triangle's texture map uv = A p_W + b (Surface::UvMap), wrapped when wrap != 0.
  alignas(64) std::array<float, kPacketSize> a00{}, a01{}, a02{}, a10{}, a11{}, a12{}, b0{}, b1{};
  alignas(64) std::array<float, kPacketSize> texels_per_metre{}, wrap{};
  // The light on the triangle's front and back (Surface::light).
  alignas(64) std::array<float, kPacketSize> light_front{}, light_back{};
};

struct ShadeLanesConstants {
  float origin_x, origin_y, origin_z;  // the rays' common origin
  float fx;                            // the camera's focal length, pixels
  const Texture::MipTable* mips;
  const std::int32_t* srgb;            // Shader's linear-to-sRGB table, kSrgbSteps + 1 entries
  int srgb_steps;
};

// The 8-bit BGR color of each hit, 3 bytes per lane from bgr[0].
void ShadeTexturedHits(const TexturedHits& hits, const ShadeLanesConstants& constants, std::uint8_t* bgr);

// Which build ShadeTexturedHits runs: the best the CPU has (the default) or the portable one.
// For tests that compare the two.
void SetShadeLanesPortable(bool portable);
// The instruction-set level ShadeTexturedHits is allowed (halfdr/common/simd.h), for messages.
const char* ShadeLanesTarget();

}  // namespace halfdr::sim
