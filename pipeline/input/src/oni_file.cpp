// The record headers of a .oni recording (oni_file.h); the layout is in docs/formats.md,
// "`.oni` recordings". All fields are little-endian.

#include "halfdr/input/oni_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <tuple>

#include "halfdr/common/error.h"
#include "halfdr/common/limits.h"
#include "halfdr/input/triplet_assembler.h"

namespace halfdr {

namespace fs = std::filesystem;

namespace {

constexpr std::uint64_t kFileHeaderBytes = 24;  // magic, version, largest timestamp, largest node id
constexpr std::uint32_t kRecordMagic = 0x0052494E;  // "NIR\0"
constexpr std::uint64_t kRecordHeaderBytes32 = 24;  // magic, type, node, fields, payload, undo (32 bits)
constexpr std::uint64_t kRecordHeaderBytes64 = 28;  // the same with a 64-bit undo position
// Node-added, new-data and map-output-mode records are far smaller; larger records (a
// property's tables) are skipped unread.
constexpr std::uint32_t kMaxParsedFieldsBytes = 4096;
constexpr std::uint32_t kMaxNameBytes = 256;
constexpr std::uint64_t kNoTimestamp = std::numeric_limits<std::uint64_t>::max();
constexpr std::uint64_t kTimestampLimit = std::uint64_t{1} << 63;  // timestamps are kept as int64

enum RecordType : std::uint32_t {
  kNodeAdded_1_0_0_4 = 0x02,
  kGeneralProperty = 0x06,
  kNewData = 0x0A,
  kEndRecord = 0x0B,
  kNodeAdded_1_0_0_5 = 0x0C,
  kNodeAdded = 0x0D,
  kSeekTable = 0x0E,
};
constexpr std::uint32_t kFirstRecordType = 0x02;
constexpr std::uint32_t kLastRecordType = 0x0E;
constexpr std::uint32_t kDepthNodeType = 2;
constexpr std::uint32_t kImageNodeType = 3;

std::string Hex(std::uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof text, "0x%llx", static_cast<unsigned long long>(value));
  return text;
}

// Four bytes as text, non-printing ones as \xNN.
std::string Quoted(const unsigned char* bytes, std::size_t n) {
  std::string text = "\"";
  for (std::size_t i = 0; i < n; ++i) {
    if (bytes[i] >= 0x20 && bytes[i] < 0x7f) {
      text += static_cast<char>(bytes[i]);
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", bytes[i]);
      text += escaped;
    }
  }
  return text + "\"";
}

std::uint32_t U32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

std::uint64_t U64(const unsigned char* p) { return U32(p) | static_cast<std::uint64_t>(U32(p + 4)) << 32; }

struct RecordHeader {
  std::uint64_t offset = 0;
  std::uint32_t type = 0;
  std::uint32_t node_id = 0;
  std::uint32_t fields_bytes = 0;  // the header included
  std::uint32_t payload_bytes = 0;
  std::uint64_t end() const { return offset + fields_bytes + payload_bytes; }
};

class OniReader;

// The fields of one record, read in order with every read bounds-checked.
class FieldReader {
 public:
  FieldReader(const OniReader& file, const RecordHeader& record, std::vector<unsigned char> fields,
              std::uint64_t header_bytes)
      : file_(file), record_(record), fields_(std::move(fields)), at_(header_bytes) {}
  std::uint32_t Next32(const char* what) { return U32(Take(4, what)); }
  std::uint64_t Next64(const char* what) { return U64(Take(8, what)); }
  std::string NextCode(const char* what) { return std::string(reinterpret_cast<const char*>(Take(4, what)), 4); }
  std::string NextString(const char* what);

 private:
  const unsigned char* Take(std::size_t n, const char* what);
  const OniReader& file_;
  const RecordHeader& record_;
  std::vector<unsigned char> fields_;
  std::size_t at_;
};

class OniReader {
 public:
  explicit OniReader(const fs::path& file) : file_(file) {}
  OniFileRecords Read();
  [[noreturn]] void Fail(std::uint64_t offset, const std::string& what) const {
    throw InputError(file_.string() + ": offset " + std::to_string(offset) + ": " + what);
  }

