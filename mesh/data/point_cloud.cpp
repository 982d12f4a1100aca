#include "mesh/data/point_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

#include <tbb/parallel_for.h>
#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>

#include "mesh/data/triangle_mesh.hpp"

namespace splat {

namespace {

struct CloudAdaptor {
  const std::vector<Vec3>& p;
  size_t kdtree_get_point_count() const { return p.size(); }
  double kdtree_get_pt(size_t i, size_t d) const { return p[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                                   CloudAdaptor, 3, uint32_t>;

// For each point its k nearest others (itself excluded), nearest first, ties by index: the same
// lists for any thread count. One search serves every estimate: a point's first k' <= k are its
// k' nearest.
struct Neighbours {
  size_t k = 0;
  std::vector<uint32_t> index;   ///< point i's j-th nearest at i * k + j
  std::vector<double> distance;  ///< and its distance
  std::vector<uint32_t> count;   ///< how many point i has (k, or fewer in a small cloud)
  // Point i's first min(k', count) neighbours, as [first, first + n).
  size_t n(size_t i, size_t k_wanted) const { return std::min<size_t>(count[i], k_wanted); }
};

Neighbours nearest_neighbours(const std::vector<Vec3>& p, int k) {
  const CloudAdaptor adaptor{p};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  Neighbours nb;
  nb.k = static_cast<size_t>(std::max(k, 0));
  const size_t n = p.size(), want = std::min<size_t>(nb.k + 1, n);
  nb.index.resize(n * nb.k);
  nb.distance.resize(n * nb.k);
  nb.count.resize(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& range) {
    std::vector<uint32_t> index(want);
    std::vector<double> d2(want);
    std::vector<std::pair<double, uint32_t>> sorted;
    for (size_t i = range.begin(); i != range.end(); ++i) {
      const size_t found = tree.knnSearch(p[i].data(), want, index.data(), d2.data());
      sorted.clear();
      for (size_t j = 0; j < found; ++j)
        if (index[j] != i) sorted.emplace_back(d2[j], index[j]);
      std::sort(sorted.begin(), sorted.end());
      nb.count[i] = static_cast<uint32_t>(std::min(sorted.size(), nb.k));
      for (size_t j = 0; j < nb.count[i]; ++j) {
        nb.index[i * nb.k + j] = sorted[j].second;
        nb.distance[i * nb.k + j] = std::sqrt(sorted[j].first);
      }
    }
  });
  return nb;
}

// Unit normals from each point's first k neighbours, oriented (see the header).
std::vector<Vec3> normals_from(const std::vector<Vec3>& p, const Neighbours& nb, size_t k) {
  const size_t n = p.size();
  std::vector<Vec3> normal(n);
  // The neighbourhood's plane: its covariance's least eigenvector.
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    const uint32_t* nbr = nb.index.data() + i * nb.k;
    const size_t m = nb.n(i, k);
    Vec3 mean = p[i];
    for (size_t j = 0; j < m; ++j) mean += p[nbr[j]];
    mean /= static_cast<double>(m + 1);
    Mat3 c = (p[i] - mean) * (p[i] - mean).transpose();
    for (size_t j = 0; j < m; ++j) c += (p[nbr[j]] - mean) * (p[nbr[j]] - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(c);
    normal[i] = eig.eigenvectors().col(0).normalized();
  });
  // One orientation for all (Hoppe et al. 1992): from the point of largest x, whose normal is
  // turned to +x (outwards), along the neighbour graph's tree of most parallel normals (Prim's,
  // the edge cost 1 - |n_i . n_j|, ties by the points' indices), each normal turned to agree with
  // its parent's. Each point keeps its cheapest edge to the tree so far, and the queue holds a
  // point again only when that edge improves: a twelfth of the pushes of queueing every edge,
  // the same tree.
  std::vector<char> done(n, 0);
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  std::vector<uint32_t> parent(n, 0);
  size_t seed = 0;
  for (size_t i = 1; i < n; ++i)
    if (p[i].x() > p[seed].x()) seed = i;
  using Entry = std::pair<double, uint32_t>;  // cost, point
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (size_t start = seed, components = 0; components < n; ++components) {
    if (normal[start].x() < 0) normal[start] = -normal[start];
    done[start] = 1;
    auto push = [&](uint32_t i) {
      const uint32_t* nbr = nb.index.data() + i * nb.k;
      for (size_t j = 0; j < nb.n(i, k); ++j) {
        const uint32_t to = nbr[j];
        if (done[to]) continue;
        const double cost = 1 - std::abs(normal[i].dot(normal[to]));
        if (cost < best[to] || (cost == best[to] && i < parent[to])) {
          if (cost < best[to]) queue.emplace(cost, to);
          best[to] = cost, parent[to] = i;
        }
      }
    };
    push(static_cast<uint32_t>(start));
    while (!queue.empty()) {
      const auto [cost, j] = queue.top();
      queue.pop();
      if (done[j] || cost != best[j]) continue;  // a stale entry: j has a cheaper one
      done[j] = 1;
      if (normal[j].dot(normal[parent[j]]) < 0) normal[j] = -normal[j];
      push(j);
    }
    // A part of the cloud the graph does not reach starts again from its own outermost point.
    start = n;
    for (size_t i = 0; i < n; ++i)
      if (!done[i] && (start == n || p[i].x() > p[start].x())) start = i;
    if (start == n) break;
  }
  return normal;
}

// The distance to each point's k-th nearest (0 without neighbours).
std::vector<double> radii_from(const Neighbours& nb, size_t k) {
  std::vector<double> r(nb.count.size());
  for (size_t i = 0; i < r.size(); ++i) {
    const size_t m = nb.n(i, k);
    r[i] = m == 0 ? 0 : nb.distance[i * nb.k + m - 1];
  }
  return r;
}

// pi d_k^2 / (k - 1/2) (see estimate_areas).
std::vector<double> areas_from(const Neighbours& nb, size_t k) {
  std::vector<double> a(nb.count.size());
  for (size_t i = 0; i < a.size(); ++i) {
    const size_t m = nb.n(i, k);
    const double dk = m == 0 ? 0 : nb.distance[i * nb.k + m - 1];
    a[i] = M_PI * dk * dk / (static_cast<double>(m) - 0.5);
  }
  return a;
}

}  // namespace

std::vector<Vec3> estimate_normals(const std::vector<Vec3>& p, int k) {
  return normals_from(p, nearest_neighbours(p, k), static_cast<size_t>(k));
}

std::vector<double> estimate_radii(const std::vector<Vec3>& p, int k) {
  return radii_from(nearest_neighbours(p, k), static_cast<size_t>(k));
}

std::vector<double> estimate_areas(const std::vector<Vec3>& p, int k) {
  return areas_from(nearest_neighbours(p, k), static_cast<size_t>(k));
}

CloudEstimates estimate_from_neighbours(const std::vector<Vec3>& position, bool normals, bool radii) {
  const Neighbours nb = nearest_neighbours(
      position, std::max({kAreaNeighbours, normals ? kNormalNeighbours : 0, radii ? kRadiusNeighbours : 0}));
  CloudEstimates e;
  if (normals) e.normal = normals_from(position, nb, kNormalNeighbours);
  if (radii) e.radius = radii_from(nb, kRadiusNeighbours);
  e.area = areas_from(nb, kAreaNeighbours);
  return e;
}

void transform(PointCloud& c, double scale, const Vec3& rotate_deg, const Vec3& translate) {
  const Mat3 r = rotation_from_degrees(rotate_deg);
  for (Vec3& p : c.position) p = r * (p * scale) + translate;
  for (Vec3& n : c.normal) n = (r * n).normalized() * (scale < 0 ? -1.0 : 1.0);
  for (double& x : c.radius) x *= std::abs(scale);
  for (double& x : c.area) x *= scale * scale;
}

}  // namespace splat
