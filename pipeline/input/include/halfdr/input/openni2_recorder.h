#pragma once

// A dataset directory (dataset.h) written as OpenNI2 .oni recordings, which
// `halfdr run --driver oni` and `halfdr record --driver oni` play back (openni2_source.h).
//
// OpenNI2's recorder starts every stream's timestamps and frame numbers afresh, so each
// recording gets a file beside it that keeps the sensor's clock and frame numbers
// (NAME.oni.clock.yaml); playback puts them back from it.
//
// Built without OpenNI2, WriteOniRecordings throws an InputError saying how to enable it.

#include <filesystem>

namespace halfdr {

// Writes one .oni per sensor of a dataset directory (DIR/left.oni, center.oni, right.oni,
// or the two of a one-sided dataset, each with its clock file) through OpenNI2's recorder, losslessly, one sensor after the
// other: OpenNI2 2.2's lossless depth codec keeps its value table in one static array, so
// recorders running at the same time corrupt each other's depth frames. The dataset is
// served to the recorder by halfdr's simulated-sensor driver (URI
// halfdr-dataset://ROLE@DIR, device_uri.h). Throws InputError when a recording cannot be
// written.
void WriteOniRecordings(const std::filesystem::path& dataset_dir, const std::filesystem::path& out_dir);

}  // namespace halfdr
