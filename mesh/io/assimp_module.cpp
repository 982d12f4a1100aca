#include "mesh/io/assimp_module.hpp"

#include "core/base/plugin.hpp"

namespace splat::assimp {

Module& module(const std::string& why) {
  static const PluginSpec spec{"splat_assimp.so", "SPLAT_ASSIMP_MODULE", "splat_assimp_module", "Assimp"};
  return *static_cast<Module*>(open_plugin(spec, why));
}

}  // namespace splat::assimp
