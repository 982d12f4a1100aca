#include "mesh/surfel_tree.hpp"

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

// Level `fine` grouped by cells of `cell`: the groups' members contiguous in `order`, each group
// merged into one node of `coarse`; ranges[i] are group i's members as positions in `order`.
void merge_level(const PointCloud& fine, double cell, double kappa, std::vector<uint32_t>& order,
                 PointCloud& coarse, std::vector<std::pair<uint32_t, uint32_t>>& ranges) {
  using Key = std::array<int64_t, 4>;
  std::vector<Key> key(fine.size());
  for (size_t i = 0; i < fine.size(); ++i) {
    const Vec3 c = (fine.position[i] / cell).array().floor();
    key[i] = {static_cast<int64_t>(c.x()), static_cast<int64_t>(c.y()), static_cast<int64_t>(c.z()),
              lean(fine.normal[i])};
  }
  order.resize(fine.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return key[a] < key[b]; });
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
  for (int l = 0; l < max_levels; ++l) {
    PointCloud coarse;
    std::vector<uint32_t> order;
    std::vector<std::pair<uint32_t, uint32_t>> r;
    merge_level(current, base * std::ldexp(1.0, l), kappa, order, coarse, r);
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
