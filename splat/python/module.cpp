// splat._splat: the C++ side of the Python module (splat/python/splat/__init__.py holds the
// API's Python side: argument forms, dicts, docstrings). Every call releases the GIL while C++
// runs; splat's errors become ValueError, or FileNotFoundError for a missing file, with the
// CLI's one-line message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>

#include <cmath>
#include <filesystem>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/filters/kernel_table.hpp"
#include "core/filters/kernels.hpp"
#include "core/geometry/homography.hpp"
#include "core/geometry/pixel_window.hpp"
#include "core/measure/comparison.hpp"
#include "core/texture/procedural.hpp"
#include "splat/app/commands.hpp"
#include "splat/forward/splatter.hpp"
#include "splat/reference/reference.hpp"
#include "splat/render/aov_images.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/render/warp.hpp"
#include "splat/scene/scene.hpp"
#include "splat/scene/scene_boundary.hpp"
#include "splat/version.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace splat {

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

// A float32 array of `shape` filled from `fill(float* data)`.
template <class F>
FloatArray make_array(std::vector<py::ssize_t> shape, F&& fill) {
  FloatArray a(shape);
  fill(a.mutable_data());
  return a;
}

FloatArray channel_array(const Image& img, int channels) {
  const int w = img.width(), h = img.height();
  std::vector<py::ssize_t> shape = {h, w};
  if (channels > 1) shape.push_back(channels);
  return make_array(shape, [&](float* p) {
    for (size_t i = 0; i < img.pixel_count(); ++i) {
      const Rgba& c = img.data()[i];
      const float v[4] = {c.r, c.g, c.b, c.a};
      if (channels == 1) *p++ = c.r;
      if (channels == 2) *p++ = c.r, *p++ = c.a;
      if (channels >= 3)
        for (int k = 0; k < channels; ++k) *p++ = v[k];
    }
  });
}

// H x W (gray) or H x W x C (C in 1..4) float32 to an RGBA image, as read_image makes one of a
// file of C channels: gray replicated, alpha 1 where there is none.
Image image_of_array(const FloatArray& a, int* channels_out, const std::string& where) {
  if (a.ndim() != 2 && a.ndim() != 3)
    usage_error(where, "expected an H x W or H x W x C array, got {} dimensions", a.ndim());
  const int h = static_cast<int>(a.shape(0)), w = static_cast<int>(a.shape(1));
  const int nc = a.ndim() == 2 ? 1 : static_cast<int>(a.shape(2));
  if (nc < 1 || nc > 4) usage_error(where, "expected 1 to 4 channels, got {}", nc);
  if (w < 1 || h < 1) usage_error(where, "the image has no pixels");
  Image img(w, h, Image::Uninitialized{});
  const float* p = a.data();
  for (size_t i = 0; i < img.pixel_count(); ++i, p += nc) {
    Rgba& c = img.data()[i];
    if (nc <= 2) {
      c.r = c.g = c.b = p[0];
      c.a = nc == 2 ? p[1] : 1.0f;
    } else {
      c.r = p[0], c.g = p[1], c.b = p[2];
      c.a = nc == 4 ? p[3] : 1.0f;
    }
  }
  *channels_out = nc;
  return img;
}

FloatArray plane_array(const std::vector<float>& v, int w, int h) {
  return make_array({h, w}, [&](float* p) { std::copy(v.begin(), v.end(), p); });
}

// A scene from a path, or from its JSON text (relative paths resolve against `base`).
Scene scene_of(const std::string& path_or_text, bool is_text, const std::string& base,
               const std::vector<std::string>& sets) {
  if (!is_text) return load_scene(path_or_text, sets);
  return parse_scene_text(path_or_text, (fs::path(base) / "<dict>.json").string(), sets);
}

