// The Gaussians' projection in SIMD lanes (splat/gaussians/project_gaussians.hpp) against a
// Gaussian-at-a-time oracle written here from 3DGS's formulas with Eigen, and its two builds
// against each other.

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <random>

#include <Eigen/Eigenvalues>

#include "helpers.hpp"
#include "mesh/camera/camera.hpp"
#include "splat/gaussians/project_gaussians.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

// 3DGS's real spherical harmonics of degree 0 to 3 at unit direction d (its sh_utils.py).
Vec3f oracle_color(const float* sh, int degree, const Vec3& d) {
  const double x = d.x(), y = d.y(), z = d.z(), xx = x * x, yy = y * y, zz = z * z;
  const double basis[16] = {0.28209479177387814,
                            -0.4886025119029199 * y,
                            0.4886025119029199 * z,
                            -0.4886025119029199 * x,
                            1.0925484305920792 * x * y,
                            -1.0925484305920792 * y * z,
                            0.31539156525252005 * (2 * zz - xx - yy),
                            -1.0925484305920792 * x * z,
                            0.5462742152960396 * (xx - yy),
                            -0.5900435899266435 * y * (3 * xx - yy),
                            2.890611442640554 * x * y * z,
                            -0.4570457994644658 * y * (4 * zz - xx - yy),
                            0.3731763325901154 * z * (2 * zz - 3 * xx - 3 * yy),
                            -0.4570457994644658 * x * (4 * zz - xx - yy),
                            1.445305721320277 * z * (xx - yy),
                            -0.5900435899266435 * x * (xx - 3 * yy)};
  const int k = (degree + 1) * (degree + 1);
  Vec3f c;
  for (int ch = 0; ch < 3; ++ch) {
    double v = 0;
    for (int j = 0; j < k; ++j) v += basis[j] * sh[j * 3 + ch];
    c[ch] = static_cast<float>(std::max(v + 0.5, 0.0));
  }
  return c;
}

// One Gaussian as 3DGS projects it (its forward.cu computeCov3D, computeCov2D), or false
// where it is culled: behind the near plane, a filtered footprint of no area, off the image.
bool oracle(const GaussianCloud& g, size_t i, const ProjectionFrame& f, const Camera& cam, Projected& q) {
  const Vec3 mean = f.object_rotation * (g.position[i].cast<double>() * f.object_scale) + f.translate;
  const Vec3 t = cam.to_camera(mean);
  const double d = -t.z();
  if (!(d > f.near)) return false;
  const Eigen::Quaterniond rq(g.rotation[i][0], g.rotation[i][1], g.rotation[i][2], g.rotation[i][3]);
  const Mat3 r = f.object_rotation * rq.toRotationMatrix();
  Vec3 s2 = (g.scale[i].cast<double>() * std::abs(f.object_scale)).cwiseAbs2();
  double opacity = g.opacity[i];
  if (f.filter.filter_3d && !g.filter_3d.empty()) {
    const double h = g.filter_3d[i] * std::abs(f.object_scale);
    const Vec3 grown = s2.array() + h * h;
    opacity *= std::sqrt(s2.prod() / grown.prod());
    s2 = grown;
  }
  const Mat3 cov3 = r * s2.asDiagonal() * r.transpose();
  const double lim_x = 1.3 * 0.5 * f.width / f.fx, lim_y = 1.3 * 0.5 * f.height / f.fy;
  const double tx = std::clamp(t.x() / d, -lim_x, lim_x) * d, ty = std::clamp(t.y() / d, -lim_y, lim_y) * d;
  Eigen::Matrix<double, 2, 3> j;
  j << f.fx / d, 0, f.fx * tx / (d * d), 0, -f.fy / d, -f.fy * ty / (d * d);
  const Eigen::Matrix<double, 2, 3> jw = j * cam.rotation();
  q.mean = Vec2(f.cx + f.fx * t.x() / d, f.cy - f.fy * t.y() / d);
  q.depth = d;
  q.cov = jw * cov3 * jw.transpose();
  q.opacity = opacity;
  const double v = f.filter.kind == GaussianFilterKind::none ? 0 : f.filter.variance;
  const Mat2 filtered = q.cov + v * Mat2::Identity();
  if (!(filtered.determinant() > 0)) return false;
  q.conic = filtered.inverse();
  if (f.filter.compensate)
    q.opacity *= std::sqrt(std::max(0.0, q.cov.determinant()) / filtered.determinant());
  const double reach = radius_of(filtered);
  q.x0 = static_cast<int>(std::ceil(q.mean.x() - reach - 0.5));
  q.x1 = static_cast<int>(std::floor(q.mean.x() + reach - 0.5)) + 1;
  q.y0 = static_cast<int>(std::ceil(q.mean.y() - reach - 0.5));
  q.y1 = static_cast<int>(std::floor(q.mean.y() + reach - 0.5)) + 1;
  if (q.x1 <= 0 || q.y1 <= 0 || q.x0 >= f.width || q.y0 >= f.height) return false;
  const Vec3 dir = (f.object_scale < 0 ? -1.0 : 1.0) * f.object_rotation.transpose() *
                   (mean - cam.spec().eye).normalized();
  q.color = oracle_color(&g.sh[i * g.coefficients() * 3], g.sh_degree, dir);
  return true;
}

