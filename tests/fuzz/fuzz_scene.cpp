/// libFuzzer target: scene files (JSON, then the typed parse with its JSON pointers). Bad input
/// must end in InputError or UsageError, nothing else: no crash, no other exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/base/error.hpp"
#include "splat/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    splat::parse_scene_text(text, "fuzz.json");
  } catch (const splat::InputError&) {
  } catch (const splat::UsageError&) {
  }
  return 0;
}