 private:
  void Open();
  void ReadFileHeader();
  RecordHeader ReadRecordHeader(std::uint64_t offset);
  FieldReader ReadFields(const RecordHeader& record);
  void ReadBytes(std::uint64_t offset, unsigned char* out, std::size_t n);
  void NodeAdded(const RecordHeader& record);
  void NewData(const RecordHeader& record);
  void GeneralProperty(const RecordHeader& record);
  void CheckSeekTables();

  fs::path file_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
  std::uint64_t header_bytes_ = kRecordHeaderBytes64;
  std::uint32_t max_node_id_ = 0;
  OniFileRecords out_;
  std::map<std::uint32_t, int> stream_of_node_;  // node id -> StreamKind, -1 for other generators
  std::vector<std::pair<RecordHeader, std::uint64_t>> seek_tables_;  // node record, table offset
};

const unsigned char* FieldReader::Take(std::size_t n, const char* what) {
  if (at_ + n > fields_.size()) {
    file_.Fail(record_.offset, "the record's fields (" + std::to_string(fields_.size()) + " bytes) end before its " +
                                   what + "; expected " + std::to_string(n) + " more bytes at field byte " +
                                   std::to_string(at_));
  }
  const unsigned char* p = fields_.data() + at_;
  at_ += n;
  return p;
}

std::string FieldReader::NextString(const char* what) {
  const std::uint32_t n = Next32(what);
  if (n == 0 || n > kMaxNameBytes) {
    file_.Fail(record_.offset, std::string(what) + " of " + std::to_string(n) + " bytes; expected 1 to " +
                                   std::to_string(kMaxNameBytes) + ", its terminating zero included");
  }
  const unsigned char* p = Take(n, what);
  if (p[n - 1] != 0) file_.Fail(record_.offset, std::string(what) + " without its terminating zero byte");
  return std::string(reinterpret_cast<const char*>(p), std::strlen(reinterpret_cast<const char*>(p)));
}

void OniReader::Open() {
  std::error_code error;
  if (!fs::is_regular_file(file_, error)) {
    throw InputError(file_.string() + ": " + (fs::exists(file_, error) ? "is not a regular file" : "no such file") +
                     "; expected an ONI recording (.oni)");
  }
  size_ = fs::file_size(file_, error);
  in_.open(file_, std::ios::binary);
  if (error || !in_) throw InputError(file_.string() + ": cannot open the file for reading");
}

void OniReader::ReadBytes(std::uint64_t offset, unsigned char* out, std::size_t n) {
  HALFDR_CHECK(offset + n <= size_);
  in_.seekg(static_cast<std::streamoff>(offset));
  in_.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(n));
  if (static_cast<std::size_t>(in_.gcount()) != n) {
    Fail(offset, "cannot read " + std::to_string(n) + " bytes of the " + std::to_string(size_) +
                     " the file had when opened (did it change?)");
  }
}

void OniReader::ReadFileHeader() {
  unsigned char h[kFileHeaderBytes] = {};
  ReadBytes(0, h, static_cast<std::size_t>(std::min(size_, kFileHeaderBytes)));
  if (size_ >= 4 && std::memcmp(h, "NI10", 4) != 0) {
    Fail(0, "found " + Quoted(h, 4) + "; expected the magic \"NI10\" of an ONI recording");
  }
  if (size_ < kFileHeaderBytes) {
    Fail(0, "the file is " + std::to_string(size_) + " bytes long; expected an ONI file header of " +
                std::to_string(kFileHeaderBytes) + " bytes and records after it");
  }
  const int major = h[4], minor = h[5], maintenance = h[6] | h[7] << 8;
  const std::uint32_t build = U32(h + 8);
  out_.version = std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(maintenance) + "." +
                 std::to_string(build);
  const auto version = std::make_tuple(major, minor, maintenance, build);
  if (version < std::make_tuple(1, 0, 0, 4u) || version > std::make_tuple(1, 0, 1, 0u)) {
    Fail(4, "version " + out_.version + "; expected 1.0.0.4 to 1.0.1.0 (the versions OpenNI reads)");
  }
  out_.positions_32bit = version < std::make_tuple(1, 0, 1, 0u);
  header_bytes_ = out_.positions_32bit ? kRecordHeaderBytes32 : kRecordHeaderBytes64;
  // OpenNI2's recorder writes all ones: no largest timestamp given.
  const std::uint64_t max_timestamp = U64(h + 12);
  if (max_timestamp != kNoTimestamp && max_timestamp >= kTimestampLimit) {
    Fail(12, "the largest timestamp is " + std::to_string(max_timestamp) + " us; expected one below 2^63, or all ones for none");
  }
  out_.max_timestamp_us = max_timestamp == kNoTimestamp ? -1 : static_cast<std::int64_t>(max_timestamp);
  max_node_id_ = U32(h + 20);
}

