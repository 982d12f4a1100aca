/// libFuzzer target: SPEC strings (`name:key=value,...`) through the filter registry, and
/// `--set` overrides applied to a scene. Bad input must end in InputError or UsageError.
#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "core/base/error.hpp"
#include "core/filters/filter_registry.hpp"
#include "splat/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    splat::make_filter(text, "fuzz");
  } catch (const splat::InputError&) {
  } catch (const splat::UsageError&) {
  }
  try {
    nlohmann::json scene = {{"camera", {{"width", 8}}}, {"objects", nlohmann::json::array()}};
    splat::apply_override(scene, text);
  } catch (const splat::InputError&) {
  } catch (const splat::UsageError&) {
  }
  return 0;
}
