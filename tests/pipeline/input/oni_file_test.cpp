// The ONI record reader on the two real Kinect recordings beside the repository
// (../shared/data/real-oni, README.md there; skipped where absent), on copies of them cut
// short at every record boundary and at points inside records, and on small recordings
// built here byte by byte (docs/formats.md, "`.oni` recordings", gives the layout).

#include "halfdr/input/oni_file.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "halfdr/input/triplet_assembler.h"
#include "test_support.h"

namespace halfdr {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::ScratchDir;

constexpr int kDepth = static_cast<int>(StreamKind::kDepth);
constexpr int kColor = static_cast<int>(StreamKind::kColor);
constexpr double kKinectFps = 30;

fs::path RealOni(const std::string& name) { return fs::path(HALFDR_SHARED_DATA_DIR) / "real-oni" / name; }

#define SKIP_WITHOUT(file) \
  if (!fs::exists(file)) GTEST_SKIP() << (file) << " is absent: the real recordings are not tested here"

std::vector<std::int64_t> Timestamps(const OniStreamRecords& stream) {
  std::vector<std::int64_t> t;
  for (const OniFrameRecord& f : stream.frames) t.push_back(f.timestamp_us);
  return t;
}

std::vector<std::uint32_t> Numbers(const OniStreamRecords& stream) {
  std::vector<std::uint32_t> n;
  for (const OniFrameRecord& f : stream.frames) n.push_back(f.frame_number);
  return n;
}

TEST(OniFileTest, Kinect3djHoldsTwelveSteadyFramesOfEachStream) {
  const fs::path file = RealOni("kinect_3dj.oni");
  SKIP_WITHOUT(file);
  const OniFileRecords oni = ReadOniFile(file);
  EXPECT_EQ(oni.version, "1.0.1.0");
  EXPECT_FALSE(oni.positions_32bit);
  EXPECT_EQ(oni.max_timestamp_us, 378742);
  const OniStreamRecords& depth = oni.streams[kDepth];
  const OniStreamRecords& color = oni.streams[kColor];
  ASSERT_TRUE(depth.present && color.present);
  EXPECT_EQ(depth.node_name, "Depth1");
  EXPECT_EQ(depth.codec, "16zT");
  EXPECT_EQ(color.node_name, "Image1");
  EXPECT_EQ(color.codec, "JPEG");
  for (const OniStreamRecords* s : {&depth, &color}) {
    EXPECT_EQ(s->width, 640);
    EXPECT_EQ(s->height, 480);
    EXPECT_EQ(s->fps, 30);
    EXPECT_EQ(s->declared_frames, 12u);
    EXPECT_EQ(Numbers(*s), (std::vector<std::uint32_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}));
    EXPECT_TRUE(FindMissingFrames(*s, kKinectFps).empty());
  }
  // The sensor's clock, 33.3 to 33.4 ms apart: depth 11.7 ms after each color frame.
  EXPECT_EQ(Timestamps(depth), (std::vector<std::int64_t>{11680, 45049, 78419, 111788, 145157, 178526, 211896,
                                                          245265, 278634, 312003, 345373, 378742}));
  EXPECT_EQ(Timestamps(color), (std::vector<std::int64_t>{0, 33338, 66676, 100014, 133352, 166690, 200028, 233366,
                                                          266705, 300043, 333381, 366719}));
  EXPECT_EQ(DescribeFrames(depth, kKinectFps), "12 frames, 11.68 to 378.742 ms, none missing in the recording");
}

