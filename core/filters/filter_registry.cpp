#include "core/filters/filter_registry.hpp"

#include <map>
#include <mutex>
#include <tuple>

#include "core/filters/kernel_table.hpp"
#include "core/filters/kernels.hpp"
#include "core/filters/oiio_texture.hpp"
#include "core/filters/supersample.hpp"
#include "core/filters/trilinear.hpp"

namespace splat {

namespace {

// Parameters shared by the two sinc filters.
std::vector<ParamInfo> sinc_params(bool with_rule) {
  std::vector<ParamInfo> p = {
      {"radius", 3, "lobes of the windowed sinc k (support |d| < radius sigma texels)"},
      {"window", "lanczos", "window of k: lanczos, hann, kaiser, none"},
      {"beta", 6.0, "Kaiser window shape (window=kaiser only)"},
  };
  if (with_rule)
    p.push_back({"footprint", "rows", "sigma from rows of |J| (consistent) or columns (Eq. 3 as printed)"});
  p.push_back(
      {"max_footprint", 16.0, "texels per axis filtered exactly; wider footprints use a pyramid level"});
  return p;
}

// Tables are shared by every filter of the same (radius, window, beta): building one (its
// normalizing integral takes 2^16 evaluations) would be a fixed cost of every filter made.
std::shared_ptr<const WindowedSinc> make_sinc(const Params& p) {
  const double radius = p.number_in("radius", 0.5, 16);
  const Window window = parse_window(p.choice("window", {"lanczos", "hann", "kaiser", "none"}), p.where());
  const double beta = p.number_in("beta", 0, 40);
  static std::mutex mutex;
  static std::map<std::tuple<double, int, double>, std::shared_ptr<const WindowedSinc>> tables;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& table = tables[{radius, static_cast<int>(window), window == Window::kaiser ? beta : 0.0}];
  if (!table) table = std::make_shared<WindowedSinc>(radius, window, beta);
  return table;
}

// jinc's radial profiles, shared as the sinc tables are.
std::shared_ptr<const KernelTable> make_jinc_table(double radius, double cutoff, Window window, double beta,
                                                   const std::string& where) {
  static std::mutex mutex;
  static std::map<std::tuple<double, double, int, double>, std::shared_ptr<const KernelTable>> tables;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& table = tables[{radius, cutoff, static_cast<int>(window), window == Window::kaiser ? beta : 0.0}];
  if (!table)
    table =
        std::make_shared<const KernelTable>(jinc_profile(radius, cutoff, window, beta), radius, true, where);
  return table;
}

// jinc's interpolant at unit scale: jsinc's default sinc.
std::shared_ptr<const WindowedSinc> lanczos3() {
  static const auto table = std::make_shared<const WindowedSinc>(3, Window::lanczos);
  return table;
}

double max_footprint(const Params& p) {
  return p.number_in("max_footprint", 1, 1e6);
}

std::vector<RegistryEntry<Filter>> entries() {
  std::vector<RegistryEntry<Filter>> e;
  e.push_back({"jsinc", "the paper's Jacobian-scaled sinc, Eq. 3 (separable along the texture axes)",
               sinc_params(true), [](const Params& p) -> std::unique_ptr<Filter> {
                 JsincKernel k{make_sinc(p),
                               parse_footprint_rule(p.choice("footprint", {"rows", "columns"}), p.where())};
                 std::string d =
                     fmt::format("jsinc:radius={},window={},footprint={},max_footprint={}", k.k->radius(),
                                 p.text("window"), p.text("footprint"), max_footprint(p));
                 return std::make_unique<KernelFilter<JsincKernel>>(d, k, max_footprint(p));
               }});
  e.push_back({"jsinc-aniso", "the sinc of Eq. 3 turned to the footprint's principal axes (SVD of J)",
               sinc_params(false), [](const Params& p) -> std::unique_ptr<Filter> {
                 JsincAnisoKernel k{make_sinc(p)};
                 std::string d = fmt::format("jsinc-aniso:radius={},window={},max_footprint={}",
                                             k.k->radius(), p.text("window"), max_footprint(p));
                 return std::make_unique<KernelFilter<JsincAnisoKernel>>(d, k, max_footprint(p));
               }});
  e.push_back(
      {"jinc",
       "the radial 2D low-pass (jinc) in the footprint's principal frame; interpolating Lanczos-3 at unit "
       "scale",
       {{"radius", 6.0, "support of the profile in texels at footprint 1 (|x| < radius)"},
        {"window", "lanczos", "window of the jinc: lanczos (the jinc's own), hann, kaiser, none"},
        {"beta", 6.0, "Kaiser window shape (window=kaiser only)"},
        {"cutoff_scale", 1.1, "the pass band's disc, in units of 1/2 cycle per pixel: jinc(cutoff_scale r)"},
        {"hand_over", 1.5,
         "footprint scale from which the jinc alone filters (Lanczos-3 at 1 and below, a blend between)"},
        {"max_footprint", 16.0, "texels per axis filtered exactly; wider footprints use a pyramid level"}},
       [](const Params& p) -> std::unique_ptr<Filter> {
         const double radius = p.number_in("radius", 1, 16), cutoff = p.number_in("cutoff_scale", 0.25, 4);
         const double beta = p.number_in("beta", 0, 40), hand_over = p.number_in("hand_over", 1.01, 16);
         const Window window =
             parse_window(p.choice("window", {"lanczos", "hann", "kaiser", "none"}), p.where());
         JincKernel k{make_jinc_table(radius, cutoff, window, beta, p.where()), lanczos3(), hand_over};
         std::string d = fmt::format("jinc:radius={},window={},cutoff_scale={},hand_over={},max_footprint={}",
                                     radius, p.text("window"), cutoff, hand_over, max_footprint(p));
         return std::make_unique<KernelFilter<JincKernel>>(d, k, max_footprint(p));
       }});
  e.push_back(
      {"ewa",
       "elliptical weighted average Gaussian, V = (J J^T + I)/4 (Heckbert; Zwicker et al.)",
       {{"cutoff", 2.0, "cut at this many standard deviations (Mahalanobis radius R_g)"},
        {"max_aniso", 0.0, "clamp the ellipse's axis ratio to this (0: no clamp)"},
        {"max_footprint", 16.0, "texels per axis filtered exactly; wider footprints use a pyramid level"}},
       [](const Params& p) -> std::unique_ptr<Filter> {
         const double cutoff = p.number_in("cutoff", 0.5, 6);
         EwaKernel k{std::make_shared<GaussianTable>(cutoff), cutoff, p.number_in("max_aniso", 0, 1e6)};
         std::string d = fmt::format("ewa:cutoff={},max_aniso={},max_footprint={}", cutoff, k.max_aniso,
                                     max_footprint(p));
         return std::make_unique<KernelFilter<EwaKernel>>(d, k, max_footprint(p));
       }});
  e.push_back(
      {"gaussian",
       "a Gaussian scaled by the Jacobian as Eq. 3 scales the sinc (separable; smooth, blurs)",
       {{"sigma", 0.5, "standard deviation in texels at footprint 1"},
        {"cutoff", 3.0, "cut at this many standard deviations (renormalized to integral 1)"},
        {"max_footprint", 16.0, "texels per axis filtered exactly; wider footprints use a pyramid level"}},
       [](const Params& p) -> std::unique_ptr<Filter> {
         GaussianKernel k{p.number_in("sigma", 0.1, 4), p.number_in("cutoff", 1, 6)};
         std::string d =
             fmt::format("gaussian:sigma={},cutoff={},max_footprint={}", k.sigma, k.cutoff, max_footprint(p));
         return std::make_unique<KernelFilter<GaussianKernel>>(d, k, max_footprint(p));
       }});
  e.push_back(
      {"table",
       "a kernel given by its profile's samples in a file, scaled by J as jsinc (separable) or jsinc-aniso's "
       "axes (radial)",
       {{"file", "", "the profile: one sample a line, uniform on [0, radius] texels at footprint 1"},
        {"radius", 3.0, "the profile's support in texels (its last sample sits there)"},
        {"shape", "separable",
         "separable (k(ds) k(dt), as jsinc) or radial (k(|du|) in the footprint's frame)"},
        {"max_footprint", 16.0, "texels per axis filtered exactly; wider footprints use a pyramid level"}},
       [](const Params& p) -> std::unique_ptr<Filter> {
         const std::string file = p.text("file");
         const double radius = p.number_in("radius", 0.5, 16);
         const std::string shape = p.choice("shape", {"separable", "radial"});
         const std::string d = fmt::format("table:file={},radius={},shape={},max_footprint={}", file, radius,
                                           shape, max_footprint(p));
         return make_table_filter(file.empty() ? lanczos_profile(radius) : read_profile_file(file), radius,
                                  parse_table_shape(shape, p.where()), max_footprint(p), d,
                                  file.empty() ? p.where() : p.where() + ": " + file);
       }});
  e.push_back({"tent",
               "bilinear reconstruction, no prefilter (an aliasing baseline)",
               {},
               [](const Params&) -> std::unique_ptr<Filter> {
                 return std::make_unique<KernelFilter<TentKernel>>("tent", TentKernel{}, 1e30);
               }});
  e.push_back({"box",
               "nearest texel, no prefilter (an aliasing baseline)",
               {},
               [](const Params&) -> std::unique_ptr<Filter> {
                 return std::make_unique<KernelFilter<BoxKernel>>("box", BoxKernel{}, 1e30);
               }});
  e.push_back({"trilinear",
               "OpenGL MIP-map: bilinear in the two nearest levels, linear between (backward only)",
               {},
               [](const Params&) -> std::unique_ptr<Filter> { return std::make_unique<TrilinearFilter>(); }});
  e.push_back({"oiio",
               "OpenImageIO's TextureSystem fed the same derivatives (backward only)",
               {{"mip", "aniso", "MIP mode: aniso or trilinear"},
                {"interp", "smartbicubic", "interpolation: bilinear, bicubic, smartbicubic"},
                {"anisotropic", 32, "maximum anisotropy (probes along the major axis)"}},
               [](const Params& p) -> std::unique_ptr<Filter> {
                 return std::make_unique<OiioTextureFilter>(
                     p.choice("mip", {"aniso", "trilinear"}),
                     p.choice("interp", {"bilinear", "bicubic", "smartbicubic"}),
                     p.integer_in("anisotropic", 1, 1024));
               }});
  e.push_back({"supersample",
               "the reference: n x n stratified samples per pixel through the exact map",
               {{"n", 16, "samples per pixel along each axis"},
                {"pixel", "gaussian", "pixel filter: gaussian (sigma 1/2 px), lanczos3, box"},
                {"recon", "catmull-rom", "texture reconstruction: catmull-rom, lanczos4"},
                {"jitter", true, "jitter each sample inside its stratum (false: stratum centers)"}},
               [](const Params& p) -> std::unique_ptr<Filter> {
                 const std::string pixel = p.choice("pixel", {"gaussian", "lanczos3", "box"});
                 const std::string recon = p.choice("recon", {"catmull-rom", "lanczos4"});
                 return std::make_unique<SupersampleFilter>(
                     p.integer_in("n", 1, 64),
                     pixel == "gaussian"   ? PixelFilter::gaussian
                     : pixel == "lanczos3" ? PixelFilter::lanczos3
                                           : PixelFilter::box,
                     recon == "catmull-rom" ? Reconstruction::catmull_rom : Reconstruction::lanczos4,
                     p.flag("jitter"));
               }});
  // What each filter can do follows from the kernel list: its kernels can also be splatted.
  for (auto& entry : e)
    if (is_kernel_name(entry.name)) entry.tags.push_back("forward");
  return e;
}

Registry<Filter>& registry_instance() {
  static Registry<Filter> registry("filter", entries());
  return registry;
}

}  // namespace

const Registry<Filter>& filter_registry() {
  return registry_instance();
}

void add_registered_filter(RegistryEntry<Filter> entry, const std::string& where) {
  for (const auto& e : registry_instance().entries())
    if (e.name == entry.name && !e.has_tag("registered"))
      usage_error(where, "'{}' is a built-in filter: register the kernel under another name", entry.name);
  registry_instance().add(std::move(entry));
}

std::string filter_table_markdown() {
  return filter_registry().describe_markdown("mappings", [](const RegistryEntry<Filter>& e) {
    return e.has_tag("forward") ? "backward, forward" : "backward";
  });
}

std::unique_ptr<Filter> make_filter(const std::string& spec, const std::string& where) {
  return filter_registry().create(spec, where);
}

}  // namespace splat
