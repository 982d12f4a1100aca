// splat._splat: the C++ side of the Python module (splat/python/splat/__init__.py holds the
// API's Python side: argument forms, dicts, docstrings). Every call releases the GIL while C++
// runs; splat's errors become ValueError, or FileNotFoundError for a missing file, with the
// CLI's one-line message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>

#include "core/base/error.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/filters/kernel_table.hpp"
#include "core/filters/kernels.hpp"
#include "core/measure/comparison.hpp"
#include "core/texture/procedural.hpp"
#include "mesh/io/gaussian_cloud.hpp"
#include "splat/app/commands.hpp"
#include "splat/jobs/compare_job.hpp"
#include "splat/jobs/reference_job.hpp"
#include "splat/jobs/render_job.hpp"
#include "splat/jobs/tiled_render.hpp"
#include "splat/jobs/warp_job.hpp"
#include "splat/render/aov_images.hpp"
#include "splat/version.hpp"

namespace py = pybind11;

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

// A scene request from a path, or from its JSON text (relative paths resolve against `base`).
SceneRequest scene_request(const std::string& path_or_text, bool is_text, const std::string& base,
                           const std::vector<std::string>& sets) {
  SceneRequest r;
  (is_text ? r.text : r.path) = path_or_text;
  r.base = base;
  r.sets = sets;
  return r;
}

// "color" H x W x 3 and "alpha" H x W of an RGBA image.
void add_color_and_alpha(py::dict& out, const Image& color) {
  FloatArray rgba = channel_array(color, 4);
  out["color"] = FloatArray(rgba[py::make_tuple(py::ellipsis(), py::slice(0, 3, 1))].attr("copy")());
  out["alpha"] = FloatArray(rgba[py::make_tuple(py::ellipsis(), 3)].attr("copy")());
}

