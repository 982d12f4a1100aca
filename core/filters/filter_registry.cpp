#include "core/filters/filter_registry.hpp"

#include <fmt/format.h>

#include "core/filters/kernel_table.hpp"
#include "core/filters/kernels.hpp"
#include "core/filters/oiio_texture.hpp"
#include "core/filters/supersample.hpp"
#include "core/filters/trilinear.hpp"

namespace splat {

namespace {

// Every filter's entry, from its own file, in the order --list-filters shows them.
std::vector<FilterEntry> entries() {
  std::vector<FilterEntry> e = {jsinc_entry(),     jsinc_aniso_entry(), jinc_entry(),       ewa_entry(),
                                gaussian_entry(),  table_entry(),       tent_entry(),       box_entry(),
                                trilinear_entry(), oiio_entry(),        supersample_entry()};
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
  entry.params = {max_footprint_param()};
  entry.tags = {"forward", "registered"};
  auto samples = std::make_shared<const std::vector<double>>(std::move(profile));
  entry.create = [name, samples, radius, shape](const Params& p) -> std::unique_ptr<Filter> {
    const double mf = max_footprint_of(p);
    return make_table_filter(*samples, radius, shape, mf, fmt::format("{}:max_footprint={}", name, mf),
                             p.where());
  };
  add_registered_filter(std::move(entry), where);
}

}  // namespace splat
