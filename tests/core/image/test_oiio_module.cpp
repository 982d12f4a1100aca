// The tool runs without OpenImageIO unless a job needs it: the executable does not link it, every
// render and warp to PNG, JPEG, TIFF or EXR works with its module missing, and what needs the
// module says so in one line.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "helpers.hpp"

using namespace splat;

TEST_SUITE_BEGIN("e2e");

TEST_CASE("the splat executable links neither OpenImageIO nor what it pulls in") {
  const std::string d = test::temp_folder("needed");
  REQUIRE(std::system(("readelf -d " SPLAT_EXE " > " + d + "/dyn.txt").c_str()) == 0);
  const std::string dyn = test::read_file(d + "/dyn.txt");
  CHECK(dyn.find("(NEEDED)") != std::string::npos);
  for (const char* lib : {"libOpenImageIO", "libopencv", "libavcodec", "libgdal"}) {
    CAPTURE(lib);
    CHECK(dyn.find(lib) == std::string::npos);
  }
}

TEST_CASE(
    "without the OpenImageIO module: renders to PNG, JPEG, TIFF and EXR work, a BMP or the oiio filter say "
    "what is missing") {
  const std::string d = test::temp_folder("no-oiio");
  const std::string none = "SPLAT_OIIO_MODULE=" + d + "/none.so ";
  const std::string scene = std::string(SPLAT_SOURCE_DIR) + "/scenes/bunny-text.json";
  const std::string small = " --set camera.width=64 --set camera.height=48 --quiet";
  // run_tool puts the tool's path first: a --version of its own, then the command with the
  // module's path pointing at nothing.
  auto without = [&](const std::string& args) {
    return test::run_tool("--version >/dev/null; env " + none + SPLAT_EXE + " " + args);
  };
  for (const char* ext : {"png", "jpg", "tif", "exr"}) {
    CAPTURE(ext);
    const std::string out = d + "/a." + ext;
    const auto r = without("render " + scene + small + " -o " + out);
    CHECK(r.exit_code == 0);
    CHECK(r.err == "");
    CHECK(test::read_file(out).size() > 100);
    CHECK(without("warp " + out + " " + d + "/w." + ext + " --homography '1 0 0 0 1 0 0 0 1'").exit_code ==
          0);
  }
  const auto bmp = without("render " + scene + small + " -o " + d + "/a.bmp");
  CHECK(bmp.exit_code == 1);
  CHECK(bmp.err.find("a.bmp: needs OpenImageIO, whose module splat_oiio.so was not found") !=
        std::string::npos);
  CHECK(std::count(bmp.err.begin(), bmp.err.end(), '\n') == 1);
  const auto filter = without("render " + scene + small + " --filter oiio -o " + d + "/b.png");
  CHECK(filter.exit_code == 1);
  CHECK(filter.err.find("filter oiio: needs OpenImageIO") != std::string::npos);
  CHECK_FALSE(std::ifstream(d + "/b.png").good());
  // With the module where the build put it, both work.
  CHECK(test::run_tool("render " + scene + small + " -o " + d + "/a.bmp").exit_code == 0);
  CHECK(test::run_tool("render " + scene + small + " --filter oiio -o " + d + "/b.png").exit_code == 0);
}

TEST_SUITE_END();
