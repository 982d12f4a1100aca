#include "mesh/io/assimp_child.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <new>
#include <type_traits>

#include <fmt/format.h>

#include "core/base/memory_budget.hpp"

namespace splat::assimp {

namespace {

// The scene as bytes: lengths as uint64, then the raw values.
struct Writer {
  std::string bytes;
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const std::string& s) {
    put(static_cast<uint64_t>(s.size()));
    bytes += s;
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put(static_cast<uint64_t>(v.size()));
    if (!v.empty()) bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

struct Reader {
  const std::string& bytes;
  size_t at = 0;
  bool ok = true;
  bool take(void* to, size_t n) {
    if (!ok || n > bytes.size() - at) return ok = false;
    if (n > 0) std::memcpy(to, bytes.data() + at, n);  // an empty vector's data() may be null
    at += n;
    return true;
  }
  template <class T>
  void get(T& v) {
    take(&v, sizeof v);
  }
  void get(std::string& s) {
    uint64_t n = 0;
    get(n);
    if (!ok || n > bytes.size() - at) return void(ok = false);
    s.assign(bytes.data() + at, n);
    at += n;
  }
  template <class T>
  void get(std::vector<T>& v) {
    uint64_t n = 0;
    get(n);
    if (!ok || n > (bytes.size() - at) / sizeof(T)) return void(ok = false);
    v.resize(n);
    take(v.data(), n * sizeof(T));
  }
};

template <class IO, class S>
void fields(IO& io, S& s) {
  io.put_or_get(s.format);
  io.count(s.meshes, [&](auto& m) {
    io.put_or_get(m.where), io.put_or_get(m.positions), io.put_or_get(m.normals), io.put_or_get(m.uvs);
    io.put_or_get(m.colors), io.put_or_get(m.triangles), io.put_or_get(m.polygon_sizes);
    io.put_or_get(m.polygon_corners), io.put_or_get(m.material);
  });
  io.count(s.materials, [&](auto& m) {
    io.put_or_get(m.name), io.put_or_get(m.diffuse), io.put_or_get(m.texture);
    io.put_or_get(m.wrap_u), io.put_or_get(m.wrap_v);
  });
  io.count(s.textures, [&](auto& t) {
    io.put_or_get(t.name), io.put_or_get(t.width), io.put_or_get(t.height), io.put_or_get(t.rgba);
  });
  io.count(s.cameras, [&](auto& c) {
    io.put_or_get(c.name), io.put_or_get(c.eye), io.put_or_get(c.target), io.put_or_get(c.up);
    io.put_or_get(c.fov_x_deg), io.put_or_get(c.aspect), io.put_or_get(c.near);
  });
  io.put_or_get(s.animations), io.put_or_get(s.bones), io.put_or_get(s.morph_targets);
  io.put_or_get(s.skipped_primitives);
}

struct Put {
  Writer w;
  template <class T>
  void put_or_get(const T& v) {
    w.put(v);
  }
  template <class V, class F>
  void count(const V& v, F&& f) {
    w.put(static_cast<uint64_t>(v.size()));
    for (const auto& x : v) f(x);
  }
};

struct Get {
  Reader r;
  template <class T>
  void put_or_get(T& v) {
    r.get(v);
  }
  template <class V, class F>
  void count(V& v, F&& f) {
    uint64_t n = 0;
    r.get(n);
    if (!r.ok || n > r.bytes.size()) return void(r.ok = false);
    v.resize(n);
    for (auto& x : v) f(x);
  }
};

bool write_all(int fd, const std::string& s) {
  for (size_t at = 0; at < s.size();) {
    const ssize_t n = write(fd, s.data() + at, s.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    at += static_cast<size_t>(n);
  }
  return true;
}

[[noreturn]] void child(Module& module, const std::string& path, long max_faces, int fd) {
  // Assimp's own prints (some parsers write to stdout and stderr directly) go nowhere.
  const int null = open("/dev/null", O_WRONLY);
  if (null >= 0) dup2(null, 1), dup2(null, 2);
  // The memory budget bounds what the child maps past what it holds at the fork: a parser that
  // allocates without end (Assimp 5.2 on an IQM file of a bad mesh offset) fails an allocation
  // there, where it took the machine's 24 GB and the kernel's OOM killer, which may pick another
  // process. (Past its present size: a sanitizer's shadow is terabytes of address space.)
  unsigned long long pages = 0;
  if (FILE* statm = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(statm, "%llu", &pages) != 1) pages = 0;
    std::fclose(statm);
  }
  if (pages > 0) {
    const auto bytes = static_cast<rlim_t>(pages * static_cast<unsigned long long>(sysconf(_SC_PAGESIZE)) +
                                           static_cast<unsigned long long>(kMemoryBudgetBytes));
    const rlimit limit{bytes, bytes};
    setrlimit(RLIMIT_AS, &limit);
  }
  ImportedScene scene;
  std::string error;
  Put out;
  bool ok = false;
  try {
    ok = module.read(path, max_faces, scene, error);
  } catch (const std::bad_alloc&) {
    ok = false, error = "std::bad_alloc";
  }
  // Assimp catches the failed allocation itself and gives its what() as the reason.
  if (!ok && error.find("bad_alloc") != std::string::npos) {
    scene = {};
    error = fmt::format("Assimp asked for more than the {:.0f} GiB memory budget reading it",
                        kMemoryBudgetBytes / (1ull << 30));
  }
  out.w.put(static_cast<uint8_t>(ok));
  if (ok)
    fields(out, scene);
  else
    out.w.put(error);
  _exit(write_all(fd, out.w.bytes) ? 0 : 3);
}

}  // namespace

bool read_in_child(Module& module, const std::string& path, long max_faces, double timeout_seconds,
                   ImportedScene& out, std::string& error) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return error = "no pipe for Assimp's child process", false;
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]), close(fds[1]);
    return error = "no child process for Assimp (fork failed)", false;
  }
  if (pid == 0) {
    close(fds[0]);
    child(module, path, max_faces, fds[1]);
  }
  close(fds[1]);
  std::string bytes;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_seconds);
  bool timed_out = false;
  char buffer[1 << 16];
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::min<long>(left.count(), 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buffer, static_cast<size_t>(n));
  }
  close(fds[0]);
  if (timed_out) kill(pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    return error = fmt::format("Assimp did not finish reading it in {:g} s", timeout_seconds), false;
  if (WIFSIGNALED(status))
    return error = fmt::format("Assimp crashed reading it ({}): a file its reader cannot take",
                               strsignal(WTERMSIG(status))),
           false;
  Get in{Reader{bytes}};
  uint8_t ok = 0;
  in.r.get(ok);
  if (in.r.ok && ok) {
    fields(in, out);
    if (in.r.ok && in.r.at == bytes.size()) return true;
  } else if (in.r.ok) {
    in.r.get(error);
    if (in.r.ok) return false;
  }
  return error = "Assimp's child process ended without a scene", false;
}

}  // namespace splat::assimp
