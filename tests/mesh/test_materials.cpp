/// OBJ materials: usemtl per face, the MTL's map_Kd (relative, Windows separators, spaces in
/// names) and Kd where a material has no map; each material an object of its own texture, in
/// both mappings; a texture given in the scene overrides them; a missing map names its line.

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/image/image_io.hpp"
#include "helpers.hpp"
#include "mesh/io/load.hpp"
#include "mesh/io/materials.hpp"
#include "splat/render/render_scene.hpp"

using namespace splat;
namespace fs = std::filesystem;

TEST_SUITE_BEGIN("unit");

namespace {

// Two unit squares side by side in the x-z plane: x < 0 with material "red paint", x > 0 with
// "green"; the MTL as given.
std::string write_model(const std::string& d, const std::string& mtl) {
  fs::create_directories(d + "/maps");
  write_image(d + "/maps/red texture.png", Image(32, 32, Rgba{1, 0, 0, 1}), {});
  std::ofstream(d + "/two.mtl") << mtl;
  std::ofstream(d + "/two.obj") << "mtllib two.mtl\n"
                                   "v -1 0 -0.5\nv 0 0 -0.5\nv 1 0 -0.5\nv 1 0 0.5\nv 0 0 0.5\nv -1 0 0.5\n"
                                   "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                   "usemtl red paint\nf 1/1 2/2 5/3 6/4\n"
                                   "usemtl green\nf 2/1 3/2 4/3 5/4\n";
  return d + "/two.obj";
}

const std::string kMtl =
    "# two materials\nnewmtl red paint\nKd 0.2 0.2 0.2\nmap_Kd -s 1 1 1 maps\\red texture.png\n\n"
    "newmtl green\nKd 0 1 0\n";

SceneRender render(const std::string& obj, const std::string& texture, Mapping mapping) {
  const std::string scene = fmt::format(R"({{
    "camera": {{"eye": [0, 2.4, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fov_y_deg": 45, "width": 64,
               "height": 48}},
    "shading": {{"model": "none"}},
    "objects": [{{"mesh": {{"file": "{}"}}{}}}]}})",
                                        obj, texture);
  SceneRenderOptions o;
  o.quiet = true;
  return render_scene(parse_scene_text(scene, obj + ".json"), mapping, o);
}

}  // namespace

TEST_CASE("read_mtl: Kd, map_Kd with options, Windows separators and spaces, usemtl per face") {
  const std::string d = test::temp_folder("mtl");
  const std::string obj = write_model(d, kMtl);
  const std::vector<Material> m = read_mtl(d + "/two.mtl");
  REQUIRE(m.size() == 2);
  CHECK(m[0].name == "red paint");
  CHECK(m[0].map_kd == d + "/maps/red texture.png");
  CHECK(m[0].where == d + "/two.mtl:2");
  CHECK(m[1].name == "green");
  CHECK(m[1].map_kd.empty());
  CHECK(m[1].kd == Vec3(0, 1, 0));
  const TriangleMesh mesh = load_mesh(obj);
  REQUIRE(mesh.face_count() == 4);
  CHECK(mesh.materials == std::vector<std::string>{"red paint", "green"});
  CHECK(mesh.material == std::vector<int>{0, 0, 1, 1});
  CHECK(mesh.material_library == d + "/two.mtl");
}

TEST_CASE("read_mtl finds a map_Kd written in another case, or by an artist's absolute path, beside it") {
  const std::string d = test::temp_folder("mtl-find");
  write_image(d + "/wood.png", Image(2, 2, Rgba{1, 0, 0, 1}), {});
  std::ofstream(d + "/m.mtl") << "newmtl a\nmap_Kd WOOD.PNG\nnewmtl b\nmap_Kd D:\\work\\textures\\wood.png\n";
  const std::vector<Material> m = read_mtl(d + "/m.mtl");
  REQUIRE(m.size() == 2);
  CHECK(m[0].map_kd == d + "/wood.png");
  CHECK(m[1].map_kd == d + "/wood.png");
  CHECK(find_named_file("//wood.png", d + "/x.blend") == d + "/wood.png");  // Blender's "beside the file"
  CHECK(find_named_file("stone.png", d + "/m.mtl").empty());
}