TEST(OniFileTest, KinectTabletopShowsThreeFramesMissingAfterItsFirstInBothStreams) {
  const fs::path file = RealOni("kinect_tabletop.oni");
  SKIP_WITHOUT(file);
  const OniFileRecords oni = ReadOniFile(file);
  EXPECT_EQ(oni.version, "1.0.0.6");
  EXPECT_TRUE(oni.positions_32bit);
  const OniStreamRecords& depth = oni.streams[kDepth];
  const OniStreamRecords& color = oni.streams[kColor];
  ASSERT_TRUE(depth.present && color.present);
  EXPECT_EQ(depth.codec, "16zT");
  EXPECT_EQ(color.codec, "JPEG");
  EXPECT_EQ(depth.fps, 30);
  // The recorder numbered the frames it got 1..4; the timestamps keep the sensor's clock,
  // which skips four periods after the first frame.
  EXPECT_EQ(Numbers(depth), (std::vector<std::uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(Numbers(color), (std::vector<std::uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(Timestamps(depth), (std::vector<std::int64_t>{5276, 138753, 172123, 205492}));
  EXPECT_EQ(Timestamps(color), (std::vector<std::int64_t>{0, 133353, 166691, 200029}));
  for (const OniStreamRecords* s : {&depth, &color}) {
    const std::vector<OniGap> gaps = FindMissingFrames(*s, kKinectFps);
    ASSERT_EQ(gaps.size(), 1u);
    EXPECT_EQ(gaps[0].after_frame, 1u);
    EXPECT_EQ(gaps[0].next_frame, 2u);
    EXPECT_EQ(gaps[0].missing, 3);
  }
  EXPECT_EQ(DescribeFrames(depth, kKinectFps),
            "4 frames, 5.276 to 205.492 ms, 3 of 7 missing in the recording (3 after frame 1: 133.477 ms to frame 2 at 30 Hz)");
}

// Copies `file` into `dir` and cuts the copy to each length, longest first; each must be
// refused with one message naming the copy and an offset.
void ExpectEveryCutRefused(const fs::path& file, const fs::path& dir, std::vector<std::uintmax_t> lengths) {
  const fs::path copy = dir / ("cut_" + file.filename().string());
  fs::copy_file(file, copy, fs::copy_options::overwrite_existing);
  std::sort(lengths.rbegin(), lengths.rend());
  for (std::uintmax_t length : lengths) {
    fs::resize_file(copy, length);
    const std::string message = testing::InputErrorOf([&] { ReadOniFile(copy); });
    EXPECT_THAT(message, HasSubstr(copy.string() + ": offset ")) << "cut at " << length;
    EXPECT_THAT(message, HasSubstr("expected")) << "cut at " << length;
  }
}

TEST(OniFileTest, RealRecordingsCutShortAnywhereAreRefusedWithTheOffset) {
  const ScratchDir dir;
  for (const char* name : {"kinect_3dj.oni", "kinect_tabletop.oni"}) {
    const fs::path file = RealOni(name);
    SKIP_WITHOUT(file);
    const std::uintmax_t size = fs::file_size(file);
    std::vector<std::uintmax_t> lengths = {0, 3, 10, 23, 24, 30, 51, 52};
    for (std::uintmax_t cut = 997; cut < size; cut += 7919) lengths.push_back(cut);  // inside payloads, mostly
    for (std::uintmax_t back = 1; back <= 300; back += 7) lengths.push_back(size - back);  // the end and seek tables
    ExpectEveryCutRefused(file, dir.path(), lengths);
  }
}

TEST(OniFileTest, ACutMessageSaysWhereTheFileEndsAndWhatWasExpected) {
  const fs::path file = RealOni("kinect_3dj.oni");
  SKIP_WITHOUT(file);
  const ScratchDir dir;
  const fs::path copy = dir.path() / "take.oni";
  fs::copy_file(file, copy);
  fs::resize_file(copy, 2020000);  // 1183 bytes into the last depth frame's record, at 2018817
  EXPECT_INPUT_ERROR(ReadOniFile(copy), copy.string() + ": offset 2018817: the file ends 1183 bytes into this record of "
                                        "104969 bytes; expected the whole record (the recording is cut short)");
  fs::resize_file(copy, 2123786);  // after the last frame, before the records that close the file
  EXPECT_INPUT_ERROR(ReadOniFile(copy), ": offset 2123786: the file ends here; expected more records up to an end record");
  fs::resize_file(copy, 10);
  EXPECT_INPUT_ERROR(ReadOniFile(copy), ": offset 0: the file is 10 bytes long; expected an ONI file header of 24 bytes");
}

// ---- Recordings built here ------------------------------------------------------------

// An ONI 1.0.1.0 recording, record by record.
class OniBuilder {
 public:
  explicit OniBuilder(std::uint64_t max_timestamp_us = 1000000) {
    bytes_ = "NI10";
    Put(1, 1);  // version 1.0.1.0: major, minor, maintenance (16 bits), build (32 bits)
    Put(0, 1);
    Put(1, 2);
    Put(0, 4);
    Put(max_timestamp_us, 8);
    Put(3, 4);  // the largest node id
  }
  // A record: the 28-byte header, then `fields`, then `payload` bytes of zeros.
  OniBuilder& Record(std::uint32_t type, std::uint32_t node, const std::string& fields, std::uint32_t payload = 0) {
    for (std::uint64_t field : {std::uint64_t{0x0052494E}, std::uint64_t{type}, std::uint64_t{node},
                                std::uint64_t{28 + fields.size()}, std::uint64_t{payload}}) {
      Put(field, 4);
    }
    Put(0, 8);  // no undo position
    bytes_ += fields + std::string(payload, '\0');
    return *this;
  }
  OniBuilder& Node(std::uint32_t node, std::uint32_t type, std::uint32_t frames) {
    const std::string name = type == 2 ? "Depth1" : "Image1";
    return Record(0x0D, node, Le32(static_cast<std::uint32_t>(name.size() + 1)) + name + std::string(1, '\0') + Le32(type) +
                                  "NONE" + Le32(frames) + Le64(0) + Le64(0) + Le64(0));
  }
  OniBuilder& Frame(std::uint32_t node, std::uint64_t timestamp_us, std::uint32_t number) {
    return Record(0x0A, node, Le64(timestamp_us) + Le32(number), 16);
  }
  OniBuilder& End() { return Record(0x0B, 0xffffffff, ""); }
  std::string& bytes() { return bytes_; }

  static std::string Le32(std::uint32_t v) { return Le(v, 4); }
  static std::string Le64(std::uint64_t v) { return Le(v, 8); }

 private:
  static std::string Le(std::uint64_t v, int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
    return s;
  }
  void Put(std::uint64_t v, int n) { bytes_ += Le(v, n); }
  std::string bytes_;
};

TEST(OniFileTest, FrameNumbersThatJumpNameTheFramesMissing) {
  OniBuilder oni;
  oni.Node(1, 2, 4);
  for (const auto& [t, n] : std::vector<std::pair<std::uint64_t, std::uint32_t>>{{0, 1}, {33333, 2}, {100000, 4}, {200000, 7}}) {
    oni.Frame(1, t, n);
  }
  oni.End();
  const ScratchDir dir;
  const OniFileRecords read = ReadOniFile(dir.Write("jumps.oni", oni.bytes()));
  const OniStreamRecords& depth = read.streams[kDepth];
  EXPECT_FALSE(read.streams[kColor].present);
  EXPECT_EQ(Numbers(depth), (std::vector<std::uint32_t>{1, 2, 4, 7}));
  EXPECT_EQ(depth.fps, 0);  // no map output mode recorded
  EXPECT_EQ(DescribeFrames(depth, kKinectFps), "4 frames, 0 to 200 ms, 3 of 7 missing in the recording (frame 3, frames 5-6)");
}

TEST(OniFileTest, DamagedRecordingsAreRefusedWithOffsetFoundAndExpected) {
  const ScratchDir dir;
  const auto error_of = [&](const std::string& bytes) {
    return testing::InputErrorOf([&] { ReadOniFile(dir.Write("bad.oni", bytes)); });
  };
  EXPECT_THAT(error_of("not an oni recording at all"),
              HasSubstr("bad.oni: offset 0: found \"not \"; expected the magic \"NI10\" of an ONI recording"));
  OniBuilder newer;
  newer.bytes()[4] = 2;
  EXPECT_THAT(error_of(newer.bytes()), HasSubstr("offset 4: version 2.0.1.0; expected 1.0.0.4 to 1.0.1.0"));
  OniBuilder garbage;
  garbage.bytes() += std::string(40, '\x7f');
  EXPECT_THAT(error_of(garbage.bytes()), HasSubstr("offset 24: found \"\\x7f\\x7f\\x7f\\x7f\"; expected a record's magic"));
  OniBuilder unknown;
  unknown.Record(0x42, 1, "");
  EXPECT_THAT(error_of(unknown.bytes()), HasSubstr("offset 24: record type 0x42; expected 0x2 to 0xe"));
  OniBuilder orphan;
  orphan.Frame(2, 0, 1).End();
  EXPECT_THAT(error_of(orphan.bytes()), HasSubstr("offset 24: frame data of node 2; expected a node that a record before it declares"));
  OniBuilder late;
  late.Node(1, 2, 1).Frame(1, 2000000, 1).End();
  EXPECT_THAT(error_of(late.bytes()), HasSubstr("a frame at 2000000 us; expected at most 1000000 us, the largest the file header gives"));
  OniBuilder no_end;
  no_end.Node(1, 2, 1).Frame(1, 0, 1);
  EXPECT_THAT(error_of(no_end.bytes()), HasSubstr("the file ends here; expected more records up to an end record"));
  OniBuilder short_name;
  short_name.Record(0x0D, 1, OniBuilder::Le32(200) + "Depth1");
  EXPECT_THAT(error_of(short_name.bytes()), HasSubstr("offset 24: the record's fields (38 bytes) end before its node name"));
  EXPECT_THAT(testing::InputErrorOf([&] { ReadOniFile(dir.path() / "absent.oni"); }),
              HasSubstr("absent.oni: no such file; expected an ONI recording (.oni)"));
}

// Bytes changed at random in a small recording: each copy is read or refused with an
// InputError, never anything else (the sanitizer build checks the reads).
TEST(OniFileTest, RandomlyDamagedRecordingsAreReadOrRefused) {
  OniBuilder oni;
  oni.Node(1, 2, 3).Node(2, 3, 3);
  for (std::uint32_t n = 1; n <= 3; ++n) oni.Frame(1, 33333 * n, n).Frame(2, 33333 * n + 100, n);
  oni.End();
  const std::string good = oni.bytes();
  const ScratchDir dir;
  std::mt19937 random(7);
  int refused = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string bytes = good;
    for (int k = 0; k < 3; ++k) {
      bytes[random() % bytes.size()] = static_cast<char>(random() & 0xff);
    }
    const fs::path file = dir.Write("damaged.oni", bytes);
    try {
      ReadOniFile(file);
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("damaged.oni")) << "trial " << trial;
      ++refused;
    }
  }
  EXPECT_GT(refused, 100);  // most bytes of a record header matter
}

}  // namespace
}  // namespace halfdr
