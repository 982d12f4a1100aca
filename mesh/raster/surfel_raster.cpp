#include "mesh/raster/surfel_raster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

namespace splat {

SurfelRaster empty_surfel_raster(const Camera& camera, const PixelWindow& window) {
  SurfelRaster r;
  r.frame = camera.window_or_whole(window);
  r.width = r.frame.width(), r.height = r.frame.height();
  const size_t n = static_cast<size_t>(r.width) * r.height;
  r.depth.assign(n, std::numeric_limits<float>::infinity());
  r.object.assign(n, -1);
  r.surfel.assign(n, -1);
  return r;
}

void rasterize_surfels(const Camera& camera, const PointCloud& cloud, int32_t object, SurfelRaster& raster,
                       int threads) {
  const PixelWindow win = raster.frame;
  const Mat3 k = camera.k(), k_inv = k.inverse();
  const double near = camera.spec().near;
  // Each disc's screen box, in camera space, computed once (in parallel), then the rows: each row
  // of the raster is written by one task, so no two tasks touch one pixel.
  struct Disc {
    Vec3 c, n;  // camera space
    double r;
    int x0, y0, x1, y1;
  };
  std::vector<Disc> discs(cloud.size());
  std::vector<char> keep(cloud.size(), 0);
  tbb::parallel_for(size_t(0), cloud.size(), [&](size_t i) {
    const Vec3 c = camera.to_camera(cloud.position[i]);
    const Vec3 n = camera.to_camera(cloud.position[i] + cloud.normal[i]) - c;
    if (!(n.dot(-c) > 0)) return;  // facing away from the eye (the camera's origin)
    const double r = cloud.radius[i];
    const auto [e1, e2] = surfel_frame(n);
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const double a : {-r, r})
      for (const double b : {-r, r}) {
        const Vec3 q = c + a * e1 + b * e2;
        if (!(-q.z() >= near)) return;  // reaches behind the near plane
        const Vec3 s = k * q;
        x0 = std::min(x0, s.x() / s.z()), x1 = std::max(x1, s.x() / s.z());
        y0 = std::min(y0, s.y() / s.z()), y1 = std::max(y1, s.y() / s.z());
      }
    Disc& d = discs[i];
    d = {c,
         n.normalized(),
         r,
         std::max(win.x0, static_cast<int>(std::floor(x0 - 0.5))),
         std::max(win.y0, static_cast<int>(std::floor(y0 - 0.5))),
         std::min(win.x1 - 1, static_cast<int>(std::ceil(x1))),
         std::min(win.y1 - 1, static_cast<int>(std::ceil(y1)))};
    keep[i] = d.x0 <= d.x1 && d.y0 <= d.y1;
  });
  // Rows in parallel: each disc's rows are visited by the tasks holding them, discs in order.
  std::vector<std::vector<uint32_t>> by_row(win.height());  // by row - win.y0
  for (size_t i = 0; i < cloud.size(); ++i)
    if (keep[i])
      for (int y = discs[i].y0; y <= discs[i].y1; ++y) by_row[y - win.y0].push_back(static_cast<uint32_t>(i));
  auto rows = [&] {
    tbb::parallel_for(win.y0, win.y1, [&](int y) {
      for (uint32_t i : by_row[y - win.y0]) {
        const Disc& d = discs[i];
        for (int x = d.x0; x <= d.x1; ++x) {
          const Vec3 ray = k_inv * Vec3(x + 0.5, y + 0.5, 1);  // from the eye, camera space
          const double denom = d.n.dot(ray);
          if (!(std::abs(denom) > 1e-300)) continue;
          const double t = d.n.dot(d.c) / denom;
          const Vec3 q = t * ray;
          if (!(-q.z() >= near) || (q - d.c).squaredNorm() > d.r * d.r) continue;
          const size_t p = raster.index(x, y);
          const float depth = static_cast<float>(-q.z());
          if (depth < raster.depth[p])
            raster.depth[p] = depth, raster.object[p] = object, raster.surfel[p] = static_cast<int32_t>(i);
        }
      }
    });
  };
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute(rows);
  } else {
    rows();
  }
}

SurfelRaster rasterize_clouds(const Camera& camera, const std::vector<const PointCloud*>& clouds, int threads,
                              const PixelWindow& window) {
  SurfelRaster r;
  for (size_t o = 0; o < clouds.size(); ++o) {
    if (!clouds[o]) continue;
    if (r.depth.empty()) r = empty_surfel_raster(camera, window);
    rasterize_surfels(camera, *clouds[o], static_cast<int32_t>(o), r, threads);
  }
  return r;
}

}  // namespace splat