TEST_CASE("each material's texture on its own faces, in both mappings, and a scene texture overrides them") {
  const std::string d = test::temp_folder("mtl-render");
  const std::string obj = write_model(d, kMtl);
  for (const Mapping mapping : {Mapping::backward, Mapping::forward}) {
    CAPTURE(to_string(mapping));
    const SceneRender r = render(obj, "", mapping);
    // Seen from above (x right, z down the image, 24 px a unit): the squares fill x 8..56,
    // y 12..36; the left one is the red map, the right one green (Kd).
    int red = 0, green = 0, covered = 0;
    for (int y = 14; y < 34; ++y)
      for (int x = 10; x < 54; ++x) {
        // The seam between the two materials: forward, each one's splats reach past its edge by
        // its kernel's reach (a uniform texture's lattice of 1/3 to 4/3 px cells, jsinc's 3 cells).
        if (std::abs(x - 32) < 4) continue;
        const Rgba c = r.color.at(x, y);
        if (c.a < 0.99f) continue;
        ++covered;
        const bool ok =
            x < 32 ? c.r > 0.99f && c.g < 0.01f && c.b < 0.01f : c.g > 0.99f && c.r < 0.01f && c.b < 0.01f;
        (x < 32 ? red : green) += ok;
      }
    CHECK(covered == 20 * (44 - 7));
    CHECK(red + green == covered);  // every pixel its own material's colour, to 1%
    CHECK(red > 300);
    CHECK(green > 300);
    const SceneRender given =
        render(obj, R"(, "texture": {"procedural": "constant", "color": [0, 0, 1]})", mapping);
    CHECK(given.color.at(16, 24).b > 0.99f);
    CHECK(given.color.at(48, 24).b > 0.99f);
    CHECK(given.color.at(48, 24).g < 0.01f);
  }
}

TEST_CASE("a material's missing map names the MTL line, and no texture with no materials is an error") {
  const std::string d = test::temp_folder("mtl-bad");
  const std::string obj =
      write_model(d, "newmtl red paint\nmap_Kd nowhere\\gone.png\nnewmtl green\nKd 0 1 0\n");
  try {
    render(obj, "", Mapping::backward);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == d + "/two.mtl:2: map_Kd file '" + d + "/nowhere/gone.png' does not exist");
  }
  std::ofstream(d + "/plain.obj") << "v 0 0 0\nv 1 0 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";
  CHECK_THROWS_WITH_AS(render(d + "/plain.obj", "", Mapping::backward),
                       doctest::Contains("/objects/0/texture: required"), InputError);
}

TEST_CASE(
    "a PLY's comment TextureFile is its texture when the scene gives none, and a missing one names its "
    "line") {
  const std::string d = test::temp_folder("ply-texture");
  fs::create_directories(d + "/maps");
  write_image(d + "/maps/red.png", Image(16, 16, Rgba{1, 0, 0, 1}), {});
  auto ply =
      [&](const std::string& name, const std::string& texture) {
        std::ofstream(d + "/" + name)
            << "ply\nformat ascii 1.0\ncomment made by a test\ncomment TextureFile " << texture
            << "\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
               "property float texture_u\nproperty float texture_v\nelement face 1\n"
               "property list uchar int vertex_indices\nend_header\n"
               "-1 0 -0.5 0 1\n1 0 -0.5 1 1\n1 0 0.5 1 0\n-1 0 0.5 0 0\n4 3 2 1 0\n";
        return d + "/" + name;
      };
  const std::string good = ply("red.ply", "maps\\red.png");
  CHECK(load_mesh(good).texture_file == d + "/maps/red.png");
  for (const Mapping mapping : {Mapping::backward, Mapping::forward}) {
    const SceneRender r = render(good, "", mapping);
    CHECK(r.color.at(32, 24).r > 0.99f);
    CHECK(r.color.at(32, 24).g < 0.01f);
  }
  try {
    render(ply("gone.ply", "gone.png"), "", Mapping::backward);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == d + "/gone.ply:4: TextureFile '" + d + "/gone.png' does not exist");
  }
}

TEST_SUITE_END();
