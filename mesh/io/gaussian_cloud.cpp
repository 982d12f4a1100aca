#include "mesh/io/gaussian_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/image/color.hpp"
#include "mesh/io/ply_file.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

// The properties of a 3DGS vertex, their columns in the header's order.
struct GaussianLayout {
  int position[3], dc[3], opacity, scale[3], rotation[4];
  std::vector<int> rest;  ///< f_rest_0 .. f_rest_(n - 1)
  int degree = 0;
  int filter_3d = -1;  ///< Mip-Splatting's filter_3D, -1: none
};

GaussianLayout gaussian_layout(const std::string& path, const std::vector<PlyProperty>& properties) {
  std::map<std::string, int> column;
  for (size_t i = 0; i < properties.size(); ++i) column[properties[i].name] = static_cast<int>(i);
  auto need = [&](const std::string& name) {
    const auto it = column.find(name);
    if (it == column.end()) input_error(path, "the vertex element has no property '{}' of a 3DGS file", name);
    return it->second;
  };
  GaussianLayout l;
  for (int a = 0; a < 3; ++a) {
    l.position[a] = need(std::string(1, "xyz"[a]));
    l.dc[a] = need(fmt::format("f_dc_{}", a));
    l.scale[a] = need(fmt::format("scale_{}", a));
  }
  l.opacity = need("opacity");
  for (int a = 0; a < 4; ++a) l.rotation[a] = need(fmt::format("rot_{}", a));
  while (column.count(fmt::format("f_rest_{}", l.rest.size())))
    l.rest.push_back(column[fmt::format("f_rest_{}", l.rest.size())]);
  // 3 (K - 1) higher coefficients for K = (degree + 1)^2.
  const std::map<size_t, int> degree_of = {{0, 0}, {9, 1}, {24, 2}, {45, 3}};
  const auto d = degree_of.find(l.rest.size());
  if (d == degree_of.end())
    input_error(path, "{} f_rest properties: 0, 9, 24 or 45 (degree 0 to 3) are the counts of 3DGS files",
                l.rest.size());
  l.degree = d->second;
  if (column.count("filter_3D")) l.filter_3d = column["filter_3D"];
  return l;
}

float sigmoid(double x) {
  return static_cast<float>(1 / (1 + std::exp(-x)));
}

// Appends one Gaussian, checked; `where` names it in messages.
void add_gaussian(GaussianCloud& c, const std::string& where, const Vec3& p, const Vec3& scale,
                  const Eigen::Vector4d& q, double opacity, const std::vector<double>& sh) {
  // Checked as stored (float): a double that is finite and positive may not be once rounded.
  const Vec3f pf = p.cast<float>(), sf = scale.cast<float>();
  if (!pf.allFinite()) input_error(where, "a position that is not finite");
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(sf[a]) && sf[a] > 0))
      input_error(where, "scale {} is {}: a standard deviation must be positive and finite", a, scale[a]);
  if (!q.allFinite() || !(q.norm() > 1e-12)) input_error(where, "a zero or non-finite rotation quaternion");
  if (!std::isfinite(opacity)) input_error(where, "an opacity that is not finite");
  for (size_t k = 0; k < sh.size(); ++k)
    if (!std::isfinite(static_cast<float>(sh[k])))
      input_error(where, "a colour coefficient that is not finite");
  c.position.push_back(pf);
  c.scale.push_back(sf);
  c.rotation.push_back((q / q.norm()).cast<float>());
  c.opacity.push_back(static_cast<float>(opacity));
  for (double v : sh) c.sh.push_back(static_cast<float>(v));
}

// SuperSplat's compressed PLY (PlayCanvas; docs/gaussians.md, "Files"): Gaussians in chunks of
// 256, each chunk's element item holding the bounds its Gaussians are quantized in (position, log
// scale, and in 18-float chunks the colour); a vertex's four uints pack its position and log scale
// as 11-10-11 bit fractions of them, its rotation as the index of its largest component (of w x y z,
// made positive) and the other three in order as 10-bit fractions of [-1/sqrt 2, 1/sqrt 2], its
// colour (0.5 + C0 f_dc) and opacity as 8-bit fractions, red in the top byte; an optional `sh`
// element holds f_rest_* as bytes, q 8 / 255 - 4 (as PlayCanvas's viewer reads them).
constexpr const char* kChunkBounds[] = {
    "min_x",       "min_y",       "min_z",       "max_x",       "max_y",       "max_z",
    "min_scale_x", "min_scale_y", "min_scale_z", "max_scale_x", "max_scale_y", "max_scale_z",
    "min_r",       "min_g",       "min_b",       "max_r",       "max_g",       "max_b"};
