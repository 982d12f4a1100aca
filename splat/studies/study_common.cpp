#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/image/color.hpp"
#include "core/image/false_color.hpp"
#include "core/image/image_io.hpp"
#include "core/measure/boundary.hpp"
#include "core/measure/distance.hpp"
#include "splat/studies/study.hpp"

namespace splat {

StudyReference study_reference(const Scene& scene, int spp, PixelFilter pixel, int threads, bool quiet) {
  ReferenceOptions ro;
  ro.spp = spp;
  ro.pixel = pixel;
  ro.threads = threads;
  ro.quiet = quiet;
  return scored_reference(render_reference(scene, ro));
}

StudyReference scored_reference(ReferenceRender render) {
  StudyReference r;
  r.render = std::move(render);
  const int w = r.render.color.width(), h = r.render.color.height();
  r.display = display_values(r.render.color);
  r.seeds = boundary_pixels(r.render.covered, r.render.depth, w, h);
  r.distance = distance_transform(r.seeds, w, h);
  return r;
}

std::vector<float> as_floats(const std::vector<uint8_t>& v) {
  return std::vector<float>(v.begin(), v.end());
}

ExrChannels read_study_part(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path))
    input_error(path.string(), "no such file: a shard has not run (run every --shard i/n, then --merge)");
  return read_exr_channels(path.string());
}

const std::vector<float>& part_channel(const ExrChannels& c, const std::string& name,
                                       const std::filesystem::path& path) {
  for (const NamedChannel& n : c.channels)
    if (n.name == name) return n.values;
  input_error(path.string(), "a study's part without its channel {} (a part of another study?)", name);
}

Image part_color(const ExrChannels& c, const std::filesystem::path& path) {
  Image img(c.width, c.height, Image::Uninitialized{});
  const char* names[4] = {"R", "G", "B", "A"};
  for (int ch = 0; ch < 4; ++ch) {
    const std::vector<float>& v = part_channel(c, names[ch], path);
    for (size_t i = 0; i < img.pixel_count(); ++i) img.data()[i][ch] = v[i];
  }
  return img;
}

void write_part_image(const std::filesystem::path& path, const Image& color, std::vector<NamedChannel> extra,
                      std::vector<std::pair<std::string, std::string>> metadata) {
  WriteOptions wo;
  wo.colorspace = ColorSpace::linear;
  wo.extra = std::move(extra);
  wo.metadata = std::move(metadata);
  write_image(path.string(), color, wo);
}

Image display_values(const Image& linear) {
  Image out = linear;
  for (size_t i = 0; i < out.pixel_count(); ++i)
    for (int ch = 0; ch < 3; ++ch) out.data()[i][ch] = std::min(1.0f, linear_to_srgb(out.data()[i][ch]));
  return out;
}

void write_png(const std::filesystem::path& path, const Image& linear) {
  WriteOptions wo;
  wo.channels = 3;
  write_image(path.string(), linear, wo);
}

double quantile(std::vector<float> v, double q) {
  if (v.empty()) return 0;
  const size_t k = static_cast<size_t>(q * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

void write_error_map(const std::filesystem::path& path, const Comparison& c, int w, int h, double max) {
  Image img(w, h, Rgba{0, 0, 0, 1});
  for (size_t i = 0; i < img.pixel_count(); ++i) img.data()[i] = heat_color(c.error[i] / max);
  WriteOptions wo;
  wo.channels = 3;
  wo.colorspace = ColorSpace::linear;
  wo.metadata = {{"splat:aov", "error"},
                 {"splat:range", fmt::format("0 {} (RMS over R, G, B against the reference)", max)}};
  write_image(path.string(), img, wo);
}

std::string score_text(const RegionScore& s) {
  return std::isfinite(s.psnr) ? fmt::format("{:.2f} dB / {:.4f}", s.psnr, s.ssim) : "inf dB / 1";
}

}  // namespace splat
