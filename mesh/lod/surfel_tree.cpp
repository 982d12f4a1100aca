#include "mesh/lod/surfel_tree.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace splat {

namespace {

// The axis (0..5: +x, -x, +y, -y, +z, -z) a normal leans to most.
int lean(const Vec3& n) {
  int a = 0;
  for (int k = 1; k < 3; ++k)
    if (std::abs(n[k]) > std::abs(n[a])) a = k;
  return 2 * a + (n[a] < 0);
}

// A cell (x, y, z, offset to unsigned so that the order of the integers is kept) and a lean.
using Key = std::array<uint64_t, 4>;

// The cells' Morton (Z-curve) order, without interleaving bits: the axis whose coordinates differ
// in the highest bit decides (Chan's comparison). Neighbouring cells come near one another, so
// the walk's runs of nodes are compact patches (sorted by x, then y, then z, a run is a thin
// column). Within a cell, by lean.
bool morton_less(const Key& a, const Key& b) {
  int axis = 0;
  uint64_t highest = 0;
  for (int k = 0; k < 3; ++k) {
    const uint64_t x = a[k] ^ b[k];
    if (highest < x && highest < (highest ^ x)) highest = x, axis = k;
  }
  return highest == 0 ? a[3] < b[3] : a[axis] < b[axis];
}

// Level `fine` grouped by cells of `cell`: the groups' members contiguous in `order`, each group
// merged into one node of `coarse`; ranges[i] are group i's members as positions in `order`.
void merge_level(const PointCloud& fine, double cell, double kappa, std::vector<uint32_t>& order,
                 PointCloud& coarse, std::vector<std::pair<uint32_t, uint32_t>>& ranges) {
  std::vector<Key> key(fine.size());
  for (size_t i = 0; i < fine.size(); ++i) {
    const Vec3 c = (fine.position[i] / cell).array().floor();
    // Clamped into int64's range first: a file's radii may be tiny beside its coordinates.
    auto coordinate = [](double v) {
      return static_cast<uint64_t>(static_cast<int64_t>(std::clamp(v, -4.0e18, 4.0e18))) ^
             (uint64_t(1) << 63);
    };
    key[i] = {coordinate(c.x()), coordinate(c.y()), coordinate(c.z()),
              static_cast<uint64_t>(lean(fine.normal[i]))};
  }
  order.resize(fine.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return morton_less(key[a], key[b]); });
  coarse = PointCloud{};
  ranges.clear();
  for (size_t s = 0; s < order.size();) {
    size_t e = s;
    double area = 0;
    Vec3 p = Vec3::Zero(), n = Vec3::Zero();
    Vec3f color = Vec3f::Zero();
    for (; e < order.size() && key[order[e]] == key[order[s]]; ++e) {
      const uint32_t i = order[e];
      const double a = fine.area[i];
      area += a, p += a * fine.position[i], n += a * fine.normal[i];
      color += static_cast<float>(a) * fine.color[i];
    }
    coarse.position.push_back(p / area);
    coarse.normal.push_back(n.norm() > 0 ? Vec3(n.normalized()) : fine.normal[order[s]]);
    coarse.color.push_back(color / static_cast<float>(area));
    coarse.area.push_back(area);
    coarse.radius.push_back(std::sqrt(kappa * area));
    ranges.emplace_back(static_cast<uint32_t>(s), static_cast<uint32_t>(e));
    s = e;
  }
}

// The cloud reordered by `order`.
PointCloud permuted(const PointCloud& c, const std::vector<uint32_t>& order) {
  PointCloud out;
  for (uint32_t i : order) {
    out.position.push_back(c.position[i]), out.normal.push_back(c.normal[i]);
    out.color.push_back(c.color[i]), out.radius.push_back(c.radius[i]), out.area.push_back(c.area[i]);
  }
  return out;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

SurfelTree build_surfel_tree(const PointCloud& cloud, int max_levels) {
  SurfelTree tree;
  tree.leaf_order.resize(cloud.size());
  std::iota(tree.leaf_order.begin(), tree.leaf_order.end(), 0u);
  if (cloud.size() < 16) return tree;
  std::vector<double> ratio(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) ratio[i] = cloud.radius[i] * cloud.radius[i] / cloud.area[i];
  const double kappa = median(ratio), base = median(cloud.radius);
  // Levels are made bottom up; each merge reorders the level below so its groups are contiguous.
  PointCloud current = cloud;
  std::vector<uint32_t> current_ids = tree.leaf_order;  // the leaves, or the level's nodes, in order
  std::vector<PointCloud> levels;
  std::vector<std::vector<std::pair<uint32_t, uint32_t>>> ranges;
  std::vector<std::vector<uint32_t>> orders;
  double cell = base;
  for (int l = 0; l < max_levels; ++l, cell *= 2) {
    PointCloud coarse;
    std::vector<uint32_t> order;
    std::vector<std::pair<uint32_t, uint32_t>> r;
    merge_level(current, cell, kappa, order, coarse, r);
    // Radii below the spacing (a file's own, one texel's say) leave about a point per cell of
    // the first level: its cells widen by octaves until they group some, so that they stay
    // whole multiples of the radius (a lattice's cells then align with its rows, which a width
    // taken from the area, 1.007 spacings on a square lattice, does not: it beats with them).
    while (l == 0 && coarse.size() * 3 > current.size() * 2 && cell < 16 * base) {
      cell *= 2;
      merge_level(current, cell, kappa, order, coarse, r);
    }
    if (coarse.size() * 3 > current.size() * 2 || coarse.size() < 16) break;
    orders.push_back(order);
    ranges.push_back(r);
    current = permuted(current, order);  // this level, its groups contiguous
    if (l == 0) {
      std::vector<uint32_t> leaves(order.size());
      for (size_t k = 0; k < order.size(); ++k) leaves[k] = tree.leaf_order[order[k]];
      tree.leaf_order = leaves;
    } else {
      // The finer stored level follows its new order, and its own children's ranges with it.
      PointCloud& finer = levels.back();
      finer = permuted(finer, order);
      std::vector<std::pair<uint32_t, uint32_t>> moved(order.size());
      for (size_t k = 0; k < order.size(); ++k) moved[k] = ranges[l - 1][order[k]];
      ranges[l - 1] = moved;
    }
    levels.push_back(coarse);
    current = coarse;
  }
  tree.levels = std::move(levels);
  tree.children = std::move(ranges);
  return tree;
}

}  // namespace splat