constexpr const char* kPacked[] = {"packed_position", "packed_rotation", "packed_scale", "packed_color"};

bool is_compressed_layout(const PlyFile& file) {
  const PlyElement* v = file.find("vertex");
  return v && v->column("packed_position") >= 0;
}

GaussianCloud read_compressed_ply(const std::string& path, GaussianReport& report) {
  constexpr double kShC0Inverse = 1 / kShC0;
  size_t chunk_index = 0, vertex_index = 0, sh_index = 0;
  int bounds = 12;  // floats a chunk: 12, or 18 with the colour's
  std::vector<int> chunk_columns, packed_columns, rest_columns;
  std::vector<float> chunks;     // bounds floats a chunk
  std::vector<uint32_t> packed;  // 4 a Gaussian
  std::vector<uint8_t> rest;     // rest_columns.size() a Gaussian
  long long count = 0;
  int degree = 0;
  auto need = [&](const PlyElement* e, const char* element, const std::string& name, PlyType type,
                  const char* type_name) {
    if (!e)
      input_error(path, "a compressed PLY (its vertices have packed_position) without a '{}' element",
                  element);
    const int c = e->column(name);
    if (c < 0) input_error(path, "the {} element has no property '{}' of a compressed PLY", element, name);
    if (e->properties[c].type != type)
      input_error(path, "the {} element's property '{}' is not {}, as a compressed PLY's is", element, name,
                  type_name);
    return c;
  };
  // An ASCII body's words are any numbers: its uints are refused unless whole and in range.
  auto whole = [](double x, double most, const std::string& where) {
    if (!(x >= 0 && x <= most && x == std::floor(x)))
      input_error(where, "{} is no unsigned integer of its type", x);
    return static_cast<uint32_t>(x);
  };
  read_ply_elements(
      path, "Gaussian splat file",
      [&](const PlyFile& file) {
        report.format = file.format + " compressed";
        const PlyElement *chunk = file.find("chunk"), *vertex = file.find("vertex"), *sh = file.find("sh");
        for (const char* p : kPacked)
          packed_columns.push_back(need(vertex, "vertex", p, PlyType::uint32, "uint"));
        for (int b = 0; b < 12; ++b)
          chunk_columns.push_back(need(chunk, "chunk", kChunkBounds[b], PlyType::float32, "float"));
        if (chunk->column("min_r") >= 0) {
          bounds = 18;
          for (int b = 12; b < 18; ++b)
            chunk_columns.push_back(need(chunk, "chunk", kChunkBounds[b], PlyType::float32, "float"));
        }
        count = vertex->count;
        if (chunk->count != (count + 255) / 256)
          input_error(path, "{} chunks for {} Gaussians: a compressed PLY has one chunk for each 256",
                      chunk->count, count);
        if (sh) {
          while (sh->column(fmt::format("f_rest_{}", rest_columns.size())) >= 0)
            rest_columns.push_back(
                need(sh, "sh", fmt::format("f_rest_{}", rest_columns.size()), PlyType::uint8, "uchar"));
          const std::map<size_t, int> degree_of = {{9, 1}, {24, 2}, {45, 3}};
          const auto d = degree_of.find(rest_columns.size());
          if (d == degree_of.end())
            input_error(path, "its sh element has {} f_rest properties: 9, 24 or 45 (degree 1 to 3)",
                        rest_columns.size());
          degree = d->second;
          if (sh->count != count)
            input_error(path, "its sh element has {} items for {} Gaussians", sh->count, count);
        }
        chunks.reserve(static_cast<size_t>(chunk->count) * bounds);
        packed.reserve(static_cast<size_t>(count) * 4);
        rest.reserve(static_cast<size_t>(count) * rest_columns.size());
        std::vector<bool> wanted(file.elements.size(), false);
        for (const PlyElement* e : {chunk, vertex, sh})
          if (e) wanted[e - file.elements.data()] = true;
        chunk_index = chunk - file.elements.data(), vertex_index = vertex - file.elements.data();
        sh_index = sh ? sh - file.elements.data() : SIZE_MAX;
        return wanted;
      },
      [&](size_t element, const std::vector<double>& v, const std::string& where) {
        if (element == chunk_index) {
          for (const int c : chunk_columns) {
            if (!std::isfinite(v[c])) input_error(where, "a bound that is not finite");
            chunks.push_back(static_cast<float>(v[c]));
          }
        } else if (element == vertex_index) {
          for (const int c : packed_columns) packed.push_back(whole(v[c], 4294967295.0, where));
        } else if (element == sh_index) {
          for (const int c : rest_columns) rest.push_back(static_cast<uint8_t>(whole(v[c], 255, where)));
        }
      });
  GaussianCloud c;
  c.sh_degree = degree;
  const int k_count = c.coefficients();
  c.position.reserve(count);
  auto lerp = [](float a, float b, double t) { return a * (1 - t) + b * t; };
  auto fraction = [](uint32_t value, int shift, int bits) {
    return static_cast<double>(value >> shift & ((1u << bits) - 1)) / ((1u << bits) - 1);
  };
  std::vector<double> sh(static_cast<size_t>(k_count) * 3);
  for (long long i = 0; i < count; ++i) {
    const float* b = &chunks[static_cast<size_t>(i / 256) * bounds];
    const uint32_t* q = &packed[static_cast<size_t>(i) * 4];
    const Vec3 p(lerp(b[0], b[3], fraction(q[0], 21, 11)), lerp(b[1], b[4], fraction(q[0], 11, 10)),
                 lerp(b[2], b[5], fraction(q[0], 0, 11)));
    const Vec3 scale(std::exp(lerp(b[6], b[9], fraction(q[2], 21, 11))),
                     std::exp(lerp(b[7], b[10], fraction(q[2], 11, 10))),
                     std::exp(lerp(b[8], b[11], fraction(q[2], 0, 11))));
    // The three smaller components in w x y z order, the largest from the unit norm.
    const double norm = std::sqrt(2.0);
    double small[3];
    for (int k = 0; k < 3; ++k) small[k] = (fraction(q[1], 20 - 10 * k, 10) - 0.5) * norm;
    const double largest =
        std::sqrt(std::max(0.0, 1 - small[0] * small[0] - small[1] * small[1] - small[2] * small[2]));
    const int which = static_cast<int>(q[1] >> 30);
    Eigen::Vector4d rotation;
    for (int k = 0, s = 0; k < 4; ++k) rotation[k] = k == which ? largest : small[s++];
    double color[3] = {fraction(q[3], 24, 8), fraction(q[3], 16, 8), fraction(q[3], 8, 8)};
    if (bounds == 18)
      for (int ch = 0; ch < 3; ++ch) color[ch] = lerp(b[12 + ch], b[15 + ch], color[ch]);
    for (int ch = 0; ch < 3; ++ch) {
      sh[ch] = (color[ch] - 0.5) * kShC0Inverse;
      // f_rest channel-major, as in a 3DGS PLY
      for (int k = 1; k < k_count; ++k)
        sh[k * 3 + ch] =
            rest[static_cast<size_t>(i) * rest_columns.size() + ch * (k_count - 1) + k - 1] * (8.0 / 255) - 4;
    }
    add_gaussian(c, fmt::format("{}: Gaussian {}", path, i), p, scale, rotation, fraction(q[3], 0, 8), sh);
  }
  return c;
}

