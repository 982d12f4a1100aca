#include "splat/render/aov_images.hpp"

#include "core/base/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/image/image_io.hpp"

namespace splat {

std::vector<std::string> parse_aovs(const std::vector<std::string>& names, bool forward,
                                    const std::string& where) {
  std::vector<std::string> aovs;
  for (const std::string& a : names) {
    if (a.empty()) continue;
    const bool forward_only = a == "weight" || a == "leakage" || a == "count" || a == "guarded";
    if (forward_only && !forward)
      usage_error(where, "'{}' is an AOV of forward mapping (mapping forward)", a);
    if (!forward_only && a != "depth" && a != "normal" && a != "alpha")
      usage_error(
          where,
          "unknown AOV '{}' (valid: depth, normal, alpha; forward also weight, leakage, count, guarded)", a);
    aovs.push_back(a);
  }
  return aovs;
}

RenderPlanes planes_for_aovs(const std::vector<std::string>& aovs) {
  auto asks = [&](const char* name) { return std::find(aovs.begin(), aovs.end(), name) != aovs.end(); };
  return {asks("depth"), asks("normal"), asks("count")};
}

std::vector<std::string> aov_channel_names(const std::string& aov) {
  if (aov == "depth") return {"Z"};
  if (aov == "normal") return {"N.X", "N.Y", "N.Z"};
  if (aov == "alpha") return {};
  return {aov};
}

std::vector<NamedChannel> aov_channels(const SceneRender& r, const std::vector<std::string>& aovs) {
  std::vector<NamedChannel> out;
  for (const std::string& a : aovs) {
    const std::vector<std::string> names = aov_channel_names(a);
    if (a == "depth") out.push_back({names[0], r.depth});
    if (a == "weight") out.push_back({names[0], r.weight});
    if (a == "leakage") {
      std::vector<float> leak(r.weight.size());
      for (size_t i = 0; i < leak.size(); ++i) leak[i] = 1.0f - r.weight[i];
      out.push_back({names[0], std::move(leak)});
    }
    if (a == "count") out.push_back({names[0], std::vector<float>(r.count.begin(), r.count.end())});
    if (a == "guarded") out.push_back({names[0], std::vector<float>(r.guarded.begin(), r.guarded.end())});
    if (a == "normal")
      for (int c = 0; c < 3; ++c) {
        std::vector<float> v(r.normal.size());
        for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(r.normal[i][c]);
        out.push_back({names[c], std::move(v)});
      }
  }
  return out;
}

AovPlace aov_place(const std::string& channel) {
  if (channel == "R" || channel == "G" || channel == "B")
    return {"color", channel == "R" ? 0 : channel == "G" ? 1 : 2};
  if (channel == "A") return {"alpha"};
  for (const char* aov : {"depth", "normal", "weight", "leakage", "count", "guarded"}) {
    const std::vector<std::string> names = aov_channel_names(aov);
    for (size_t c = 0; c < names.size(); ++c)
      if (names[c] == channel) return {aov, names.size() > 1 ? static_cast<int>(c) : -1};
  }
  return {channel};
}

namespace {

// Diverging false color around `center`: blue below, white at it, red above (by `span`).
Rgba diverging(double v, double center, double span) {
  const double t = std::clamp((v - center) / span, -1.0, 1.0);
  const float a = static_cast<float>(1 - std::abs(t));
  return t < 0 ? Rgba{a, a, 1, 1} : Rgba{1, a, a, 1};
}

}  // namespace

// False color for a PNG beside the color image; linear values so the codes are the picture.
void write_false_color(const std::string& path, const SceneRender& r, const std::string& aov) {
  const int w = r.color.width(), h = r.color.height();
  Image img(w, h, Rgba{0, 0, 0, 1});
  std::string range;
  if (aov == "depth") {
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (float d : r.depth)
      if (std::isfinite(d)) lo = std::min(lo, d), hi = std::max(hi, d);
    for (size_t i = 0; i < img.pixel_count(); ++i)
      if (std::isfinite(r.depth[i])) {
        const float v =
            hi > lo ? 1.0f - 0.85f * (r.depth[i] - lo) / (hi - lo) : 1.0f;  // near white, far dark
        img.data()[i] = {v, v, v, 1};
      }
    range = fmt::format("{} {} (depth: white near, dark far)", lo, hi);
  } else if (aov == "normal") {
    for (size_t i = 0; i < img.pixel_count(); ++i) {
      const Vec3f& n = r.normal[i];
      if (n.squaredNorm() > 0)
        img.data()[i] = {static_cast<float>(0.5 * (n.x() + 1)), static_cast<float>(0.5 * (n.y() + 1)),
                         static_cast<float>(0.5 * (n.z() + 1)), 1};
    }
    range = "-1 1 (world normal: RGB = (N + 1) / 2)";
  } else if (aov == "weight" || aov == "leakage") {
    // Centered on weight 1 (leakage 0): blue where weight is missing, red where it is in excess.
    for (size_t i = 0; i < img.pixel_count(); ++i)
      if (r.landed[i]) img.data()[i] = diverging(r.weight[i], 1.0, 0.5);
    range = aov == "weight" ? "0.5 1.5 (weight: blue 0.5, white 1, red 1.5; black: no splat)"
                            : "-0.5 0.5 (leakage = 1 - weight: red -0.5, white 0, blue 0.5; black: no splat)";
  } else if (aov == "guarded") {
    for (size_t i = 0; i < img.pixel_count(); ++i)
      if (r.guarded[i]) img.data()[i] = {1, 0, 1, 1};
    range = "0 1 (magenta: splats landed but |sum w| was too small to divide)";
  } else if (aov == "count") {
    uint32_t hi = 1;
    for (uint32_t c : r.count) hi = std::max(hi, c);
    for (size_t i = 0; i < img.pixel_count(); ++i) {
      const float v = static_cast<float>(r.count[i]) / hi;
      img.data()[i] = {v, v, v, 1};
    }
    range = fmt::format("0 {} (splats per pixel)", hi);
  } else {
    for (size_t i = 0; i < img.pixel_count(); ++i) {
      const float a = r.color.data()[i].a;
      img.data()[i] = {a, a, a, 1};
    }
    range = "0 1 (coverage)";
  }
  WriteOptions wo;
  wo.channels = 3;
  // The values are display codes as they are (not encoded again), and the file says so: tagged
  // sRGB, not gAMA 1.0 (linear), which other tools would brighten.
  wo.colorspace = ColorSpace::linear;
  wo.metadata = {{"splat:aov", aov}, {"splat:range", range}, {"oiio:ColorSpace", "sRGB"}};
  write_image(path, img, wo);
}

}  // namespace splat
