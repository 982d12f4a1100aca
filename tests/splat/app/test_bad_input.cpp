/// The bad-input matrix of the robustness issue, run against the built tool: each case exits 1
/// (bad input) or 2 (bad usage) with one line on stderr naming the file and place, and leaves no
/// file behind. Extreme but valid inputs render.

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <fmt/format.h>

#include "helpers.hpp"

namespace fs = std::filesystem;

TEST_SUITE_BEGIN("e2e");
namespace test = splat::test;

namespace {

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::set<std::string> files_of(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// A scene whose one object has the given mesh (and texture), with a 32 x 32 camera and the extra
// camera or object keys.
std::string scene(const std::string& mesh, const std::string& camera_extra = "",
                  const std::string& texture = R"({"procedural": "checker", "size": [32, 32]})") {
  return fmt::format(
      R"({{"camera": {{"eye": [0, 0.4, 2.2], "target": [0, 0, 0], "width": 32, "height": 32{}}},
                         "objects": [{{"mesh": {}, "texture": {}}}]}})",
      camera_extra, mesh, texture);
}

struct Case {
  std::string name;  ///< the file written for the case (scene or mesh), or empty
  std::string content;
  std::string args;  ///< with {d} for the folder
  int code;
  std::string says;
};

// A binary PLY of a triangle's three vertices and one face of `corners` corners (a 32-bit
// count): OpenMesh's reader is quadratic in a face's corners.
std::string ply_long_face(int corners) {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n";
  auto put = [&](auto v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); };
  for (const float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(v);
  put(int32_t{corners});
  for (int i = 0; i < corners; ++i) put(int32_t{i % 3});
  return s;
}

}  // namespace