py::dict render(const std::string& scene_text, bool is_text, const std::string& base,
                const std::string& mapping, const std::string& filter, const std::vector<std::string>& sets,
                const std::vector<std::string>& aovs, int threads, const std::string& window) {
  SceneRender r;
  std::vector<std::string> checked;
  int w = 0, h = 0;
  {
    py::gil_scoped_release release;
    Scene scene = scene_of(scene_text, is_text, base, sets);
    if (!mapping.empty()) scene.render.mapping = parse_mapping(mapping, "mapping");
    const bool forward = scene.render.mapping == Mapping::forward;
    checked = parse_aovs(aovs, forward, "aovs");
    SceneRenderOptions ro;
    ro.filter_spec = filter;
    ro.filter_where = "filter";
    ro.threads = threads;
    ro.quiet = true;
    ro.planes = planes_for_aovs(checked);
    if (!window.empty()) ro.window = parse_pixel_window(window, "window");
    r = render_scene(scene, ro);
    w = r.color.width(), h = r.color.height();
  }
  py::dict out;
  FloatArray rgba = channel_array(r.color, 4);
  out["color"] = FloatArray(rgba[py::make_tuple(py::ellipsis(), py::slice(0, 3, 1))].attr("copy")());
  out["alpha"] = FloatArray(rgba[py::make_tuple(py::ellipsis(), 3)].attr("copy")());
  // The EXR's channels (aov_channels), under the AOVs' names; normal as one H x W x 3 array.
  const std::vector<NamedChannel> channels = aov_channels(r, checked);
  for (size_t k = 0; k < channels.size(); ++k) {
    const NamedChannel& c = channels[k];
    if (c.name == "N.X") {
      out["normal"] = make_array({h, w, 3}, [&](float* p) {
        for (size_t i = 0; i < c.values.size(); ++i)
          for (int d = 0; d < 3; ++d) *p++ = channels[k + d].values[i];
      });
      k += 2;
    } else {
      out[py::str(c.name == "Z" ? "depth" : c.name)] = plane_array(c.values, w, h);
    }
  }
  out["stats"] = r.stats.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return out;
}

FloatArray warp(const FloatArray& image, const std::vector<double>& homography,
                const std::vector<double>& corners, int out_w, int out_h, const std::string& filter_spec,
                const std::string& address, const std::string& mapping, const std::string& normalization,
                const std::string& splat_support, int threads, bool allow_horizon) {
  int channels = 0;
  Image input = image_of_array(image, &channels, "image");
  Image result;
  {
    py::gil_scoped_release release;
    if (homography.empty() == corners.empty())
      usage_error("warp", "give exactly one of homography and corners");
    if (out_w <= 0) out_w = input.width();
    if (out_h <= 0) out_h = input.height();
    Homography h;
    if (!corners.empty()) {
      // As --corners: where the input's top-left, top-right, bottom-right and bottom-left land.
      if (corners.size() != 8)
        usage_error("corners", "expected 4 (x, y) pairs, got {} values", corners.size());
      std::array<Vec2, 4> to;
      for (int i = 0; i < 4; ++i) to[i] = Vec2(corners[2 * i], corners[2 * i + 1]);
      const double w = input.width(), hh = input.height();
      h = Homography::fit(to, {Vec2(0, 0), Vec2(w, 0), Vec2(w, hh), Vec2(0, hh)}, "corners");
    } else {
      if (homography.size() != 9)
        usage_error("homography", "expected 3 x 3 values, got {}", homography.size());
      Mat3 m;
      for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = homography[i];
      h = Homography(m);
    }
    const bool forward = parse_mapping(mapping, "mapping") == Mapping::forward;
    const Normalization normalize_by = parse_policy<Normalization>(normalization, "normalization");
    const SplatSupport support = parse_policy<SplatSupport>(splat_support, "splat_support");
    std::unique_ptr<Filter> filter = make_filter(filter_spec, "filter");
    if (forward) require_splattable(*filter, filter_spec, "filter");
    if (!allow_horizon) check_horizon(h, out_w, out_h, "homography");
    Texture texture(std::move(input), parse_addressing(address, "address"));
    filter->prepare(texture);
    WarpSettings ws;
    ws.forward = forward, ws.normalization = normalize_by, ws.threads = threads;
    ws.splat_support = support;
    result = warp_image(texture, h, *filter, out_w, out_h, ws).image;
  }
  return channel_array(result, channels);
}