GaussianCloud read_gaussian_ply(const std::string& path, GaussianReport& report) {
  if (is_compressed_layout(read_ply_header(path, "Gaussian splat file")))
    return read_compressed_ply(path, report);
  GaussianCloud c;
  GaussianLayout l;
  std::vector<double> sh;
  read_ply_vertices(
      path, "Gaussian splat file",
      [&](const PlyVertices& e) {
        report.format = e.format;
        l = gaussian_layout(path, e.properties);
        c.sh_degree = l.degree;
        c.position.reserve(e.count);
      },
      [&](const std::vector<double>& v, const std::string& where) {
        const int k_count = c.coefficients();
        sh.assign(static_cast<size_t>(k_count) * 3, 0.0);
        for (int ch = 0; ch < 3; ++ch) {
          sh[ch] = v[l.dc[ch]];
          // f_rest is channel-major: channel ch's coefficient k >= 1 is f_rest_(ch (K - 1) + k - 1).
          for (int k = 1; k < k_count; ++k) sh[k * 3 + ch] = v[l.rest[ch * (k_count - 1) + k - 1]];
        }
        const Vec3 scale(std::exp(v[l.scale[0]]), std::exp(v[l.scale[1]]), std::exp(v[l.scale[2]]));
        const Eigen::Vector4d q(v[l.rotation[0]], v[l.rotation[1]], v[l.rotation[2]], v[l.rotation[3]]);
        if (!std::isfinite(v[l.opacity])) input_error(where, "an opacity logit that is not finite");
        add_gaussian(c, where, Vec3(v[l.position[0]], v[l.position[1]], v[l.position[2]]), scale, q,
                     sigmoid(v[l.opacity]), sh);
        if (l.filter_3d >= 0) {
          const float f3d = static_cast<float>(v[l.filter_3d]);
          if (!(std::isfinite(f3d) && f3d >= 0))
            input_error(where,
                        "filter_3D is {}: Mip-Splatting's 3D filter is a standard deviation, at least 0",
                        v[l.filter_3d]);
          c.filter_3d.push_back(f3d);
        }
      });
  return c;
}

