#include "core/filters/kernel_table.hpp"

#include <fstream>
#include <sstream>

#include "core/filters/filter_registry.hpp"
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

void register_table_kernel(const std::string& name, std::vector<double> profile, double radius,
                           TableShape shape, const std::string& where) {
  if (name.empty() || name.find_first_of(":,= ") != std::string::npos)
    usage_error(where, "kernel name '{}' must be non-empty without ':', ',', '=' or spaces", name);
  // Checked now, so a bad profile fails here rather than at its first use.
  (void)KernelTable(profile, radius, shape == TableShape::radial, where);
  RegistryEntry<Filter> entry;
  entry.name = name;
  entry.help = fmt::format("a registered {} table kernel, radius {}",
                           shape == TableShape::radial ? "radial" : "separable", radius);
  entry.params = {
      {"max_footprint", 16.0, "texels per axis filtered exactly; wider footprints use a pyramid level"}};
  entry.tags = {"forward", "registered"};
  auto samples = std::make_shared<const std::vector<double>>(std::move(profile));
  entry.create = [name, samples, radius, shape](const Params& p) -> std::unique_ptr<Filter> {
    const double mf = p.number_in("max_footprint", 1, 1e6);
    return make_table_filter(*samples, radius, shape, mf, fmt::format("{}:max_footprint={}", name, mf),
                             p.where());
  };
  add_registered_filter(std::move(entry), where);
}

}  // namespace splat
