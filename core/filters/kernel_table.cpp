#include "core/filters/kernel_table.hpp"

#include <fstream>
#include <sstream>

#include "core/filters/kernel_filter.hpp"
#include "core/filters/kernel_jsinc.hpp"

namespace splat {

TableShape parse_table_shape(const std::string& name, const std::string& where) {
  if (name == "separable") return TableShape::separable;
  if (name == "radial") return TableShape::radial;
  usage_error(where, "unknown kernel shape '{}' (valid: separable, radial)", name);
}

std::vector<double> read_profile_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) input_error(path, "cannot read the kernel profile");
  std::vector<double> samples;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream ss(line);
    std::string first;
    if (!(ss >> first) || first[0] == '#') continue;
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(first, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    std::string rest;
    if (used != first.size() || (ss >> rest))
      input_error(fmt::format("{}:{}", path, n), "expected one number, got '{}'", line);
    samples.push_back(v);
  }
  return samples;
}

std::vector<double> lanczos_profile(double radius) {
  const int n = static_cast<int>(std::ceil(1024 * radius)) + 1;
  std::vector<double> samples(n);
  for (int i = 0; i < n; ++i) {
    const double x = radius * i / (n - 1);
    samples[i] = sinc(x) * sinc(x / radius);
  }
  return samples;
}

std::unique_ptr<Filter> make_table_filter(std::vector<double> profile, double radius, TableShape shape,
                                          double max_footprint, const std::string& description,
                                          const std::string& where) {
  auto table =
      std::make_shared<const KernelTable>(std::move(profile), radius, shape == TableShape::radial, where);
  if (shape == TableShape::radial)
    return std::make_unique<KernelFilter<RadialTableKernel>>(description, RadialTableKernel{table},
                                                             max_footprint);
  // The separable table is jsinc with another profile: the same kernel type, so the same batched paths.
  return std::make_unique<KernelFilter<JsincKernel>>(description, JsincKernel{table, FootprintRule::rows},
                                                     max_footprint);
}

FilterEntry table_entry() {
  return {
      "table",
      "a kernel given by its profile's samples in a file, scaled by J as jsinc (separable) or jsinc-aniso's "
      "axes (radial)",
      {{"file", "", "the profile: one sample a line, uniform on [0, radius] texels at footprint 1"},
       {"radius", 3.0, "the profile's support in texels (its last sample sits there)"},
       {"shape", "separable",
        "separable (k(ds) k(dt), as jsinc) or radial (k(|du|) in the footprint's frame)"},
       max_footprint_param()},
      [](const Params& p) -> std::unique_ptr<Filter> {
        const std::string file = p.text("file");
        const double radius = p.number_in("radius", 0.5, 16);
        const std::string shape = p.choice("shape", {"separable", "radial"});
        const std::string d = fmt::format("{}:file={},radius={},shape={},max_footprint={}",
                                          RadialTableKernel::name, file, radius, shape, max_footprint_of(p));
        return make_table_filter(file.empty() ? lanczos_profile(radius) : read_profile_file(file), radius,
                                 parse_table_shape(shape, p.where()), max_footprint_of(p), d,
                                 file.empty() ? p.where() : p.where() + ": " + file);
      }};
}

}  // namespace splat
