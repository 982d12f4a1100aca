/// Atomic outputs: a file appears whole under its name or not at all, and a process stopped by a
/// signal midway leaves no temporary behind.

#include <doctest/doctest.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include <sys/wait.h>
#include <unistd.h>

#include "core/base/files.hpp"
#include "helpers.hpp"

namespace fs = std::filesystem;

TEST_SUITE_BEGIN("unit");

TEST_CASE("a process stopped by SIGTERM while writing removes its temporary file") {
  const std::string dir = splat::test::temp_folder("signal");
  const std::string dest = dir + "/out.png";
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    // The child: a file half written under its temporary name, then the signal.
    splat::remove_temporaries_on_signals();
    const std::string tmp = splat::temporary_path_beside(dest);
    std::ofstream(tmp) << "half an image";
    std::raise(SIGTERM);
    ::_exit(0);  // not reached
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  CHECK(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGTERM);  // it still ends as the signal would end it
  CHECK(fs::is_empty(dir));            // neither the output nor its temporary
}

TEST_CASE("write_file_atomic leaves only the finished file") {
  const std::string dir = splat::test::temp_folder("atomic");
  splat::write_file_atomic(dir + "/a.txt", "content\n");
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
  std::ifstream in(dir + "/a.txt");
  std::string line;
  std::getline(in, line);
  CHECK(line == "content");
}

TEST_SUITE_END();
