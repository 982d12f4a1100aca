#pragma once
/// splat's modules opened on demand: a shared object that links a large library (OpenImageIO's
/// 260 shared libraries, Assimp's 10 MB) so that the programs which never need it do not load it
/// at start. A module is found beside the program that uses splat (BIN/../lib/splat/), beside
/// the Python extension, in the install tree, in the build tree, or at its environment variable.

#include <string>

namespace splat {

struct PluginSpec {
  const char* file;     ///< "splat_oiio.so"
  const char* env;      ///< "SPLAT_OIIO_MODULE": a path that replaces the search
  const char* entry;    ///< the extern "C" function returning the module's object
  const char* library;  ///< "OpenImageIO", for the error
};

/// The module's entry called once, its result kept (never closed: the objects it made keep its
/// code mapped). `why` says what needs it: a missing or broken module is an InputError there.
void* open_plugin(const PluginSpec& spec, const std::string& why);

}  // namespace splat