std::string stats_text(const nlohmann::json& stats) {
  return stats.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

py::dict render(const std::string& scene_text, bool is_text, const std::string& base,
                const std::string& scene_from, const std::string& mapping, const std::string& filter,
                const std::string& gaussian_filter, const std::vector<std::string>& sets,
                const std::vector<std::string>& aovs, int threads, const std::string& window,
                const std::string& output, const std::string& stats_json) {
  RenderJob job;
  {
    py::gil_scoped_release release;
    RenderRequest q;
    q.scene = scene_request(scene_text, is_text, base, sets);
    q.scene.from_render = scene_from;
    q.mapping = mapping, q.filter = filter, q.gaussian_filter = gaussian_filter, q.aovs = aovs,
    q.window = window;
    q.threads = threads;
    q.quiet = true;
    q.caller = Caller::python;
    if (!output.empty()) check_render_output(output, Caller::python);
    job = run_render(q);
    if (!output.empty() || !stats_json.empty()) write_render(job, output, stats_json);
  }
  const SceneRender& r = job.render;
  const int w = r.color.width(), h = r.color.height();
  py::dict out;
  add_color_and_alpha(out, r.color);
  // The EXR's channels (aov_channels), under the AOVs' names; normal as one H x W x 3 array.
  const std::vector<NamedChannel> channels = aov_channels(r, job.aovs);
  for (size_t k = 0; k < channels.size(); ++k) {
    const NamedChannel& c = channels[k];
    const AovPlace at = aov_place(c.name);
    if (at.component == 0) {  // N.X, then N.Y and N.Z
      out[py::str(at.array)] = make_array({h, w, 3}, [&](float* p) {
        for (size_t i = 0; i < c.values.size(); ++i)
          for (int d = 0; d < 3; ++d) *p++ = channels[k + d].values[i];
      });
      k += 2;
    } else {
      out[py::str(at.array)] = plane_array(c.values, w, h);
    }
  }
  out["stats"] = stats_text(r.stats);
  return out;
}

// A whole frame's tiled EXR, written window by window (splat.distributed.render_tiled's output).
TiledRenderFile* open_tiled_render(const std::string& scene_text, bool is_text, const std::string& base,
                                   const std::string& mapping, const std::string& filter,
                                   const std::string& gaussian_filter, const std::vector<std::string>& sets,
                                   const std::vector<std::string>& aovs, const std::string& output,
                                   int tile) {
  py::gil_scoped_release release;
  RenderRequest q;
  q.scene = scene_request(scene_text, is_text, base, sets);
  q.mapping = mapping, q.filter = filter, q.gaussian_filter = gaussian_filter, q.aovs = aovs;
  q.caller = Caller::python;
  return new TiledRenderFile(q, output, tile);
}

// A window's render (the dict render() returns) into the file at (x0, y0): each channel taken
// from its place in the dict, copied to a plane (the dict's arrays interleave color and normal).
void write_tiled_window(TiledRenderFile& file, int x0, int y0, const py::dict& part) {
  const FloatArray color = part["color"].cast<FloatArray>();
  const int h = static_cast<int>(color.shape(0)), w = static_cast<int>(color.shape(1));
  const size_t n = static_cast<size_t>(w) * h;
  std::vector<std::vector<float>> planes;
  for (const std::string& name : file.channels()) {
    const AovPlace at = aov_place(name);
    if (!part.contains(at.array))
      usage_error("render_tiled", "a tile's render has no \"{}\" for the file's channel {}", at.array, name);
    const FloatArray a = part[py::str(at.array)].cast<FloatArray>();
    const size_t stride = at.component < 0 ? 1 : 3;
    if (a.shape(0) != h || a.shape(1) != w || static_cast<size_t>(a.size()) != n * stride)
      usage_error("render_tiled", "a tile's \"{}\" is not {}x{}{}", at.array, w, h, stride == 3 ? "x3" : "");
    std::vector<float>& plane = planes.emplace_back(n);
    const float* p = a.data() + std::max(at.component, 0);
    for (size_t i = 0; i < n; ++i) plane[i] = p[i * stride];
  }
  std::vector<const float*> pointers;
  for (const auto& p : planes) pointers.push_back(p.data());
  py::gil_scoped_release release;
  file.write_tile(x0, y0, w, h, pointers);
}

FloatArray warp(const FloatArray& image, const std::vector<double>& homography,
                const std::vector<double>& corners, int out_w, int out_h, const std::string& filter_spec,
                const std::string& address, const std::string& mapping, const std::string& normalization,
                const std::string& splat_support, int threads, bool allow_horizon) {
  WarpRequest q;
  q.image = image_of_array(image, &q.channels, "image");
  WarpOutput result;
  int channels = 0;
  {
    py::gil_scoped_release release;
    q.homography = homography, q.corners = corners;
    q.width = out_w, q.height = out_h;
    q.filter = filter_spec, q.address = address, q.mapping = mapping;
    q.normalization = normalization, q.splat_support = splat_support;
    q.colorspace = "linear";
    q.threads = threads;
    q.allow_horizon = allow_horizon;
    q.caller = Caller::python;
    const WarpJob job(std::move(q));
    result = job.run();
    channels = job.channels();
  }
  return channel_array(result.image, channels);
}

py::dict reference(const std::string& scene_text, bool is_text, const std::string& base,
                   const std::vector<std::string>& sets, int spp, const std::string& pixel,
                   const std::string& recon, int threads, const std::string& window,
                   const std::string& output, const std::string& stats_json) {
  ReferenceJob job;
  {
    py::gil_scoped_release release;
    ReferenceRequest q;
    q.scene = scene_request(scene_text, is_text, base, sets);
    q.spp = spp, q.pixel = pixel, q.recon = recon, q.window = window;
    q.threads = threads;
    q.quiet = true;
    q.caller = Caller::python;
    if (!output.empty()) check_render_output(output, Caller::python);
    job = run_reference(q);
    if (!output.empty() || !stats_json.empty()) write_reference(job, output, stats_json);
  }
  const ReferenceRender& r = job.render;
  const int w = r.color.width(), h = r.color.height();
  py::dict out;
  add_color_and_alpha(out, r.color);
  out["undersampled"] = plane_array(r.undersampled, w, h);
  out["depth"] = plane_array(r.depth, w, h);
  out["stats"] = stats_text(r.stats);
  return out;
}

py::tuple compare(const FloatArray& a, const FloatArray& b, const std::string& scene_text, bool is_text,
                  const std::string& base, const std::vector<std::string>& sets, double band,
                  const std::string& luma) {
  CompareRequest q;
  q.a.image = image_of_array(a, &q.a.channels, "a");
  q.b.image = image_of_array(b, &q.b.channels, "b");
  q.a.name = "a", q.b.name = "b";
  CompareJob job;
  {
    py::gil_scoped_release release;
    if (!scene_text.empty()) q.scene = scene_request(scene_text, is_text, base, sets);
    q.band = band;
    q.luma = parse_luma(luma, "luma");
    q.caller = Caller::python;
    job = run_compare(q);
  }
  const int w = q.b.image.width(), h = q.b.image.height();
  return py::make_tuple(stats_text(job.json), plane_array(job.comparison.error, w, h));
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

// Every channel of an EXR file by its name, H x W float32 each.
py::dict exr_channels(const std::string& path, const std::vector<int>& window) {
  ExrChannels file;
  {
    py::gil_scoped_release release;
    const PixelWindow w =
        window.empty() ? PixelWindow{} : PixelWindow{window[0], window[1], window[2], window[3]};
    file = splat::read_exr_channels(path, w);
  }
  py::dict out;
  for (const NamedChannel& c : file.channels)
    out[py::str(c.name)] = plane_array(c.values, file.width, file.height);
  return out;
}

// A Gaussian splat file's arrays (mesh/io/gaussian_cloud.hpp): as the file means its values.
py::dict gaussian_arrays(const std::string& path) {
  GaussianCloud c;
  GaussianReport report;
  {
    py::gil_scoped_release release;
    c = splat::read_gaussians(path, &report);
  }
  const auto n = static_cast<py::ssize_t>(c.size());
  const int k = c.coefficients();
  py::dict out;
  out["position"] = make_array({n, 3}, [&](float* p) {
    for (const Vec3f& v : c.position) p = std::copy(v.data(), v.data() + 3, p);
  });
  out["scale"] = make_array({n, 3}, [&](float* p) {
    for (const Vec3f& v : c.scale) p = std::copy(v.data(), v.data() + 3, p);
  });
  out["rotation"] = make_array({n, 4}, [&](float* p) {
    for (const Eigen::Vector4f& v : c.rotation) p = std::copy(v.data(), v.data() + 4, p);
  });
  out["opacity"] = make_array({n}, [&](float* p) { std::copy(c.opacity.begin(), c.opacity.end(), p); });
  out["sh"] = make_array({n, k, 3}, [&](float* p) { std::copy(c.sh.begin(), c.sh.end(), p); });
  out["sh_degree"] = c.sh_degree;
  out["format"] = report.format;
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
  const splat::SceneSource s =
      splat::read_scene(splat::scene_request(scene_text, is_text, base, sets), splat::Caller::python);
  return {s.document.scene.camera.width, s.document.scene.camera.height};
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
  m.def("read_exr_channels", &exr_channels);
  m.def("read_gaussians", &gaussian_arrays);
  m.def("run", &run);
  m.def("image_size", &image_size);
  py::class_<TiledRenderFile>(m, "TiledRenderFile")
      .def(py::init(&open_tiled_render))
      .def_property_readonly("size",
                             [](const TiledRenderFile& f) {
                               return std::pair{f.width(), f.height()};
                             })
      .def_property_readonly("channels", &TiledRenderFile::channels)
      .def_property_readonly("tiles_left", &TiledRenderFile::tiles_left)
      .def("write", &write_tiled_window)
      .def("finish", [](TiledRenderFile& f) {
        py::gil_scoped_release release;
        f.finish();
      });
}