// Gaussians about the origin, some behind the camera and off the image, degree `degree`.
GaussianCloud cloud(size_t n, int degree, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0, 1);
  std::uniform_real_distribution<float> unit(0, 1);
  GaussianCloud g;
  g.sh_degree = degree;
  for (size_t i = 0; i < n; ++i) {
    g.position.emplace_back(3 * normal(rng), 3 * normal(rng), 3 * normal(rng));
    g.scale.emplace_back(0.3f * std::exp(normal(rng)), 0.1f * std::exp(normal(rng)),
                         0.02f * std::exp(normal(rng)));
    Eigen::Vector4f q(normal(rng), normal(rng), normal(rng), normal(rng));
    g.rotation.push_back(q.normalized());
    g.opacity.push_back(unit(rng));
    g.filter_3d.push_back(0.05f * unit(rng));
    for (int k = 0; k < g.coefficients() * 3; ++k) g.sh.push_back(0.4f * normal(rng));
  }
  return g;
}

}  // namespace

TEST_CASE("the Gaussians' projection in lanes is 3DGS's, and its builds give the same bytes") {
  CameraSpec spec;
  spec.eye = Vec3(0.5, 1.0, 9.0), spec.target = Vec3(0, 0, 0), spec.width = 320, spec.height = 200;
  spec.fx = 300, spec.fy = 280, spec.cx = 150, spec.cy = 104, spec.near = 0.2;
  const Camera cam(spec, "test");
  int kept = 0, checked = 0;
  for (const int degree : {0, 1, 3})
    for (const char* filter : {"dilate", "mip", "compensated", "none"}) {
      const GaussianCloud g = cloud(1001, degree, 11 + degree);  // 1001: a batch short of its lanes
      ProjectionFrame f;
      f.object_rotation = Eigen::AngleAxisd(0.4, Vec3(0.2, 1, 0.3).normalized()).toRotationMatrix();
      f.object_scale = degree == 1 ? -1.3 : 0.8, f.translate = Vec3(0.3, -0.2, 0.5);
      f.camera_rotation = cam.rotation(), f.eye = spec.eye;
      f.fx = cam.focal_x(), f.fy = cam.focal(), f.cx = cam.cx(), f.cy = cam.cy();
      f.near = spec.near, f.width = spec.width, f.height = spec.height;
      f.filter = parse_gaussian_filter(filter, "test");
      std::vector<Projected> a(g.size()), b(g.size());
      std::vector<uint8_t> ka(g.size()), kb(g.size());
      project_gaussians_builds.portable()(g, f, 0, g.size(), a.data(), nullptr, ka.data());
      test::fast_build(project_gaussians_builds)(g, f, 0, g.size(), b.data(), nullptr, kb.data());
      for (size_t i = 0; i < g.size(); ++i) {
        INFO(fmt::format("degree {}, {}, Gaussian {}", degree, filter, i));
        REQUIRE(ka[i] == kb[i]);
        if (!ka[i]) continue;
        REQUIRE(std::memcmp(&a[i], &b[i], sizeof(Projected)) == 0);
        Projected o;
        const bool in = oracle(g, i, f, cam, o);
        // A Gaussian on the edge of a cull (its reach's rounding) may fall either way: none here.
        REQUIRE(in);
        ++kept;
        const double scale = o.cov.norm();
        CHECK((a[i].mean - o.mean).norm() < 1e-9);
        CHECK(std::abs(a[i].depth - o.depth) < 1e-12);
        CHECK((a[i].cov - o.cov).norm() < 1e-11 * scale);
        CHECK((a[i].conic - o.conic).norm() < 1e-10 * o.conic.norm());
        // compensated: sqrt(det S' / det (S' + v I)), where det S' of a thin Gaussian cancels
        CHECK(std::abs(a[i].opacity - o.opacity) < 1e-10);
        CHECK((a[i].color - o.color).norm() < 1e-6f);
        CHECK((a[i].x0 == o.x0 && a[i].x1 == o.x1 && a[i].y0 == o.y0 && a[i].y1 == o.y1));
      }
      for (size_t i = 0; i < g.size(); ++i) {
        Projected o;
        checked += !ka[i] && !oracle(g, i, f, cam, o);
      }
    }
  MESSAGE(fmt::format("{} Gaussians kept and matched, {} culled by both", kept, checked));
  CHECK(kept > 4000);
  CHECK(checked > 2000);
}
