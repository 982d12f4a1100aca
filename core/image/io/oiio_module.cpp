#include "core/image/io/oiio_module.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#include "core/base/error.hpp"
#include "splat/module_paths.hpp"

namespace splat::oiio {

namespace fs = std::filesystem;

namespace {

// The folders of the programs this code runs in: the file holding this function (the
// executable, or a Python extension linking splat statically) and /proc/self/exe.
std::vector<fs::path> program_folders() {
  std::vector<fs::path> folders;
  Dl_info info{};
  std::error_code ec;
  if (dladdr(reinterpret_cast<void*>(&program_folders), &info) && info.dli_fname &&
      std::string(info.dli_fname).find('/') != std::string::npos) {
    const fs::path p = fs::canonical(info.dli_fname, ec);
    if (!ec) folders.push_back(p.parent_path());
  }
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) folders.push_back(exe.parent_path());
  return folders;
}

std::vector<std::string> candidates() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("SPLAT_OIIO_MODULE"); env && *env) return {env};
  for (const fs::path& folder : program_folders()) {
    paths.push_back((folder / kModuleBesideBinary).lexically_normal().string());
    paths.push_back((folder / "../lib/splat/splat_oiio.so").lexically_normal().string());
    // The Python extension, installed in LIBDIR/splat/python/splat/.
    paths.push_back((folder / "../../splat_oiio.so").lexically_normal().string());
  }
  paths.push_back(kModuleInstalled);
  paths.push_back(kModuleBuilt);
  return paths;
}

}  // namespace

Module& module(const std::string& why) {
  static std::mutex mutex;
  static Module* loaded = nullptr;
  std::lock_guard lock(mutex);
  if (loaded) return *loaded;
  std::string tried, last_error;
  for (const std::string& path : candidates()) {
    std::error_code ec;
    if (tried.find(path) != std::string::npos) continue;
    tried += (tried.empty() ? "" : ", ") + path;
    if (!fs::exists(path, ec)) continue;
    // Never closed: the module's code stays mapped for the objects it made.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      last_error = dlerror();
      continue;
    }
    using Entry = Module* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, "splat_oiio_module"));
    if (!entry) {
      last_error = path + " has no splat_oiio_module";
      continue;
    }
    loaded = entry();
    return *loaded;
  }
  input_error(why, "needs OpenImageIO, whose module splat_oiio.so {} (looked at {}; set SPLAT_OIIO_MODULE)",
              last_error.empty() ? "was not found" : "did not load: " + last_error, tried);
}

}  // namespace splat::oiio