RecordHeader OniReader::ReadRecordHeader(std::uint64_t offset) {
  if (offset + header_bytes_ > size_) {
    Fail(offset, "the file ends " + std::to_string(size_ - offset) + " bytes into a record header of " +
                     std::to_string(header_bytes_) + " bytes; expected the whole header (the recording is cut short)");
  }
  unsigned char h[kRecordHeaderBytes64];
  ReadBytes(offset, h, header_bytes_);
  if (U32(h) != kRecordMagic) Fail(offset, "found " + Quoted(h, 4) + "; expected a record's magic \"NIR\\x00\"");
  RecordHeader record;
  record.offset = offset;
  record.type = U32(h + 4);
  record.node_id = U32(h + 8);
  record.fields_bytes = U32(h + 12);
  record.payload_bytes = U32(h + 16);
  if (record.type < kFirstRecordType || record.type > kLastRecordType) {
    Fail(offset, "record type " + Hex(record.type) + "; expected " + Hex(kFirstRecordType) + " to " + Hex(kLastRecordType));
  }
  if (record.fields_bytes < header_bytes_) {
    Fail(offset, "a record of " + std::to_string(record.fields_bytes) + " bytes of fields; expected at least its " +
                     std::to_string(header_bytes_) + "-byte header");
  }
  if (record.end() > size_) {
    Fail(offset, "the file ends " + std::to_string(size_ - offset) + " bytes into this record of " +
                     std::to_string(record.end() - offset) + " bytes; expected the whole record (the recording is cut short)");
  }
  return record;
}

FieldReader OniReader::ReadFields(const RecordHeader& record) {
  HALFDR_CHECK(record.fields_bytes <= kMaxParsedFieldsBytes);
  std::vector<unsigned char> fields(record.fields_bytes);
  ReadBytes(record.offset, fields.data(), fields.size());
  return FieldReader(*this, record, std::move(fields), header_bytes_);
}

void OniReader::NodeAdded(const RecordHeader& record) {
  if (record.fields_bytes > kMaxParsedFieldsBytes) {
    Fail(record.offset, "a node's record of " + std::to_string(record.fields_bytes) + " bytes; expected at most " +
                            std::to_string(kMaxParsedFieldsBytes));
  }
  if (record.node_id > max_node_id_) {
    Fail(record.offset, "node id " + std::to_string(record.node_id) + "; expected at most " +
                            std::to_string(max_node_id_) + ", the largest the file header gives");
  }
  FieldReader fields = ReadFields(record);
  OniStreamRecords node;
  node.node_id = record.node_id;
  node.node_name = fields.NextString("node name");
  const std::uint32_t type = fields.Next32("node type");
  node.codec = fields.NextCode("codec");
  if (record.type != kNodeAdded_1_0_0_4) {
    node.declared_frames = fields.Next32("frame count");
    fields.Next64("first timestamp");
    fields.Next64("last timestamp");
  }
  if (record.type == kNodeAdded) {
    const std::uint64_t seek_table = out_.positions_32bit ? fields.Next32("seek table position") : fields.Next64("seek table position");
    if (seek_table != 0 && node.declared_frames > 0) seek_tables_.emplace_back(record, seek_table);
  }
  const int kind = type == kDepthNodeType ? static_cast<int>(StreamKind::kDepth)
                   : type == kImageNodeType ? static_cast<int>(StreamKind::kColor)
                                            : -1;
  stream_of_node_[record.node_id] = kind;
  if (kind >= 0 && !out_.streams[static_cast<std::size_t>(kind)].present) {
    node.present = true;
    out_.streams[static_cast<std::size_t>(kind)] = node;
  } else if (kind >= 0) {
    stream_of_node_[record.node_id] = -1;  // a second node of the kind: not read
  }
}

