#include "helpers.hpp"

#include "mesh/io/assimp_file.hpp"
#include "splat/forward/splatter.hpp"
#include "splat/scene/scene_objects.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace splat::test {

const char* const kSlantedPlane = R"({
  "camera": {"eye": [0.1, 1.6, 1.6], "target": [0, 0, -0.2], "fov_y_deg": 45, "width": 160, "height": 120},
  "shading": {"model": "none"},
  "objects": [{"mesh": {"shape": "plane", "size": [4, 4]},
               "texture": {"procedural": "zoneplate", "size": [256, 256]}, "address": "clamp"}]
})";

Image noise_image(int width, int height, uint32_t seed) {
  Image img(width, height);
  uint32_t state = seed * 747796405u + 2891336453u;
  auto next = [&] {
    state = state * 747796405u + 2891336453u;
    uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return static_cast<float>(((word >> 22u) ^ word) >> 8) / 16777216.0f;
  };
  for (size_t i = 0; i < img.pixel_count(); ++i) img.data()[i] = {next(), next(), next(), next()};
  return img;
}

Image impulse_image(int width, int height, int i, int j) {
  Image img(width, height);
  img.at(i, j) = {1, 1, 1, 1};
  return img;
}

Homography affine(const Mat2& m, const Vec2& b) {
  Mat3 h = Mat3::Identity();
  h.block<2, 2>(0, 0) = m;
  h.block<2, 1>(0, 2) = b;
  return Homography(h);
}

Image warp(const Image& image, const Homography& h, const std::string& spec, int width, int height,
           Address address, int threads) {
  Texture texture(image, address);
  auto filter = make_filter(spec, "test");
  filter->prepare(texture);
  return render_backward(texture, HomographyMap(h), *filter, width, height, threads).image;
}

double max_abs_diff(const Image& a, const Image& b) {
  double m = 0;
  for (size_t i = 0; i < a.pixel_count(); ++i)
    for (int c = 0; c < 4; ++c)
      m = std::max(m, std::abs(static_cast<double>(a.data()[i][c]) - b.data()[i][c]));
  return m;
}

RunResult run_tool(const std::string& args) {
  const std::string dir = temp_folder("run");
  const std::string cmd =
      std::string(SPLAT_EXE) + " " + args + " 2>" + dir + "/stderr.txt >" + dir + "/stdout.txt";
  int status = std::system(cmd.c_str());
  RunResult r{WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), "", ""};
  for (auto [name, text] : {std::pair{"/stderr.txt", &r.err}, std::pair{"/stdout.txt", &r.out}})
    *text = read_file(dir + name);
  return r;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string temp_folder(const std::string& name) {
  // Every folder made goes when the test program exits (a failing test's too: its outputs are
  // named in its messages, and SPLAT_KEEP_TEST_FOLDERS=1 keeps them to look at).
  struct Made {
    std::vector<std::filesystem::path> folders;
    ~Made() {
      if (std::getenv("SPLAT_KEEP_TEST_FOLDERS")) return;
      std::error_code ignored;
      for (const auto& f : folders) std::filesystem::remove_all(f, ignored);
    }
  };
  static Made made;
  static int counter = 0;
  auto dir = std::filesystem::temp_directory_path() /
             ("splat-test-" + std::to_string(::getpid()) + "-" + name + "-" + std::to_string(counter++));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  made.folders.push_back(dir);
  return dir.string();
}

SurfaceSamples forward_samples(const Scene& scene, const std::string& filter) {
  const PreparedScene prepared(scene, filter, "test");
  SampleOptions o;
  o.max_footprint = splat_max_footprint(*prepared.filter);
  o.lod_footprint = o.max_footprint / 2;
  o.pyramid = true;
  o.reconstruction = make_reconstruction(*prepared.filter);
  return make_surface_samples(prepared.objects, prepared.camera, o, 2);
}

Moments moments(const std::vector<const TriangleMesh*>& meshes) {
  Moments m;
  for (const TriangleMesh* mesh : meshes)
    for (size_t f = 0; f < mesh->face_count(); ++f) {
      const Vec3 a = mesh->corner(f, 0), b = mesh->corner(f, 1), c = mesh->corner(f, 2);
      const double area = 0.5 * (b - a).cross(c - a).norm();
      m.area += area;
      m.centroid += area * (a + b + c) / 3;
      if (mesh->has_uvs()) m.uv += area * (mesh->uvs[f][0] + mesh->uvs[f][1] + mesh->uvs[f][2]) / 3;
    }
  m.centroid /= m.area, m.uv /= m.area;
  return m;
}

void check_assimp_agrees(const std::vector<const TriangleMesh*>& own, const std::string& file) {
  const auto through_assimp = load_assimp(file);
  std::vector<const TriangleMesh*> parts;
  for (const ModelPart& p : through_assimp->parts) parts.push_back(&p.mesh);
  const Moments a = moments(own), b = moments(parts);
  CHECK(a.area == doctest::Approx(b.area).epsilon(1e-9));
  CHECK((a.centroid - b.centroid).norm() < 1e-9);
  if (own.front()->has_uvs()) CHECK((a.uv - b.uv).norm() < 1e-9);
}

}  // namespace splat::test
