// Gaussian splat files (mesh/gaussian_cloud.hpp): the 3DGS PLY's conventions (channel-major
// f_rest, opacity logits, log scales, w-first quaternions), the .splat layout, and one-line
// refusals naming the property or the Gaussian.

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "helpers.hpp"
#include "mesh/gaussian_cloud.hpp"
#include "mesh/ply_file.hpp"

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

TEST_SUITE_END();

}  // namespace splat
