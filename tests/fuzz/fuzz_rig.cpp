// libFuzzer target: halfdr::Rig::Load on the input as a rig file. A rig that loads is saved,
// loaded again and saved again; the two saved files must be byte-identical (Save writes
// every number so that it reads back exactly).

#include <cstddef>
#include <cstdint>

#include "fuzz_support.h"
#include "halfdr/geometry/rig.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = halfdr::fuzz;
  const auto input = fuzz::ScratchDir() / "input_rig.yaml";
  const auto first = fuzz::ScratchDir() / "saved_rig.yaml";
  const auto second = fuzz::ScratchDir() / "saved_again_rig.yaml";
  fuzz::WriteFile(input, fuzz::AsText(data, size));
  halfdr::Rig rig;
  if (!fuzz::Expect([&] { rig = halfdr::Rig::Load(input); })) return 0;

  // What Save wrote must load (any error here is a finding, InputError included).
  try {
    rig.Save(first);
    halfdr::Rig::Load(first).Save(second);
  } catch (const std::exception& e) {
    fuzz::Fail(std::string("a saved rig does not load back: ") + e.what() + "\n--- saved ---\n" + fuzz::ReadFile(first));
  }
  const std::string saved = fuzz::ReadFile(first);
  const std::string saved_again = fuzz::ReadFile(second);
  if (saved != saved_again) {
    fuzz::Fail("saving the rig read back from its saved file writes different bytes\n--- saved ---\n" + saved +
               "--- saved again ---\n" + saved_again);
  }
  return 0;
}
