// libFuzzer target: halfdr::DatasetReader on a dataset directory whose dataset.yaml and
// frames.csv come from the input: the part before the first kSeparator line is
// dataset.yaml, the rest frames.csv (empty when there is no separator). Beside them lie
// what a written dataset has (dataset.h): rig.yaml (the shipped paper rig),
// robot/hp3j/hp3j.urdf with its meshes, and an empty frames/.
//
// Round trip: a dataset that reads is written again with DatasetWriter (the same rig,
// info and records, frames without images) into another directory and read back; the
// records (index, timestamp, q) and the info must be equal.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "fuzz_support.h"
#include "halfdr/input/dataset.h"

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kSeparator = "\n---frames.csv---\n";

fs::path InputDir() { return halfdr::fuzz::ScratchDir() / "dataset"; }
fs::path OutputDir() { return halfdr::fuzz::ScratchDir() / "written"; }
fs::path RobotDir() { return InputDir() / "robot" / "hp3j"; }

// The path relative to `dir` after resolving "..", "." and links, for comparing where two
// datasets' URDFs lie.
fs::path Resolved(const fs::path& path, const fs::path& dir) {
  std::error_code error;
  const fs::path resolved = fs::weakly_canonical(path, error);
  if (error) return path;
  return resolved.lexically_relative(fs::weakly_canonical(dir, error));
}

void Differ(const std::string& what, const std::string& first, const std::string& second) {
  halfdr::fuzz::Fail("the dataset written again reads back with another " + what + ": \"" + first + "\", then \"" +
                     second + "\"");
}

std::string Joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

void CompareInfo(const halfdr::DatasetReader& first, const halfdr::DatasetReader& second, bool same_urdf) {
  const halfdr::DatasetInfo& a = first.info();
  const halfdr::DatasetInfo& b = second.info();
  if (a.scene != b.scene) Differ("scene", a.scene, b.scene);
  if (a.rate_hz != b.rate_hz) Differ("rate_hz", std::to_string(a.rate_hz), std::to_string(b.rate_hz));
  if (a.joint_names != b.joint_names) Differ("joints", Joined(a.joint_names), Joined(b.joint_names));
  if (a.images != b.images) Differ("images", Joined(a.images), Joined(b.images));
  if (a.urdf.empty() != b.urdf.empty()) Differ("urdf", a.urdf.string(), b.urdf.string());
  if (same_urdf) {
    const fs::path urdf_a = Resolved(first.urdf_path(), first.dir());
    const fs::path urdf_b = Resolved(second.urdf_path(), second.dir());
    if (urdf_a != urdf_b) Differ("urdf", urdf_a.string(), urdf_b.string());
  }
  if (a.labels != b.labels) Differ("labels", std::to_string(a.labels.size()), std::to_string(b.labels.size()));
  if (a.truth_classes != b.truth_classes) {
    Differ("truth_classes", std::to_string(a.truth_classes.size()), std::to_string(b.truth_classes.size()));
  }
  // The base pose is written as xyz and roll-pitch-yaw and turned back into a matrix: the
  // same pose, to rounding.
  if (!((a.X_WBase.matrix() - b.X_WBase.matrix()).cwiseAbs().maxCoeff() <= 1e-9)) {
    halfdr::fuzz::Fail("the dataset written again reads back with another base pose");
  }
}

void CompareRecords(const halfdr::DatasetReader& first, const halfdr::DatasetReader& second) {
  if (first.num_frames() != second.num_frames()) {
    Differ("number of frames", std::to_string(first.num_frames()), std::to_string(second.num_frames()));
  }
  for (int i = 0; i < first.num_frames(); ++i) {
    const halfdr::FrameRecord& a = first.record(i);
    const halfdr::FrameRecord& b = second.record(i);
    if (a.index != b.index || a.timestamp_us != b.timestamp_us || a.q.size() != b.q.size() || a.q != b.q) {
      Differ("frame record " + std::to_string(i), std::to_string(a.index) + " " + std::to_string(a.timestamp_us),
             std::to_string(b.index) + " " + std::to_string(b.timestamp_us));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fuzz = halfdr::fuzz;
  const fs::path source(HALFDR_SOURCE_DIR);
  fuzz::WriteFile(InputDir() / "rig.yaml", fuzz::ReadFile(source / "scenes" / "rigs" / "paper_rig.yaml"));
  fuzz::WriteFile(RobotDir() / "hp3j.urdf", fuzz::ReadFile(source / "robots" / "hp3j" / "hp3j.urdf"));
  fuzz::Link(RobotDir() / "meshes", source / "robots" / "hp3j" / "meshes");
  std::error_code error;
  fs::create_directories(InputDir() / "frames", error);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = halfdr::fuzz;
  const std::string_view input = fuzz::AsText(data, size);
  const std::size_t split = input.find(kSeparator);
  fuzz::WriteFile(InputDir() / "dataset.yaml", input.substr(0, split));
  fuzz::WriteFile(InputDir() / "frames.csv",
                  split == std::string_view::npos ? std::string_view() : input.substr(split + kSeparator.size()));
  std::optional<halfdr::DatasetReader> first;
  if (!fuzz::Expect([&] { first.emplace(InputDir()); })) return 0;

  // The writer copies the directory of the URDF it is given: the shipped robot's when the
  // dataset names a URDF there, else a URDF of that name in it (so that a dataset naming
  // any directory never copies it), and then the URDF paths are not compared.
  fs::path urdf_source;
  bool same_urdf = false;
  if (!first->info().urdf.empty()) {
    same_urdf = Resolved(first->urdf_path().parent_path(), InputDir()) == Resolved(RobotDir(), InputDir());
    const fs::path name = first->info().urdf.filename();
    urdf_source = same_urdf ? first->urdf_path() : RobotDir() / (name.empty() ? fs::path("hp3j.urdf") : name);
  }
  std::error_code error;
  fs::remove_all(OutputDir(), error);
  std::optional<halfdr::DatasetReader> second;
  try {
    halfdr::DatasetWriter writer(OutputDir(), first->rig(), urdf_source, first->info(), false);
    for (int i = 0; i < first->num_frames(); ++i) writer.WriteFrame(first->record(i), {});
    second.emplace(OutputDir());
  } catch (const std::exception& e) {
    fuzz::Fail(std::string("the dataset written again does not read back: ") + e.what());
  }
  CompareInfo(*first, *second, same_urdf);
  CompareRecords(*first, *second);
  return 0;
}