py::dict reference(const std::string& scene_text, bool is_text, const std::string& base,
                   const std::vector<std::string>& sets, int spp, const std::string& pixel,
                   const std::string& recon, int threads, const std::string& window) {
  ReferenceRender r;
  {
    py::gil_scoped_release release;
    const Scene scene = scene_of(scene_text, is_text, base, sets);
    ReferenceOptions ro;
    ro.spp = spp;
    ro.pixel = parse_pixel_filter(pixel, "pixel");
    ro.reconstruction = parse_reconstruction(recon, "recon");
    ro.threads = threads;
    ro.quiet = true;
    if (!window.empty()) ro.window = parse_pixel_window(window, "window");
    r = render_reference(scene, ro);
  }
  const int w = r.color.width(), h = r.color.height();
  FloatArray rgba = channel_array(r.color, 4);
  py::dict out;
  out["color"] = FloatArray(rgba[py::make_tuple(py::ellipsis(), py::slice(0, 3, 1))].attr("copy")());
  out["alpha"] = FloatArray(rgba[py::make_tuple(py::ellipsis(), 3)].attr("copy")());
  out["undersampled"] = plane_array(r.undersampled, w, h);
  out["depth"] = plane_array(r.depth, w, h);
  out["stats"] = r.stats.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return out;
}

std::string compare(const FloatArray& a, const FloatArray& b, const std::string& scene_text, bool is_text,
                    const std::string& base, const std::vector<std::string>& sets, double band) {
  int ca = 0, cb = 0;
  const Image ia = image_of_array(a, &ca, "a"), ib = image_of_array(b, &cb, "b");
  py::gil_scoped_release release;
  if (ia.width() != ib.width() || ia.height() != ib.height())
    usage_error("a", "is {}x{} but b is {}x{}", ia.width(), ia.height(), ib.width(), ib.height());
  const int w = ib.width(), h = ib.height();
  std::vector<float> distance;
  std::string source = "none (no scene, no alpha channel)";
  if (!scene_text.empty()) {
    distance = scene_boundary_distance(scene_of(scene_text, is_text, base, sets), w, h, "scene");
    source = "scene coverage and depth edges";
  } else if (cb == 2 || cb == 4 || ca == 2 || ca == 4) {
    const bool b_has_alpha = cb == 2 || cb == 4;
    distance = alpha_boundary_distance(b_has_alpha ? ib : ia);
    source = std::string("coverage edges of the alpha channel of ") + (b_has_alpha ? "b" : "a");
  }
  const Comparison c = compare_images(ia, ib, distance, band, Luma::rec709);
  nlohmann::json j = c.to_json();
  j["luma"] = "rec709";
  j["boundary_source"] = source;
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The kernel of `spec` at the footprint `jacobian` (texels per pixel), sampled on an n x n grid
// over its support's bounding box: the weights the kernel study plots.
py::dict kernel_profile(const std::string& spec, int n, const std::vector<double>& jacobian) {
  std::unique_ptr<Filter> filter = make_filter(spec, "spec");
  if (jacobian.size() != 4) usage_error("jacobian", "expected 2 x 2 values, got {}", jacobian.size());
  Mat2 j;
  j << jacobian[0], jacobian[1], jacobian[2], jacobian[3];
  n = std::max(n, 3);
  std::vector<float> xs(n), ys(n), grid(static_cast<size_t>(n) * n), marginal(n);
  bool found = visit_kernel_filter(*filter, [&](const auto& kf) {
    const auto& k = kf.kernel();
    const auto fp = k.footprint(j);
    const Vec2 half = k.half_extent(fp);
    for (int i = 0; i < n; ++i) {
      xs[i] = static_cast<float>(-half.x() + 2 * half.x() * i / (n - 1));
      ys[i] = static_cast<float>(-half.y() + 2 * half.y() * i / (n - 1));
    }
    const double dy = 2 * half.y() / (n - 1);
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        grid[static_cast<size_t>(r) * n + c] = k.weight(fp, xs[c], ys[r]);
        marginal[c] += static_cast<float>(grid[static_cast<size_t>(r) * n + c] * dy);
      }
  });
  if (!found)
    usage_error("spec", "'{}' is not made of a texture-space kernel ({})", spec, kernel_names_in_words());
  py::dict out;
  out["x"] = make_array({n}, [&](float* p) { std::copy(xs.begin(), xs.end(), p); });
  out["y"] = make_array({n}, [&](float* p) { std::copy(ys.begin(), ys.end(), p); });
  out["weights"] = make_array({n, n}, [&](float* p) { std::copy(grid.begin(), grid.end(), p); });
  out["profile"] = make_array({n}, [&](float* p) { std::copy(marginal.begin(), marginal.end(), p); });
  out["filter"] = filter->to_string();
  return out;
}

