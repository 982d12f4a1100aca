// Gaussian splat files (mesh/io/gaussian_cloud.hpp): the 3DGS PLY's conventions (channel-major
// f_rest, opacity logits, log scales, w-first quaternions), the .splat layout, and one-line
// refusals naming the property or the Gaussian.

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "helpers.hpp"
#include "mesh/io/gaussian_cloud.hpp"
#include "mesh/io/ply_file.hpp"
#include "splat/scene/model_scene.hpp"

namespace splat {

namespace {

std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// An ASCII 3DGS PLY of one Gaussian at degree `degree` whose every value is its column's index
// times 0.01 (so each property's place in the arrays shows), with `edit` applied to the header.
std::string ascii_ply(int degree, const std::string& header_extra = "", const std::string& row = "") {
  std::vector<std::string> names = {"x", "y", "z", "nx", "ny", "nz", "f_dc_0", "f_dc_1", "f_dc_2"};
  const int k = (degree + 1) * (degree + 1);
  for (int i = 0; i < 3 * (k - 1); ++i) names.push_back(fmt::format("f_rest_{}", i));
  for (const char* n : {"opacity", "scale_0", "scale_1", "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"})
    names.push_back(n);
  std::string text = "ply\nformat ascii 1.0\nelement vertex 1\n";
  for (const std::string& n : names) text += "property float " + n + "\n";
  text += header_extra + "end_header\n";
  if (!row.empty()) return text + row + "\n";
  for (size_t i = 0; i < names.size(); ++i) text += fmt::format("{} ", 0.01 * static_cast<double>(i));
  return text + "\n";
}

std::string refusal(const std::string& path) {
  try {
    read_gaussians(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("a 3DGS PLY is read by its conventions, every degree") {
  const std::string dir = test::temp_folder("gaussians");
  for (int degree = 0; degree <= 3; ++degree) {
    CAPTURE(degree);
    const GaussianCloud c = read_gaussians(write_text(dir + "/g.ply", ascii_ply(degree)));
    REQUIRE(c.size() == 1);
    CHECK(c.sh_degree == degree);
    const int k = c.coefficients(), rest = 3 * (k - 1);
    CHECK(c.position[0].isApprox(Vec3f(0, 0.01f, 0.02f)));
    // f_dc_c is column 6 + c; channel c's coefficient j >= 1 is f_rest_(c (K - 1) + j - 1).
    for (int ch = 0; ch < 3; ++ch) {
      CHECK(c.sh[ch] == doctest::Approx(0.01 * (6 + ch)));
      for (int j = 1; j < k; ++j)
        CHECK(c.sh[j * 3 + ch] == doctest::Approx(0.01 * (9 + ch * (k - 1) + j - 1)));
    }
    const int after = 9 + rest;  // opacity, scales, rotation follow f_rest
    CHECK(c.opacity[0] == doctest::Approx(1 / (1 + std::exp(-0.01 * after))).epsilon(1e-6));
    for (int a = 0; a < 3; ++a) CHECK(c.scale[0][a] == doctest::Approx(std::exp(0.01 * (after + 1 + a))));
    Eigen::Vector4f q(0.01f * (after + 4), 0.01f * (after + 5), 0.01f * (after + 6), 0.01f * (after + 7));
    CHECK((c.rotation[0] - q.normalized()).norm() < 1e-6);  // w first, normalized
  }
}

TEST_CASE("a degree-0 PLY without normals or f_rest (as some exporters write it) reads the same Gaussian") {
  const std::string dir = test::temp_folder("gaussians-sh0");
  std::string lean = ascii_ply(0);
  for (const char* p : {"property float nx\n", "property float ny\n", "property float nz\n"})
    lean.replace(lean.find(p), std::string(p).size(), "");
  // the row without the three normal columns (3, 4, 5): the other values keep their numbers
  lean = lean.substr(0, lean.find("end_header\n") + 11) +
         "0 0.01 0.02 0.06 0.07 0.08 0.09 0.1 0.11 0.12 0.13 0.14 0.15 0.16\n";
  const GaussianCloud a = read_gaussians(write_text(dir + "/full.ply", ascii_ply(0)));
  const GaussianCloud b = read_gaussians(write_text(dir + "/lean.ply", lean));
  REQUIRE(b.size() == 1);
  CHECK(b.sh_degree == 0);
  CHECK(b.position[0] == a.position[0]);
  CHECK(b.scale[0] == a.scale[0]);
  CHECK(b.rotation[0] == a.rotation[0]);
  CHECK(b.opacity[0] == a.opacity[0]);
  CHECK(b.sh == a.sh);
}

TEST_CASE("a written 3DGS PLY reads back, and a .splat file decodes as its viewer encodes it") {
  const std::string dir = test::temp_folder("gaussians");
  GaussianCloud c;
  c.sh_degree = 2;
  for (int i = 0; i < 5; ++i) {
    c.position.push_back(Vec3f(0.1f * i, -0.2f * i, 1.5f));
    c.scale.push_back(Vec3f(0.01f + 0.01f * i, 0.02f, 0.003f));
    c.rotation.push_back(Eigen::Vector4f(1, 0.1f * i, -0.2f, 0.3f).normalized());
    c.opacity.push_back(0.05f + 0.2f * i);
    for (int j = 0; j < 27; ++j) c.sh.push_back(0.01f * j - 0.1f * i);
  }
  write_gaussians_ply(dir + "/w.ply", c);
  GaussianReport report;
  const GaussianCloud back = read_gaussians(dir + "/w.ply", &report);
  CHECK(report.format == "ply binary_little_endian");
  REQUIRE(back.size() == 5);
  CHECK(back.sh_degree == 2);
  for (size_t i = 0; i < 5; ++i) {
    CHECK((back.position[i] - c.position[i]).norm() == 0);
    CHECK((back.scale[i] - c.scale[i]).norm() <= 1e-6 * c.scale[i].norm());
    CHECK((back.rotation[i] - c.rotation[i]).norm() <= 1e-6);
    CHECK(back.opacity[i] == doctest::Approx(c.opacity[i]).epsilon(1e-5));
  }
  CHECK(back.sh == c.sh);

  // 32 bytes: x y z, scales (linear), R G B A, quaternion w x y z as q 128 + 128.
  std::string bytes(32, '\0');
  const float f[6] = {1, 2, 3, 0.5f, 0.25f, 0.125f};
  std::memcpy(bytes.data(), f, 24);
  const unsigned char tail[8] = {255, 128, 0, 51, 255, 128, 128, 128};
  std::memcpy(bytes.data() + 24, tail, 8);
  const GaussianCloud s = read_gaussians(write_text(dir + "/one.splat", bytes));
  REQUIRE(s.size() == 1);
  CHECK(s.sh_degree == 0);
  CHECK(s.position[0] == Vec3f(1, 2, 3));
  CHECK(s.scale[0] == Vec3f(0.5f, 0.25f, 0.125f));
  CHECK(s.opacity[0] == doctest::Approx(0.2));
  CHECK((s.rotation[0] - Eigen::Vector4f(1, 0, 0, 0)).norm() < 1e-6);
  // The colour 0.5 + C0 f_dc gives the stored R, G, B back.
  for (int ch = 0; ch < 3; ++ch) CHECK(0.5 + kShC0 * s.sh[ch] == doctest::Approx(tail[ch] / 255.0));
}

TEST_CASE("bad Gaussian files are refused in one line naming the property or the Gaussian") {
  const std::string dir = test::temp_folder("gaussians");
  std::string no_rot = ascii_ply(0);
  no_rot.replace(no_rot.find("property float rot_3\n"), 21, "");
  const struct {
    std::string name, text, message;
  } cases[] = {
      {"norot.ply", no_rot, "norot.ply: the vertex element has no property 'rot_3' of a 3DGS file"},
      {"rest.ply", ascii_ply(0, "property float f_rest_0\n"),
       "rest.ply: 1 f_rest properties: 0, 9, 24 or 45 (degree 0 to 3) are the counts of 3DGS files"},
      {"scale.ply", ascii_ply(0, "", "0 0 0 0 0 0 1 1 1 0 1000 0 0 1 0 0 0"),
       "scale.ply:22: vertex 0: scale 0 is inf: a standard deviation must be positive and finite"},
      {"rot.ply", ascii_ply(0, "", "0 0 0 0 0 0 1 1 1 0 0 0 0 0 0 0 0"),
       "rot.ply:22: vertex 0: a zero or non-finite rotation quaternion"},
      {"short.splat", std::string(33, '\x01'),
       "short.splat: 33 bytes: a .splat file holds 32 bytes a Gaussian (x y z, scales, RGBA, rotation)"},
      {"empty.splat", "", "empty.splat: holds no Gaussians"},
      {"g.obj", "v 0 0 0\n", "g.obj: not a Gaussian splat file (valid: .ply of 3DGS, .splat)"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.name);
    const std::string path = write_text(dir + "/" + c.name, c.text);
    const std::string message = refusal(path);
    CHECK(message == dir + "/" + c.message);
    CHECK(message.find('\n') == std::string::npos);
  }
}

namespace {

// One Gaussian as a compressed PLY's writer starts from: log scales, a quaternion w x y z, the
// colour 0.5 + C0 f_dc, the opacity, f_rest channel-major.
struct Plain {
  Vec3 p, log_scale;
  Eigen::Vector4d q;
  Vec3 color;
  double opacity;
  std::vector<double> rest;
};

// SuperSplat's compressed PLY of `g`, written here from the layout's description (PlayCanvas's
// splat-transform, docs/gaussians.md): chunks of 256 with their bounds (12 floats, or 18 with the
// colour's), four uints a Gaussian, the sh element's bytes. Fractions rounded to nearest.
std::string compressed_ply(const std::vector<Plain>& g, bool color_bounds, int rest,
                           const std::string& edit_from = "", const std::string& edit_to = "") {
  const size_t chunks = (g.size() + 255) / 256;
  const char* names[] = {"min_x",       "min_y",       "min_z",       "max_x",       "max_y",
                         "max_z",       "min_scale_x", "min_scale_y", "min_scale_z", "max_scale_x",
                         "max_scale_y", "max_scale_z", "min_r",       "min_g",       "min_b",
                         "max_r",       "max_g",       "max_b"};
  const int bounds = color_bounds ? 18 : 12;
  std::string header = fmt::format("ply\nformat binary_little_endian 1.0\nelement chunk {}\n", chunks);
  for (int b = 0; b < bounds; ++b) header += fmt::format("property float {}\n", names[b]);
  header += fmt::format(
      "element vertex {}\nproperty uint packed_position\nproperty uint packed_rotation\n"
      "property uint packed_scale\nproperty uint packed_color\n",
      g.size());
  if (rest > 0) {
    header += fmt::format("element sh {}\n", g.size());
    for (int k = 0; k < rest; ++k) header += fmt::format("property uchar f_rest_{}\n", k);
  }
  header += "end_header\n";
  if (!edit_from.empty()) header.replace(header.find(edit_from), edit_from.size(), edit_to);
  std::string body;
  std::vector<std::array<float, 18>> box(chunks);
  for (size_t c = 0; c < chunks; ++c) {
    auto& b = box[c];
    for (int a = 0; a < 3; ++a) b[a] = b[6 + a] = b[12 + a] = 1e30f, b[3 + a] = b[9 + a] = b[15 + a] = -1e30f;
    for (size_t i = c * 256; i < std::min(g.size(), c * 256 + 256); ++i)
      for (int a = 0; a < 3; ++a) {
        const float v[3] = {static_cast<float>(g[i].p[a]), static_cast<float>(g[i].log_scale[a]),
                            static_cast<float>(g[i].color[a])};
        for (int k = 0; k < 3; ++k)
          b[6 * k + a] = std::min(b[6 * k + a], v[k]), b[6 * k + 3 + a] = std::max(b[6 * k + 3 + a], v[k]);
      }
    for (int k = 0; k < bounds; ++k) append_little_endian(body, b[k]);
  }
  auto quantize = [](double v, float lo, float hi, int bits) {
    const double t = hi > lo ? (v - lo) / (hi - lo) : 0;
    return static_cast<uint32_t>(std::lround(std::clamp(t, 0.0, 1.0) * ((1 << bits) - 1)));
  };
  auto pack111011 = [&](const Vec3& v, const float* lo, const float* hi) {
    return quantize(v[0], lo[0], hi[0], 11) << 21 | quantize(v[1], lo[1], hi[1], 10) << 11 |
           quantize(v[2], lo[2], hi[2], 11);
  };
  for (size_t i = 0; i < g.size(); ++i) {
    const auto& b = box[i / 256];
    Eigen::Vector4d q = g[i].q.normalized();
    int largest = 0;
    for (int k = 1; k < 4; ++k)
      if (std::abs(q[k]) > std::abs(q[largest])) largest = k;
    if (q[largest] < 0) q = -q;
    uint32_t rot = static_cast<uint32_t>(largest) << 30;
    for (int k = 0, s = 0; k < 4; ++k)
      if (k != largest) rot |= quantize(q[k] / std::sqrt(2.0) + 0.5, 0, 1, 10) << (20 - 10 * s++);
    uint32_t color = quantize(g[i].opacity, 0, 1, 8);
    for (int a = 0; a < 3; ++a)
      color |=
          (color_bounds ? quantize(g[i].color[a], b[12 + a], b[15 + a], 8) : quantize(g[i].color[a], 0, 1, 8))
          << (24 - 8 * a);
    append_little_endian(body, pack111011(g[i].p, &b[0], &b[3]));
    append_little_endian(body, rot);
    append_little_endian(body, pack111011(g[i].log_scale, &b[6], &b[9]));
    append_little_endian(body, color);
  }
  for (size_t i = 0; i < g.size() && rest > 0; ++i)
    for (int k = 0; k < rest; ++k) body += static_cast<char>(quantize((g[i].rest[k] + 4) / 8, 0, 1, 8));
  return header + body;
}

std::vector<Plain> plain_gaussians(size_t n, int rest) {
  std::vector<Plain> g;
  for (size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    Plain p{Vec3(std::sin(t), std::cos(0.7 * t) * 2, 0.01 * t),
            Vec3(-3 + std::sin(t), -4 + 0.5 * std::cos(t), -2.5),
            Eigen::Vector4d(std::cos(t), 0.3 * std::sin(2 * t), -0.5, 0.2 * std::cos(3 * t)),
            Vec3(0.2 + 0.3 * std::abs(std::sin(t)), 0.5, 0.9 - 0.4 * std::abs(std::cos(t))),
            0.05 + 0.9 * std::abs(std::sin(0.3 * t)),
            {}};
    for (int k = 0; k < rest; ++k) p.rest.push_back(std::sin(t + k) * 3);
    g.push_back(p);
  }
  return g;
}

}  // namespace

TEST_CASE(
    "SuperSplat's compressed PLY decodes to its Gaussians within its quantization, both chunk layouts") {
  const std::string dir = test::temp_folder("compressed-ply");
  for (const bool color_bounds : {true, false}) {
    const int rest = color_bounds ? 9 : 0;
    const std::vector<Plain> g = plain_gaussians(300, rest);  // two chunks, the last partial
    const std::string path = write_text(dir + "/c.compressed.ply", compressed_ply(g, color_bounds, rest));
    GaussianReport report;
    const GaussianCloud c = read_gaussians(path, &report);
    CAPTURE(color_bounds);
    REQUIRE(c.size() == 300);
    CHECK(report.format == "ply binary_little_endian compressed");
    CHECK(c.sh_degree == (color_bounds ? 1 : 0));
    double position = 0, scale = 0, angle = 0, opacity = 0, color = 0, coefficient = 0;
    for (size_t i = 0; i < g.size(); ++i) {
      position = std::max(position, (c.position[i].cast<double>() - g[i].p).cwiseAbs().maxCoeff());
      for (int a = 0; a < 3; ++a)
        scale = std::max(scale, std::abs(std::log(double(c.scale[i][a])) - g[i].log_scale[a]));
      const Eigen::Vector4d q = g[i].q.normalized();
      angle = std::max(angle, 1 - std::abs(q.dot(c.rotation[i].cast<double>())));
      opacity = std::max(opacity, std::abs(c.opacity[i] - g[i].opacity));
      const int k_count = c.coefficients();
      for (int ch = 0; ch < 3; ++ch) {
        color = std::max(color, std::abs(kShC0 * c.sh[i * k_count * 3 + ch] + 0.5 - g[i].color[ch]));
        for (int k = 1; k < k_count; ++k)
          coefficient = std::max(coefficient, std::abs(c.sh[(i * k_count + k) * 3 + ch] -
                                                       g[i].rest[ch * (k_count - 1) + k - 1]));
      }
    }
    // Half a step of each field's quantization, with float rounding to spare: positions span up
    // to 4 units in 1023 steps (y), log scales 1 in 1023, colours 0.4 in 255 (1 without bounds),
    // rotations sqrt 2 in 1023, opacity 1 in 255, coefficients 8 in 255.
    CHECK(position <= 4.0 / 1023 / 2 + 1e-6);
    CHECK(scale <= 1.0 / 1023 / 2 + 1e-5);
    CHECK(angle <= 1e-5);
    CHECK(opacity <= 1.0 / 255 / 2 + 1e-6);
    CHECK(color <= (color_bounds ? 0.4 : 1.0) / 255 / 2 + 1e-6);
    if (rest > 0) {
      CHECK(coefficient <= 8.0 / 255 / 2 + 1e-6);
      CHECK(coefficient > 1e-4);  // quantized, not passed through
    }
    CHECK(position > 1e-5);
    // A model file: `splat render c.compressed.ply` takes it for a capture, not a surfel cloud.
    const nlohmann::json scene = model_scene_json(path, false);
    CHECK(scene["objects"][0].contains("gaussians"));
  }
}

TEST_CASE("a compressed PLY that breaks its layout is refused naming what is missing") {
  const std::string dir = test::temp_folder("compressed-ply-bad");
  const std::vector<Plain> g = plain_gaussians(300, 9);
  const struct {
    std::string name, from, to, message;
  } cases[] = {
      {"chunks.ply", "element chunk 2", "element chunk 1",
       "chunks.ply: 1 chunks for 300 Gaussians: a compressed PLY has one chunk for each 256"},
      {"scale.ply", "property uint packed_scale\n", "",
       "scale.ply: the vertex element has no property 'packed_scale' of a compressed PLY"},
      {"bound.ply", "property float max_scale_z\n", "",
       "bound.ply: the chunk element has no property 'max_scale_z' of a compressed PLY"},
      {"type.ply", "property uint packed_color", "property float packed_color",
       "type.ply: the vertex element's property 'packed_color' is not uint, as a compressed PLY's is"},
      {"rest.ply", "property uchar f_rest_8\n", "",
       "rest.ply: its sh element has 8 f_rest properties: 9, 24 or 45 (degree 1 to 3)"},
      {"nochunk.ply", "element chunk 2", "element box 2",
       "nochunk.ply: a compressed PLY (its vertices have packed_position) without a 'chunk' element"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.name);
    const std::string path = write_text(dir + "/" + c.name, compressed_ply(g, true, 9, c.from, c.to));
    const std::string message = refusal(path);
    CHECK(message == dir + "/" + c.message);
  }
}

TEST_SUITE_END();

}  // namespace splat