void OniReader::NewData(const RecordHeader& record) {
  const auto node = stream_of_node_.find(record.node_id);
  if (node == stream_of_node_.end()) {
    Fail(record.offset, "frame data of node " + std::to_string(record.node_id) +
                            "; expected a node that a record before it declares");
  }
  if (record.fields_bytes > kMaxParsedFieldsBytes) {
    Fail(record.offset, "frame fields of " + std::to_string(record.fields_bytes) + " bytes; expected at most " +
                            std::to_string(kMaxParsedFieldsBytes));
  }
  FieldReader fields = ReadFields(record);
  const std::uint64_t timestamp = fields.Next64("timestamp");
  const std::uint32_t number = fields.Next32("frame number");
  if (out_.max_timestamp_us >= 0 && timestamp > static_cast<std::uint64_t>(out_.max_timestamp_us)) {
    Fail(record.offset, "a frame at " + std::to_string(timestamp) + " us; expected at most " +
                            std::to_string(out_.max_timestamp_us) + " us, the largest the file header gives");
  }
  if (timestamp >= kTimestampLimit) {
    Fail(record.offset, "a frame at " + std::to_string(timestamp) + " us; expected a timestamp below 2^63 us");
  }
  if (node->second < 0) return;
  OniStreamRecords& stream = out_.streams[static_cast<std::size_t>(node->second)];
  if (static_cast<std::int64_t>(stream.frames.size()) >= limits::kMaxFrames) {
    Fail(record.offset, "more than " + std::to_string(limits::kMaxFrames) + " frames in the " +
                            ToString(static_cast<StreamKind>(node->second)) + " stream; expected at most that many");
  }
  stream.frames.push_back({number, static_cast<std::int64_t>(timestamp)});
}

// The map output mode (width, height, frames per second) of a stream, a property record:
// its name "xnMapOutputMode", then 12 bytes of data.
void OniReader::GeneralProperty(const RecordHeader& record) {
  const auto node = stream_of_node_.find(record.node_id);
  if (record.fields_bytes > kMaxParsedFieldsBytes || node == stream_of_node_.end() || node->second < 0) return;
  FieldReader fields = ReadFields(record);
  if (fields.NextString("property name") != "xnMapOutputMode") return;
  if (fields.Next32("property size") != 12) Fail(record.offset, "a map output mode not of 12 bytes; expected width, height and rate");
  OniStreamRecords& stream = out_.streams[static_cast<std::size_t>(node->second)];
  const std::uint32_t width = fields.Next32("width"), height = fields.Next32("height"), fps = fields.Next32("rate");
  const auto limit = static_cast<std::uint32_t>(limits::kMaxImageSide);
  if (width > limit || height > limit || fps > 1000) {
    Fail(record.offset, "a map output mode of " + std::to_string(width) + "x" + std::to_string(height) + " at " +
                            std::to_string(fps) + " Hz; expected at most " + std::to_string(limit) + " pixels a side and 1000 Hz");
  }
  stream.width = static_cast<int>(width);
  stream.height = static_cast<int>(height);
  stream.fps = static_cast<int>(fps);
}

// A node's record gives the position of its seek table, which OpenNI2's player reads when
// it opens the file: it must be there, a seek table of that node, whole.
void OniReader::CheckSeekTables() {
  for (const auto& [node, offset] : seek_tables_) {
    const std::string placed = "; expected the seek table that node " + std::to_string(node.node_id) +
                               "'s record at offset " + std::to_string(node.offset) + " places here";
    if (offset >= size_) {
      Fail(offset, "the file ends at offset " + std::to_string(size_) + placed + " (the recording is cut short)");
    }
    const RecordHeader table = ReadRecordHeader(offset);
    if (table.type != kSeekTable || table.node_id != node.node_id) {
      Fail(offset, "a record of type " + Hex(table.type) + " for node " + std::to_string(table.node_id) + placed);
    }
  }
}

