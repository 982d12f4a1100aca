#include "core/base/plugin.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#include "core/base/error.hpp"
#include "splat/module_paths.hpp"

namespace splat {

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

std::vector<std::string> candidates(const PluginSpec& spec) {
  if (const char* env = std::getenv(spec.env); env && *env) return {env};
  std::vector<std::string> paths;
  for (const fs::path& folder : program_folders()) {
    paths.push_back((folder / kModulesBesideBinary / spec.file).lexically_normal().string());
    paths.push_back((folder / "../lib/splat" / spec.file).lexically_normal().string());
    // The Python extension, installed in LIBDIR/splat/python/splat/.
    paths.push_back((folder / "../.." / spec.file).lexically_normal().string());
  }
  paths.push_back((fs::path(kModulesInstalled) / spec.file).string());
  paths.push_back((fs::path(kModulesBuilt) / spec.file).string());
  return paths;
}

}  // namespace

void* open_plugin(const PluginSpec& spec, const std::string& why) {
  static std::mutex mutex;
  static std::map<std::string, void*> opened;
  std::lock_guard lock(mutex);
  if (auto it = opened.find(spec.file); it != opened.end()) return it->second;
  std::string tried, last_error;
  for (const std::string& path : candidates(spec)) {
    std::error_code ec;
    if (tried.find(path) != std::string::npos) continue;
    tried += (tried.empty() ? "" : ", ") + path;
    if (!fs::exists(path, ec)) continue;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      last_error = dlerror();
      continue;
    }
    using Entry = void* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, spec.entry));
    if (!entry) {
      last_error = path + " has no " + spec.entry;
      continue;
    }
    return opened[spec.file] = entry();
  }
  input_error(why, "needs {}, whose module {} {} (looked at {}; set {})", spec.library, spec.file,
              last_error.empty() ? "was not found" : "did not load: " + last_error, tried, spec.env);
}

}  // namespace splat
