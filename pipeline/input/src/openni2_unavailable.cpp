// OpenOpenNi2Source and WriteOniRecordings for a build without OpenNI2
// (HALFDR_WITH_OPENNI2=OFF).

#include "halfdr/common/error.h"
#include "halfdr/input/openni2_recorder.h"
#include "halfdr/input/openni2_source.h"

namespace halfdr {

std::unique_ptr<LiveFrameSource> OpenOpenNi2Source(const OpenNi2Options& options, std::unique_ptr<JointStateSource>) {
  throw InputError(std::string(options.input == OpenNi2Options::Input::kFiles ? "--driver oni" : "--driver openni2") +
                   ": this halfdr was built without OpenNI2; install libopenni2-dev and configure with "
                   "-DHALFDR_WITH_OPENNI2=ON");
}

bool OpenNi2Available() { return false; }

void WriteOniRecordings(const std::filesystem::path&, const std::filesystem::path&) {
  throw InputError("--oni: this halfdr was built without OpenNI2; install libopenni2-dev and configure with "
                   "-DHALFDR_WITH_OPENNI2=ON");
}

}  // namespace halfdr
