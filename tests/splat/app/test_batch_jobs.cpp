// `splat batch`: jobs in one process give the files the same command lines give one process
// each, and a failing job is reported and skipped.
#include <doctest/doctest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "helpers.hpp"

using namespace splat;

TEST_SUITE_BEGIN("e2e");

TEST_CASE(
    "batch: each job's file is the one its own process writes, a failing job is reported and the rest go "
    "on") {
  const std::string d = test::temp_folder("batch");
  const std::string root = SPLAT_SOURCE_DIR;
  const std::string small = "\"--set\", \"camera.width=64\", \"--set\", \"camera.height=48\", \"--quiet\"";
  const std::vector<std::string> jobs = {
      "[\"render\", \"" + root + "/scenes/torus-checker.json\", \"--mapping\", \"forward\", " + small +
          ", \"-o\", \"" + d + "/a.png\"]",
      "[\"render\", \"" + root + "/scenes/nowhere.json\", \"-o\", \"" + d + "/x.png\"]",
      "# a comment, then a blank line",
      "",
      "[\"render\", \"" + root + "/scenes/bunny-text.json\", " + small + ", \"-o\", \"" + d +
          "/b.exr\", \"--aov\", \"depth\"]",
      "[\"texture\", \"checker:size=[32,32]\", \"-o\", \"" + d + "/t.png\"]",
      "[\"warp\", \"" + d + "/t.png\", \"" + d + "/w.png\", \"--homography\", \"1.5 0 0 0 1.5 0 0 0 1\"]"};
  {
    std::ofstream f(d + "/jobs.jsonl");
    for (const auto& j : jobs) f << j << "\n";
  }
  const auto r = test::run_tool("batch " + d + "/jobs.jsonl --quiet");
  CHECK(r.exit_code == 1);  // one job failed
  CHECK(r.err == "splat: " + d + "/jobs.jsonl:2: " + root + "/scenes/nowhere.json: no such file\n");
  std::istringstream lines(r.out);
  std::vector<nlohmann::json> results;
  for (std::string l; std::getline(lines, l);) results.push_back(nlohmann::json::parse(l));
  REQUIRE(results.size() == 5);
  CHECK(results[1]["exit"] == 1);
  CHECK(results[1]["line"] == 2);
  for (int k : {0, 2, 3, 4}) CHECK(results[k]["exit"] == 0);
  CHECK(results[4]["line"] == 7);
  // The same jobs, one process each.
  const std::string s = " --set camera.width=64 --set camera.height=48 --quiet";
  REQUIRE(test::run_tool("render " + root + "/scenes/torus-checker.json --mapping forward" + s + " -o " + d +
                         "/a2.png")
              .exit_code == 0);
  REQUIRE(
      test::run_tool("render " + root + "/scenes/bunny-text.json" + s + " -o " + d + "/b2.exr --aov depth")
          .exit_code == 0);
  REQUIRE(test::run_tool("warp " + d + "/t.png " + d + "/w2.png --homography '1.5 0 0 0 1.5 0 0 0 1'")
              .exit_code == 0);
  for (const char* n : {"a", "b", "w"}) {
    CAPTURE(n);
    const std::string ext = std::string(n) == "b" ? ".exr" : ".png";
    const std::string one = test::read_file(d + "/" + n + ext);
    CHECK(one.size() > 100);
    CHECK(one == test::read_file(d + "/" + n + "2" + ext));
  }
}

TEST_CASE("batch: a malformed jobs file is one error naming its line") {
  const std::string d = test::temp_folder("batch-bad");
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"[\"render\"\n", "jobs.jsonl:1: not JSON"},
           {"{\"render\": 1}\n", "jobs.jsonl:1: a job is a JSON array"},
           {"\n[\"batch\", \"x\"]\n", "jobs.jsonl:2: a batch job cannot be another batch"},
           {"# nothing\n", "jobs.jsonl: holds no jobs"}}) {
    CAPTURE(text);
    std::ofstream(d + "/jobs.jsonl") << text;
    const auto r = test::run_tool("batch " + d + "/jobs.jsonl");
    CHECK(r.exit_code == 1);
    CHECK(r.err.find(message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
}

TEST_SUITE_END();
