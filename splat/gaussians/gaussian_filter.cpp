#include "splat/gaussians/gaussian_filter.hpp"

#include <fmt/format.h>

namespace splat {

namespace {

ParamInfo variance_param(double v) {
  return {"variance", v, "px^2 added to each projected covariance (S' + v I)"};
}

// A dilation of `default_variance`, compensated or not.
RegistryEntry<GaussianFilter> dilation(const char* name, const char* help, double default_variance,
                                       bool compensate, bool filter_3d = false) {
  return {name, help, {variance_param(default_variance)}, [name, compensate, filter_3d](const Params& p) {
            auto f = std::make_unique<GaussianFilter>();
            f->kind = GaussianFilterKind::dilate;
            f->variance = p.number_in("variance", 0, 100);
            f->compensate = compensate;
            f->filter_3d = filter_3d;
            f->spec = fmt::format("{}:variance={}", name, f->variance);
            return f;
          }};
}

std::vector<RegistryEntry<GaussianFilter>> entries() {
  std::vector<RegistryEntry<GaussianFilter>> e;
  e.push_back(dilation("dilate", "3DGS: S' + v I, opacity unchanged", 0.3, false));
  e.push_back(dilation(
      "compensated", "gsplat antialiased: S' + v I, opacity times sqrt(det S' / det(S' + v I))", 0.3, true));
  e.push_back(
      dilation("mip",
               "Mip-Splatting: its 2D filter, S' + v I, compensated; its 3D filter where a file has one "
               "(filter_3D)",
               0.1, true, true));
  e.push_back({"ewa", "Zwicker et al.'s EWA: a unit-variance low-pass, compensated", {}, [](const Params&) {
                 return std::make_unique<GaussianFilter>(
                     GaussianFilter{GaussianFilterKind::dilate, 1.0, true, "ewa"});
               }});
  e.push_back({"analytic",
               "Analytic-Splatting: each Gaussian integrated over the pixel's square",
               {},
               [](const Params&) {
                 return std::make_unique<GaussianFilter>(
                     GaussianFilter{GaussianFilterKind::analytic, 0, false, "analytic"});
               }});
  e.push_back({"jacobian",
               "the paper's: each pixel's ray followed exactly, its preimage (v A^-1 A^-T) convolved in, "
               "compensated",
               {{"variance", 1.0 / 12, "px^2: the pixel's variance (1/12: a box pixel)"}},
               [](const Params& p) {
                 auto f = std::make_unique<GaussianFilter>();
                 f->kind = GaussianFilterKind::jacobian;
                 f->variance = p.number_in("variance", 0, 100);
                 f->compensate = true;
                 f->spec = fmt::format("jacobian:variance={}", f->variance);
                 return f;
               }});
  e.push_back(
      {"none", "the Gaussians as they are: no screen-space filter (the reference's)", {}, [](const Params&) {
         return std::make_unique<GaussianFilter>(GaussianFilter{GaussianFilterKind::none, 0, false, "none"});
       }});
  return e;
}

}  // namespace

const Registry<GaussianFilter>& gaussian_filter_registry() {
  static const Registry<GaussianFilter> registry("Gaussian filter", entries());
  return registry;
}

GaussianFilter parse_gaussian_filter(const std::string& spec, const std::string& where) {
  return *gaussian_filter_registry().create(spec, where);
}

}  // namespace splat
