#include "core/image/io/oiio_module.hpp"

#include "core/base/plugin.hpp"

namespace splat::oiio {

Module& module(const std::string& why) {
  static const PluginSpec spec{"splat_oiio.so", "SPLAT_OIIO_MODULE", "splat_oiio_module", "OpenImageIO"};
  return *static_cast<Module*>(open_plugin(spec, why));
}

}  // namespace splat::oiio