// antimatter15's .splat: 32 bytes a Gaussian, little-endian.
GaussianCloud read_splat_file(const std::string& path, GaussianReport& report) {
  report.format = "splat";
  const auto bytes = static_cast<long long>(fs::file_size(path));
  if (bytes % 32 != 0)
    input_error(path, "{} bytes: a .splat file holds 32 bytes a Gaussian (x y z, scales, RGBA, rotation)",
                bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) input_error(path, "cannot read the Gaussian splat file");
  GaussianCloud c;
  c.position.reserve(bytes / 32);
  unsigned char b[32];
  for (long long i = 0; i < bytes / 32; ++i) {
    if (!in.read(reinterpret_cast<char*>(b), 32)) input_error(path, "ends inside Gaussian {}", i);
    float f[6];
    for (int k = 0; k < 6; ++k) {
      uint32_t u =
          b[4 * k] | b[4 * k + 1] << 8 | b[4 * k + 2] << 16 | static_cast<uint32_t>(b[4 * k + 3]) << 24;
      std::memcpy(&f[k], &u, 4);
    }
    const std::string where = fmt::format("{}: Gaussian {}", path, i);
    std::vector<double> sh(3);
    for (int ch = 0; ch < 3; ++ch) sh[ch] = (b[24 + ch] / 255.0 - 0.5) / kShC0;
    const Eigen::Vector4d q((b[28] - 128) / 128.0, (b[29] - 128) / 128.0, (b[30] - 128) / 128.0,
                            (b[31] - 128) / 128.0);
    add_gaussian(c, where, Vec3(f[0], f[1], f[2]), Vec3(f[3], f[4], f[5]), q, b[27] / 255.0, sh);
  }
  return c;
}

}  // namespace

bool is_splat_file(const std::string& path) {
  return fs::path(path).extension() == ".splat";
}

GaussianCloud read_gaussians(const std::string& path, GaussianReport* report) {
  require_readable_file(path);
  GaussianReport r;
  const std::string extension = fs::path(path).extension().string();
  GaussianCloud c;
  if (extension == ".ply")
    c = read_gaussian_ply(path, r);
  else if (extension == ".splat")
    c = read_splat_file(path, r);
  else
    input_error(path, "not a Gaussian splat file (valid: .ply of 3DGS, .splat)");
  if (c.size() == 0) input_error(path, "holds no Gaussians");
  if (report) *report = r;
  return c;
}

void write_gaussians_ply(const std::string& path, const GaussianCloud& c) {
  const int k_count = c.coefficients();
  std::string header = fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment splat gaussians\nelement vertex {}\n"
      "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
      "property float nz\nproperty float f_dc_0\nproperty float f_dc_1\nproperty float f_dc_2\n",
      c.size());
  for (int k = 0; k < 3 * (k_count - 1); ++k) header += fmt::format("property float f_rest_{}\n", k);
  header +=
      "property float opacity\nproperty float scale_0\nproperty float scale_1\nproperty float scale_2\n"
      "property float rot_0\nproperty float rot_1\nproperty float rot_2\nproperty float rot_3\nend_header\n";
  std::string out = header;
  auto put = [&](double v) { append_little_endian(out, static_cast<float>(v)); };
  for (size_t i = 0; i < c.size(); ++i) {
    for (int a = 0; a < 3; ++a) put(c.position[i][a]);
    for (int a = 0; a < 3; ++a) put(0);
    const float* sh = &c.sh[i * k_count * 3];
    for (int ch = 0; ch < 3; ++ch) put(sh[ch]);
    for (int ch = 0; ch < 3; ++ch)
      for (int k = 1; k < k_count; ++k) put(sh[k * 3 + ch]);
    // The logit of the opacity, kept finite at 0 and 1.
    const double o = std::clamp(static_cast<double>(c.opacity[i]), 1e-7, 1 - 1e-7);
    put(std::log(o / (1 - o)));
    for (int a = 0; a < 3; ++a) put(std::log(c.scale[i][a]));
    for (int a = 0; a < 4; ++a) put(c.rotation[i][a]);
  }
  write_file_atomic(path, out);
}

}  // namespace splat
