// The sensor noise's rows, many pixels at a time (sim/src/sensor/noise_lanes.cpp),
// against its per-pixel definition NoisyDepthPixel (noise_lanes.h), in the widest build the
// processor runs and in the baseline build: random depths (holes, far depths beyond the
// tables, steps), flags, lost windows, angle ratios and bits, with each part on and off
// and both compositions;
// the edge row against EdgeFlag; and the color noise's row against NoisyColorPixel.
#include "sensor/noise_lanes.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "halfdr/common/random.h"
#include "test_support.h"

namespace halfdr::sim {
namespace {

constexpr int kWidth = 53;  // not a whole number of vectors: the row's last pixels too
constexpr int kHeight = 9;

struct Data {
  std::vector<std::uint16_t> perfect;
  std::vector<std::uint8_t> flags, lost;
  std::vector<float> ratio, normal, sigma_mm, angle_mm;
  std::vector<std::int32_t> quantized;
  std::vector<std::uint64_t> bits;
};

Data MakeData(Random& random) {
  Data d;
  d.perfect.resize(kWidth * kHeight + kGatherPadBytes);
  d.flags.resize(kWidth * kHeight + kGatherPadBytes);
  const int windows_u = (kWidth + kWindow - 1) / kWindow;
  const int windows_v = (kHeight + kWindow - 1) / kWindow;
  d.lost.resize(static_cast<std::size_t>(windows_u * windows_v + kGatherPadBytes));
  d.ratio.resize(static_cast<std::size_t>(windows_u * windows_v));
  for (int i = 0; i < kWidth * kHeight; ++i) {
    const double kind = random.Uniform();
    d.perfect[static_cast<std::size_t>(i)] = kind < 0.15   ? 0
                                             : kind < 0.2  ? static_cast<std::uint16_t>(random.Uniform(16000, 40000))
                                             : kind < 0.25 ? static_cast<std::uint16_t>(random.Uniform(1, 30))
                                                           : static_cast<std::uint16_t>(random.Uniform(400, 4000));
    d.flags[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(random.Uniform() < 0.8 ? 0 : 1 + (random.Next() % 3));
  }
  for (std::size_t i = 0; i + kGatherPadBytes < d.lost.size(); ++i) d.lost[i] = random.Uniform() < 0.2 ? 1 : 0;
  for (float& r : d.ratio) r = static_cast<float>(random.Uniform(0, 8));
  d.normal.resize(kNormalSteps);
  for (float& n : d.normal) n = static_cast<float>(random.Uniform(-3.5, 3.5));
  d.sigma_mm.resize(kDepthTableMm);
  d.angle_mm.resize(kDepthTableMm);
  d.quantized.resize(kDepthTableMm);
  for (int mm = 0; mm < kDepthTableMm; ++mm) {
    d.sigma_mm[static_cast<std::size_t>(mm)] = static_cast<float>(0.5 + 3e-6 * mm * mm);
    d.angle_mm[static_cast<std::size_t>(mm)] = static_cast<float>(0.1 / std::sqrt(1.0 + mm));
    d.quantized[static_cast<std::size_t>(mm)] = mm == 0 ? 0 : QuantizedMm(60000.0f, 0.125f, static_cast<float>(mm));
  }
  d.bits.resize(kWidth * kHeight);
  for (std::uint64_t& b : d.bits) b = random.Next();
  return d;
}

TEST(NoisyDepthTest, TheRowIsThePixelsDefinitionInEveryBuild) {
  Random random(31);
  const Data d = MakeData(random);
  int checked = 0, far = 0;
  for (const char* simd : {"", "baseline"}) {
    SCOPED_TRACE(std::string("HALFDR_SIMD=") + simd);
    ::setenv("HALFDR_SIMD", simd, 1);
    const NoisyDepthRowFn row_fn = ChooseNoisyDepthRow();
    for (int parts = 0; parts < 256; ++parts) {
      NoisyDepthInputs in;
      in.width = kWidth;
      in.height = kHeight;
      in.perfect = d.perfect.data();
      in.normal = d.normal.data();
      in.fb = 60000.0f;
      in.step = 0.125f;
      in.sigma_scale = 1.7f;
      in.edge_threshold = 30000;
      in.jitter = (parts & 1) != 0;
      if ((parts & 2) != 0) in.flags = d.flags.data();
      if ((parts & 4) != 0) {
        in.lost = d.lost.data();
        in.lost_stride = (kWidth + kWindow - 1) / kWindow;
      }
      if ((parts & 8) != 0) {
        in.ratio = d.ratio.data();
        in.ratio_stride = (kWidth + kWindow - 1) / kWindow;
      }
      if ((parts & 16) != 0) {
        in.sigma_mm = d.sigma_mm.data();
        in.angle_mm = (parts & 1) != 0 ? d.angle_mm.data() : nullptr;
      }
      if ((parts & 32) != 0) in.quantized = d.quantized.data();
      // The total composition: shifts onto the same surface, the quantization's share.
      if ((parts & 64) != 0) in.same_surface_mm = 300;
      if ((parts & 128) != 0) in.step_per_mm2 = 0.125f / 60000.0f;
      for (int v = 0; v < kHeight; ++v) {
        std::vector<std::uint64_t> bits(d.bits.begin() + v * kWidth, d.bits.begin() + (v + 1) * kWidth);
        std::vector<std::uint16_t> out(kWidth, 7);
        row_fn(in, v, bits.data(), out.data());
        for (int u = 0; u < kWidth; ++u) {
          const std::uint16_t z = d.perfect[static_cast<std::size_t>(v * kWidth + u)];
          const std::uint16_t expected = z == 0 ? kNoDepth : NoisyDepthPixel(in, u, v, bits[static_cast<std::size_t>(u)]);
          ASSERT_EQ(out[static_cast<std::size_t>(u)], expected) << "parts " << parts << ", pixel " << u << ", " << v;
          ++checked;
          far += expected > kDepthTableMm;
        }
      }
    }
  }
  ::unsetenv("HALFDR_SIMD");
  EXPECT_EQ(checked, 2 * 256 * kWidth * kHeight);
  EXPECT_GT(far, 100);  // depths beyond the tables were computed, not only looked up
}

TEST(EdgeRowTest, TheRowIsThePixelsDefinitionInEveryBuild) {
  Random random(12);
  // Three rows of depths with holes, small steps and jumps, around the threshold.
  std::vector<std::uint16_t> rows(3 * kWidth);
  for (std::uint16_t& z : rows) z = random.Uniform() < 0.1 ? 0 : static_cast<std::uint16_t>(1000 + random.Uniform(0, 60));
  rows[5] = 65535;
  int edges = 0;
  for (const char* simd : {"", "baseline"}) {
    SCOPED_TRACE(std::string("HALFDR_SIMD=") + simd);
    ::setenv("HALFDR_SIMD", simd, 1);
    for (int jump : {0, 25, 40, 70000, -1}) {
      std::vector<std::uint8_t> flags(kWidth, 9);
      ChooseEdgeRow()(rows.data(), rows.data() + kWidth, rows.data() + 2 * kWidth, kWidth, jump, flags.data());
      for (int u = 1; u + 1 < kWidth; ++u) {
        const std::uint8_t expected = EdgeFlag(rows.data(), rows.data() + kWidth, rows.data() + 2 * kWidth, u, u - 1, u + 1, jump);
        ASSERT_EQ(flags[static_cast<std::size_t>(u)], expected) << "jump " << jump << ", pixel " << u;
        edges += expected != 0;
      }
      EXPECT_EQ(flags[0], 9);  // the ends are the caller's
      EXPECT_EQ(flags[kWidth - 1], 9);
    }
  }
  ::unsetenv("HALFDR_SIMD");
  EXPECT_GT(edges, 50);
}

TEST(NoisyColorTest, TheRowIsThePixelsDefinitionInEveryBuild) {
  Random random(8);
  std::vector<std::int32_t> gained[3], noise16(kNormalSteps);
  for (auto& table : gained) {
    table.resize(256);
    for (int level = 0; level < 256; ++level) table[static_cast<std::size_t>(level)] = static_cast<std::int32_t>(random.Uniform(0.8, 1.25) * 16 * level);
  }
  for (std::int32_t& n : noise16) n = static_cast<std::int32_t>(random.Uniform(-200, 200));
  NoisyColorInputs in;
  for (int ch = 0; ch < 3; ++ch) in.gained[ch] = gained[ch].data();
  in.noise16 = noise16.data();
  std::vector<std::uint8_t> image(3 * kWidth);
  std::vector<std::uint64_t> bits(kWidth);
  for (std::uint8_t& c : image) c = static_cast<std::uint8_t>(random.Next());
  for (std::uint64_t& b : bits) b = random.Next();
  int clipped = 0;
  for (const char* simd : {"", "baseline"}) {
    SCOPED_TRACE(std::string("HALFDR_SIMD=") + simd);
    ::setenv("HALFDR_SIMD", simd, 1);
    std::vector<std::uint8_t> row = image, expected = image;
    ChooseNoisyColorRow()(in, kWidth, bits.data(), row.data());
    for (int u = 0; u < kWidth; ++u) NoisyColorPixel(in, bits[static_cast<std::size_t>(u)], expected.data() + 3 * u);
    for (std::size_t i = 0; i < row.size(); ++i) {
      ASSERT_EQ(row[i], expected[i]) << "byte " << i;
      clipped += expected[i] == 0 || expected[i] == 255;
    }
  }
  ::unsetenv("HALFDR_SIMD");
  EXPECT_GT(clipped, 4);  // the clamp at both ends was exercised
}

}  // namespace
}  // namespace halfdr::sim