TEST_CASE("the bad-input matrix: exit 1 or 2, one line naming the place, nothing written") {
  const std::string d = test::temp_folder("bad-input");
  write_text(d + "/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
  write_text(d + "/good.json", scene(R"({"file": "tri.obj"})"));
  const std::vector<Case> cases = {
      // files
      {"", "", "render {d}/none.json -o {d}/o.png", 1, "none.json: no such file"},
      {"", "", "render {d} -o {d}/o.png", 1, "is a folder"},
      {"s1.json", scene(R"({"file": "missing.obj"})"), "render {d}/s1.json -o {d}/o.png", 1,
       "missing.obj: no such file"},
      {"m2.obj", std::string("\x00\x01garbage\xff", 11), "render {d}/s2.json -o {d}/o.png", 1, "m2.obj"},
      {"m3.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n0\n",
       "render {d}/s3.json -o {d}/o.png", 1, "m3.ply"},
      {"m4.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "render {d}/s4.json -o {d}/o.png", 1, "m4.off"},
      // found by fuzzing: OpenMesh reserved what a garbled OFF header said (GBs)
      {"mC.off", "OFF\n0 ]]]]\n", "render {d}/sC.json -o {d}/o.png", 1, "mC.off: malformed OFF header"},
      {"mJ.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n-3 0 1 2\n3 1 3 2\n",
       "render {d}/sJ.json -o {d}/o.png", 1, "malformed OFF face 0"},
      {"mL.off", "OFF\n4 2 0\n0 0 0\n1 00\n0 x\n1 1 0\n3 0 1 2\n3 1 3 2\n4444444444444444444444\n",
       "render {d}/sL.json -o {d}/o.png", 1, "mL.off: malformed OFF"},
      {"mI.off", "OFF 0 3 0\n\xf5\xcc\n", "render {d}/sI.json -o {d}/o.png", 1,
       "the counts go on the next line"},
      {"mD.off", "OFF\n900000000 900000000 0\n0 0 0\n", "render {d}/sD.json -o {d}/o.png", 1,
       "more than a file"},
      {"m5.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", "render {d}/s5.json -o {d}/o.png",
       1, "m5.stl"},
      {"m6.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "render {d}/s6.json -o {d}/o.png", 1,
       "m6.obj: 3 vertices and no faces: a point cloud is an object {\"points\""},
      {"m7.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nv inf 1 1\nf 1 2 3\nf 2 3 4\n",
       "render {d}/s7.json -o {d}/o.png", 1, "m7.obj"},
      {"m8.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "render {d}/s8.json -o {d}/o.png", 1, "m8.obj"},
      // found by fuzzing: OpenMesh's PLY reader crashed on a property before any element
      {"m9.ply", "ply\nformat ascii 1.0\nproperty float v\nelement face 1\nend_header\n",
       "render {d}/s9b.json -o {d}/o.png", 1, "m9.ply:3: malformed PLY header"},
      // found by fuzzing: OpenMesh's PLY reader looped without end on a property without a name
      {"mK.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float \nend_header\n0\n",
       "render {d}/sK.json -o {d}/o.png", 1, "mK.ply:5: malformed PLY header"},
      // found by fuzzing: OpenMesh reads a PLY header word by word, and a line of more words
      // than its kind has looped at the end of the file
      {"mM.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nelement  1 0 0 property "
       "list\nend_header\n",
       "render {d}/sM.json -o {d}/o.png", 1, "mM.ply:5: malformed PLY header"},
      {"mO.obj", "v 1 0 0\nv 0 1 0\nv 1 1 1e300\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n",
       "render {d}/sO.json -o {d}/o.png", 1, "mO.obj:3: 'v' line: a number beyond a float's range"},
      {"mN.obj", "v 0 0 0\n\x0bv 1 0 0\nv 0 1 0\nf 1 2 3\n", "render {d}/sN.json -o {d}/o.png", 1,
       "mN.obj:4: face corner '3'"},
      // found by fuzzing: a face's count of -1 read as 4 billion vertex numbers (a hang)
      {"mP.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n-1 0 1\n",
       "render {d}/sP.json -o {d}/o.png", 1,
       "mP.ply: face 0, property 'vertex_indices': a list count of '-1'"},
      // a binary face of more corners than the ASCII check allows (OpenMesh is quadratic in them)
      {"mR.ply", ply_long_face(1001), "render {d}/sR.json -o {d}/o.png", 1,
       "mR.ply: a face of 1001 corners: more than splat reads (1000)"},
      // found by fuzzing: OpenMesh's OBJ reader crashed on a face before any vertex, and on a
      // vertex of stray bytes (dropped, but counted by negative indices)
      {"mA.obj", "vt 1 1\nf 1/1 2/1 3/1\n", "render {d}/sA.json -o {d}/o.png", 1, "mA.obj:2: face corner"},
      {"mB.obj", "v 0 0 0\nv 1 0 0\nv \xca 1 0\nvt 0 0\nf 1/1 2/1 3/1\n", "render {d}/sB.json -o {d}/o.png",
       1, "mB.obj:3: malformed 'v' line"},
      {"mQ.obj", "v 0 0 0\nv 1 1 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 4\n", "render {d}/sQ.json -o {d}/o.png", 1,
       "mQ.obj:5: a polygon of 4 corners that crosses itself"},
      {"s9.json", scene(R"({"file": "tri.obj"})", "", R"({"file": "tri.obj"})"),
       "render {d}/s9.json -o {d}/o.png", 1, "tri.obj: cannot read image"},
      // JSON
      {"j1.json", "", "render {d}/j1.json -o {d}/o.png", 1, "j1.json:1:1: malformed JSON"},
      {"j2.json", R"({"camera": )", "render {d}/j2.json -o {d}/o.png", 1, "j2.json:1:"},
      {"j3.json", R"({"camera": {"width": "wide"}, "objects": []})", "render {d}/j3.json -o {d}/o.png", 1,
       "j3.json:/camera/width"},
      {"j4.json", scene(R"({"shape": "plane"})").replace(0, 1, R"({"bogus": 1, )"),
       "render {d}/j4.json -o {d}/o.png", 1, "bogus"},
      {"j5.json", R"({"objects": [{"texture": {"procedural": "checker"}}]})",
       "render {d}/j5.json -o {d}/o.png", 1, "j5.json:/objects/0/mesh"},
      {"j6.json", "[1, 2]", "render {d}/j6.json -o {d}/o.png", 1, "j6.json:/"},
      // found by fuzzing: a number past double's range, and bytes that are not UTF-8 in a message
      {"j7.json", R"({"camera": {"width": 1e99999}})", "render {d}/j7.json -o {d}/o.png", 1, "out of range"},
      {"", "", "render {d}/good.json -o {d}/o.png --filter 'supersample:n=\xff'", 2, "whole number"},
      {"", "", "render {d}/good.json -o {d}/o.png --set objects.2666666644=1", 2, "not an element"},
      {"", "", "render {d}/good.json -o {d}/o.png --set x.6666666644=1", 2, "does not exist"},
      // filters and values
      {"", "", "render {d}/good.json -o {d}/o.png --filter nosuch", 2, "unknown filter 'nosuch'"},
      {"", "", "render {d}/good.json -o {d}/o.png --filter jsinc:radius=0", 2, "out of range"},
      {"", "", "render {d}/good.json -o {d}/o.png --filter ewa:cuttoff=2", 2, "unknown parameter"},
      {"", "", "reference {d}/good.json --spp 0 -o {d}/o.png", 2, "--spp"},
      {"", "", "render {d}/good.json -o {d}/o.png --set camera.width=-4", 1,
       "--set camera.width=-4: -4 is outside"},
      {"t1.json", scene(R"({"shape": "plane"})", "", R"({"procedural": "checker", "size": [0, 8]})"),
       "render {d}/t1.json -o {d}/o.png", 2, "t1.json:/objects/0/texture"},
      {"t2.json", scene(R"({"shape": "plane"})", "", R"({"procedural": "checker", "size": [1e9, 1e9]})"),
       "render {d}/t2.json -o {d}/o.png", 2, "t2.json:/objects/0/texture"},
      {"t3.json", scene(R"({"shape": "sphere", "segments": [0, 0]})"), "render {d}/t3.json -o {d}/o.png", 2,
       "t3.json:/objects/0/mesh"},
      // camera
      {"c1.json", scene(R"({"shape": "plane"})").replace(0, 0, ""),
       "render {d}/c1.json -o {d}/o.png --set "
       "camera.target=[0,0.4,2.2]",
       1, "c1.json:/camera"},
      {"c2.json", scene(R"({"shape": "plane"})", R"(, "up": [0, -0.4, -2.2])"),
       "render {d}/c2.json -o {d}/o.png", 1, "c2.json:/camera"},
      {"c3.json", scene(R"({"shape": "plane"})", R"(, "fov_y_deg": 0)"), "render {d}/c3.json -o {d}/o.png", 1,
       "c3.json:/camera"},
      {"c4.json", scene(R"({"shape": "plane"})", R"(, "fov_y_deg": 180)"), "render {d}/c4.json -o {d}/o.png",
       1, "c4.json:/camera"},
      // sizes: too large for the memory budget, refused before anything is allocated
      {"", "", "render {d}/good.json -o {d}/o.png --set camera.width=16384 --set camera.height=16384", 1,
       "memory budget"},
      // a gigapixel frame renders by windows; the whole of it is past the budget, a side past 32768 refused
      {"", "", "render {d}/good.json -o {d}/o.png --set camera.width=32768 --set camera.height=32768", 1,
       "memory budget"},
      {"", "", "render {d}/good.json -o {d}/o.png --set camera.width=32769", 1,
       "32769 is outside [1, 32768]"},
      {"", "", "reference {d}/good.json -o {d}/o.png --set camera.width=16384 --set camera.height=16384", 1,
       "memory budget"},
      // homographies
      {"", "", "warp {d}/tex.png {d}/o.png --homography \"0 0 0 0 0 0 0 0 0\"", 2, "singular"},
      {"", "", "warp {d}/tex.png {d}/o.png --homography \"1 0 0 0 1 0 0 0.05 -1\"", 2, "horizon"},
      {"", "", "warp {d}/tex.png {d}/o.png --homography \"1 0 0 0 1 0 0 0 -1\"", 2, "behind the viewer"},
      {"", "", "warp {d}/tri.obj {d}/o.png --homography \"1 0 0 0 1 0 0 0 1\"", 1,
       "tri.obj: cannot read image"},
      // outputs and other commands
      {"", "", "render {d}/good.json -o {d}/nowhere/o.png", 1, "does not exist"},
      {"", "", "render {d}/good.json -o {d}/o.xyz", 2, "no image format"},
      {"", "", "compare {d}/tex.png {d}/none.png", 1, "none.png: no such file"},
      {"", "", "study boundary {d}/good.json -o {d}/o --filter trilinear", 2, "backward only"},
  };
  REQUIRE(test::run_tool(fmt::format("texture checker:size=[32,32] -o {}/tex.png", d)).exit_code == 0);
  for (const Case& c : cases)
    if (!c.name.empty()) {
      write_text(d + "/" + c.name, c.content);
      if (c.name[0] == 'm')  // a mesh: a scene that loads it
        write_text(
            d + "/s" + c.name.substr(1, c.name.find('.') - 1) + (c.name == "m9.ply" ? "b" : "") + ".json",
            scene(fmt::format(R"({{"file": "{}"}})", c.name)));
    }
  const std::set<std::string> before = files_of(d);
  for (const Case& c : cases) {
    std::string args = c.args;
    for (size_t p; (p = args.find("{d}")) != std::string::npos;) args.replace(p, 3, d);
    CAPTURE(args);
    const test::RunResult r = test::run_tool(args);
    CHECK(r.exit_code == c.code);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_MESSAGE(r.err.find(c.says) != std::string::npos, r.err);
  }
  CHECK(files_of(d) == before);  // no output, no temporary file
}

TEST_CASE("extreme but valid input renders: grazing, inside a mesh, a 1 x 1 texture, one triangle") {
  const std::string d = test::temp_folder("extreme");
  write_text(d + "/tri.obj", "v -1 0 -1\nv 1 0 -1\nv 0 1 -1\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
  const std::vector<std::pair<std::string, std::string>> scenes = {
      {"grazing", R"({"camera": {"eye": [0, 0.001, 3], "target": [0, 0, 0], "width": 48, "height": 32},
                    "objects": [{"mesh": {"shape": "plane", "size": [100, 100]},
                                 "texture": {"procedural": "checker", "size": [4096, 4096]}}]})"},
      {"inside", R"({"camera": {"eye": [0, 0, 0.2], "target": [0, 0, -1], "width": 32, "height": 32},
                   "objects": [{"mesh": {"shape": "sphere"}, "texture": {"procedural": "zoneplate", "size": [64, 64]}}]})"},
      {"one-texel", R"({"camera": {"width": 32, "height": 32},
                      "objects": [{"mesh": {"shape": "torus"}, "texture": {"procedural": "checker", "size": [1, 1]}}]})"},
      {"one-triangle", R"({"camera": {"eye": [0, 0.3, 2], "target": [0, 0.3, 0], "width": 32, "height": 32},
                         "objects": [{"mesh": {"file": "tri.obj"}, "texture": {"procedural": "checker", "size": [16, 16]}}]})"},
  };
  for (const auto& [name, json] : scenes) {
    write_text(d + "/" + name + ".json", json);
    for (const char* mapping : {"backward", "forward"}) {
      CAPTURE(name);
      CAPTURE(mapping);
      const test::RunResult r = test::run_tool(
          fmt::format("render {0}/{1}.json --mapping {2} -o {0}/{1}-{2}.png --quiet", d, name, mapping));
      CHECK_MESSAGE(r.exit_code == 0, r.err);
      CHECK(fs::exists(fmt::format("{}/{}-{}.png", d, name, mapping)));
    }
  }
}

TEST_SUITE_END();
