#pragma once

// What a .oni recording (OpenNI's file format) says about its frames, read from its record
// headers alone, without OpenNI2 and without decoding a frame: each depth and color
// stream's frame numbers and timestamps as the recorder wrote them, and the frames missing
// from the recording that they show. The layout read is in docs/formats.md, "`.oni`
// recordings".
//
// OpenNI2's file player numbers the frames it plays 1..N and says nothing of frames the
// recording lacks; these records keep what the recorder saw. OpenNI's recorders number the
// frames they were given, so a frame the sensor sent that never reached the recorder shows
// as a step of more than one frame period between timestamps; a recorder that keeps the
// sensor's numbers shows it as a jump in the numbers. FindMissingFrames takes both.
//
// The reader is bounded and safe on any file: it reads the records in order up to the end
// record, skipping each payload, never past the file's end (memory: 16 bytes a frame, at
// most limits::kMaxFrames frames a stream). A damaged file throws one InputError that
// names the file, the byte offset, what was found and what was expected:
//   take.oni: offset 2018817: the file ends 1183 bytes into this record of 104969 bytes;
//   expected the whole record (the recording is cut short)

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace halfdr {

struct OniFrameRecord {
  std::uint32_t frame_number = 0;  // as the recorder numbered it
  std::int64_t timestamp_us = 0;   // the sensor's, as recorded
};

// One stream (an OpenNI "node") of a recording.
struct OniStreamRecords {
  bool present = false;
  std::uint32_t node_id = 0;
  std::string node_name;  // "Depth1"
  std::string codec;      // four characters: "16zT", "JPEG", "NONE", ...
  // The stream's map output mode, when the recording holds one; 0 otherwise.
  int width = 0;
  int height = 0;
  int fps = 0;
  // The frame count the node's record declares (none before ONI 1.0.0.5: 0).
  std::uint32_t declared_frames = 0;
  std::vector<OniFrameRecord> frames;  // in file order
};

struct OniFileRecords {
  std::string version;           // "1.0.1.0"
  bool positions_32bit = false;  // before 1.0.1.0, record positions are 32 bits
  std::int64_t max_timestamp_us = 0;  // the file header's; -1 when it gives none (OpenNI2's recorder)
  // By StreamKind (triplet_assembler.h): the first depth node and the first image node.
  std::array<OniStreamRecords, 2> streams;
};

// Reads the record headers of `file`. Throws InputError naming the file (and the offset,
// for a damaged one): not a regular file, not an ONI recording (magic "NI10"), a version
// other than 1.0.0.4 to 1.0.1.0, a record that is not one, a record or a string that does
// not fit, frame data of an undeclared node, a timestamp beyond the file header's largest,
// no end record, a seek table missing where a node's record places it. What follows the
// end record is not read (OpenNI2's recorder leaves zeros there).
OniFileRecords ReadOniFile(const std::filesystem::path& file);

// A run of frames missing in a stream, between two frames the recording holds.
struct OniGap {
  std::uint32_t after_frame = 0;  // the frame numbers either side
  std::uint32_t next_frame = 0;
  std::int64_t step_us = 0;       // their timestamps' difference
  int missing = 0;
};

// The gaps of a stream at `fps` frames per second: where the frame numbers jump by more
// than one, or the timestamps step by more than 1.5 frame periods (missing: the periods
// in the step, rounded, less one), whichever says more. Frames out of order are no gap.
std::vector<OniGap> FindMissingFrames(const OniStreamRecords& stream, double fps);

// "12 frames, 0 to 366.719 ms, none missing in the recording", or "4 frames, 0 to
// 200.029 ms, 3 of 7 missing in the recording (3 after frame 1: 133.353 ms to frame 2 at
// 30 Hz)", or with numbers skipped "... (frames 3, 5-6)". At most 5 gaps are listed.
std::string DescribeFrames(const OniStreamRecords& stream, double fps);

}  // namespace halfdr