OniFileRecords OniReader::Read() {
  Open();
  ReadFileHeader();
  std::uint64_t offset = kFileHeaderBytes;
  for (;;) {
    if (offset == size_) {
      Fail(offset, "the file ends here; expected more records up to an end record (the recording is cut short)");
    }
    const RecordHeader record = ReadRecordHeader(offset);
    if (record.type == kEndRecord) break;
    if (record.type == kNodeAdded_1_0_0_4 || record.type == kNodeAdded_1_0_0_5 || record.type == kNodeAdded) {
      NodeAdded(record);
    } else if (record.type == kNewData) {
      NewData(record);
    } else if (record.type == kGeneralProperty) {
      GeneralProperty(record);
    }
    offset = record.end();  // at least a header further: the loop ends
  }
  CheckSeekTables();
  return std::move(out_);
}

// "frames 3, 5-6" for the numbers a gap skips, or "3 after frame 1: 133.353 ms to frame 2
// at 30 Hz" for a gap the timestamps show.
std::string GapText(const OniGap& gap, double fps) {
  if (gap.next_frame > gap.after_frame && static_cast<int>(gap.next_frame - gap.after_frame - 1) == gap.missing) {
    const std::uint32_t first = gap.after_frame + 1, last = gap.next_frame - 1;
    return first == last ? "frame " + std::to_string(first)
                         : "frames " + std::to_string(first) + "-" + std::to_string(last);
  }
  return std::to_string(gap.missing) + " after frame " + std::to_string(gap.after_frame) + ": " +
         FormatNumber(static_cast<double>(gap.step_us) / 1000.0) + " ms to frame " + std::to_string(gap.next_frame) +
         " at " + FormatNumber(fps) + " Hz";
}

}  // namespace

OniFileRecords ReadOniFile(const fs::path& file) { return OniReader(file).Read(); }

std::vector<OniGap> FindMissingFrames(const OniStreamRecords& stream, double fps) {
  HALFDR_CHECK(fps > 0);
  const double period_us = 1e6 / fps;
  std::vector<OniGap> gaps;
  for (std::size_t i = 1; i < stream.frames.size(); ++i) {
    const OniFrameRecord& a = stream.frames[i - 1];
    const OniFrameRecord& b = stream.frames[i];
    OniGap gap{a.frame_number, b.frame_number, b.timestamp_us - a.timestamp_us, 0};
    if (b.frame_number > a.frame_number) {
      gap.missing = static_cast<int>(std::min<std::uint32_t>(b.frame_number - a.frame_number - 1,
                                                             static_cast<std::uint32_t>(limits::kMaxFrames)));
    }
    if (static_cast<double>(gap.step_us) > 1.5 * period_us) {
      const double periods = std::min(std::round(static_cast<double>(gap.step_us) / period_us),
                                      static_cast<double>(limits::kMaxFrames));
      gap.missing = std::max(gap.missing, static_cast<int>(periods) - 1);
    }
    if (gap.missing > 0) gaps.push_back(gap);
  }
  return gaps;
}

std::string DescribeFrames(const OniStreamRecords& stream, double fps) {
  const std::size_t n = stream.frames.size();
  std::string text = std::to_string(n) + (n == 1 ? " frame" : " frames");
  if (n == 0) return text;
  const auto ms = [](std::int64_t us) { return FormatNumber(static_cast<double>(us) / 1000.0); };
  text += ", " + ms(stream.frames.front().timestamp_us) + " to " + ms(stream.frames.back().timestamp_us) + " ms, ";
  const std::vector<OniGap> gaps = FindMissingFrames(stream, fps);
  if (gaps.empty()) return text + "none missing in the recording";
  std::int64_t missing = 0;
  for (const OniGap& gap : gaps) missing += gap.missing;
  text += std::to_string(missing) + " of " + std::to_string(static_cast<std::int64_t>(n) + missing) +
          " missing in the recording (";
  constexpr std::size_t kListed = 5;
  for (std::size_t i = 0; i < std::min(gaps.size(), kListed); ++i) text += (i == 0 ? "" : ", ") + GapText(gaps[i], fps);
  if (gaps.size() > kListed) text += ", and " + std::to_string(gaps.size() - kListed) + " more gaps";
  return text + ")";
}

}  // namespace halfdr