// An entry's parameters with their defaults, and the ranges or choices its factory checks (made
// once with its defaults under a ParamProbe).
template <class T>
nlohmann::json parameters_of(const RegistryEntry<T>& e) {
  ParamProbe probe;
  try {
    Spec spec;
    spec.name = e.name;
    spec.where = "probe";
    (void)e.create(Params(spec, e.params));
  } catch (const std::exception&) {
  }
  nlohmann::json params = nlohmann::json::array();
  for (const ParamInfo& p : e.params) {
    nlohmann::json j = {{"name", p.name}, {"default", p.default_value}, {"help", p.help}};
    if (auto it = probe.found.find(p.name); it != probe.found.end()) j.update(it->second);
    params.push_back(j);
  }
  return params;
}

std::string filters_json() {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : filter_registry().entries()) {
    const nlohmann::json params = parameters_of(e);
    nlohmann::json mappings = {"backward"};
    if (e.has_tag("forward")) mappings.push_back("forward");
    list.push_back({{"name", e.name}, {"help", e.help}, {"parameters", params}, {"mappings", mappings}});
  }
  return list.dump();
}

std::string textures_json() {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& e : procedural_registry().entries()) {
    const nlohmann::json params = parameters_of(e);
    list.push_back({{"name", e.name}, {"help", e.help}, {"parameters", params}});
  }
  return list.dump();
}

// Every channel of an EXR file by its name (H x W float32 each): what the tests compare renders
// and warps with, channel by channel.
py::dict read_exr_channels(const std::string& path) {
  require_readable_file(path);
  py::dict out;
  try {
    Imf::InputFile in(path.c_str());
    const Imath::Box2i window = in.header().dataWindow();
    const int w = window.max.x - window.min.x + 1, h = window.max.y - window.min.y + 1;
    std::vector<std::pair<std::string, std::vector<float>>> planes;
    Imf::FrameBuffer frame;
    for (auto it = in.header().channels().begin(); it != in.header().channels().end(); ++it)
      planes.emplace_back(it.name(), std::vector<float>(static_cast<size_t>(w) * h));
    for (auto& [name, values] : planes) {
      char* base =
          reinterpret_cast<char*>(values.data()) -
          (static_cast<ptrdiff_t>(window.min.x) + static_cast<ptrdiff_t>(window.min.y) * w) * sizeof(float);
      frame.insert(name, Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * w));
    }
    in.setFrameBuffer(frame);
    in.readPixels(window.min.y, window.max.y);
    for (auto& [name, values] : planes) out[py::str(name)] = plane_array(values, w, h);
  } catch (const std::exception& e) {
    input_error(path, "cannot read image: OpenEXR: {}", e.what());
  }
  return out;
}

void register_kernel(const std::string& name, const std::vector<double>& profile, double radius,
                     const std::string& shape) {
  register_table_kernel(name, profile, radius, parse_table_shape(shape, "shape"), "register_kernel");
}

}  // namespace

}  // namespace splat

// One command line in this process, as `splat batch` runs a job: (exit code, one-line error).
std::pair<int, std::string> run(const std::vector<std::string>& args) {
  py::gil_scoped_release release;
  const splat::CommandResult r = splat::run_command_line(args);
  return {r.code, r.error};
}

// The camera's image size of a scene, every override applied (render_tiled's tiles).
std::pair<int, int> image_size(const std::string& scene_text, bool is_text, const std::string& base,
                               const std::vector<std::string>& sets) {
  py::gil_scoped_release release;
  const splat::Scene scene = splat::scene_of(scene_text, is_text, base, sets);
  return {scene.camera.width, scene.camera.height};
}

PYBIND11_MODULE(_splat, m) {
  using namespace splat;
  m.doc() = "splat's C++ core (use the package `splat`)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      const std::string what = e.what();
      const bool missing = what.find(": no such file") != std::string::npos;
      PyErr_SetString(missing ? PyExc_FileNotFoundError : PyExc_ValueError, what.c_str());
    }
  });
  m.attr("__version__") = std::string(version());
  m.def("render", &render);
  m.def("warp", &warp);
  m.def("reference", &reference);
  m.def("compare", &compare);
  m.def("kernel_profile", &kernel_profile);
  m.def("filters_json", &filters_json);
  m.def("textures_json", &textures_json);
  m.def("register_kernel", &register_kernel);
  m.def("read_exr_channels", &read_exr_channels);
  m.def("run", &run);
  m.def("image_size", &image_size);
}
