// The clock file beside a .oni recording (oni_clock.h). Compiled only with HALFDR_WITH_OPENNI2.

#include "oni_clock.h"

#include <fstream>

#include <yaml-cpp/yaml.h>

#include "halfdr/common/error.h"
#include "halfdr/common/files.h"
#include "halfdr/common/yaml_fields.h"
#include "halfdr/input/triplet_assembler.h"

namespace halfdr {

namespace fs = std::filesystem;

void WriteOniClock(const fs::path& oni_file, const OniClock& clock) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
    const int k = static_cast<int>(kind);
    out << YAML::Key << ToString(kind) << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "first_timestamp_us" << YAML::Value << clock.first_timestamp_us[k];
    out << YAML::Key << "frame_indices" << YAML::Value << YAML::Flow << clock.frame_indices[k];
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  WriteTextFile(OniClockPath(oni_file),
                "# The sensor's clock and frame numbers for " + oni_file.filename().string() +
                    " (OpenNI2's recorder starts each stream at time 0, frame 1); halfdr's playback puts them back.\n" +
                    out.c_str() + "\n",
                "the clock file");
}

std::optional<OniClock> ReadOniClock(const fs::path& oni_file) {
  const fs::path path = OniClockPath(oni_file);
  if (!fs::exists(path)) return std::nullopt;
  const YAML::Node root = yaml::LoadFile(path);
  ProblemList problems;
  yaml::MapReader top(root, path.string(), "", &problems);
  OniClock clock;
  for (StreamKind kind : {StreamKind::kDepth, StreamKind::kColor}) {
    yaml::MapReader stream = top.Map(ToString(kind), ToString(kind));
    const int k = static_cast<int>(kind);
    clock.first_timestamp_us[k] = static_cast<std::int64_t>(stream.Number("first_timestamp_us"));
    for (double index : stream.Numbers("frame_indices")) clock.frame_indices[k].push_back(static_cast<int>(index));
    stream.RejectUnknownKeys();
  }
  top.RejectUnknownKeys();
  problems.ThrowIfAny();
  return clock;
}

}  // namespace halfdr
