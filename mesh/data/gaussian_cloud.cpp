#include "mesh/data/gaussian_cloud.hpp"

#include "core/image/color.hpp"

namespace splat {

GaussianCloud gaussians_from_surfels(const PointCloud& s) {
  GaussianCloud g;
  g.sh_degree = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const auto [e1, e2] = surfel_frame(s.normal[i]);
    Mat3 frame;
    frame << e1, e2, s.normal[i].normalized();
    const Eigen::Quaterniond q(frame);
    const double sigma = s.radius[i] / 3;
    g.position.push_back(s.position[i].cast<float>());
    g.scale.push_back(Vec3f(sigma, sigma, sigma / 100));
    g.rotation.push_back(Eigen::Vector4f(q.w(), q.x(), q.y(), q.z()));
    g.opacity.push_back(0.99f);
    for (int c = 0; c < 3; ++c)
      g.sh.push_back(static_cast<float>((linear_to_srgb(s.color[i][c]) - 0.5) / kShC0));
  }
  return g;
}

}  // namespace splat
