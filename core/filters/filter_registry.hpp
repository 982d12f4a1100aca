#pragma once
/// The one registry of filters (STYLE.md 2), read by `--filter`, `--list-filters`, the scene
/// parser, the studies and the tests. Entries tagged "forward" are texture-space kernels that the
/// forward renderer can also splat.

#include <memory>
#include <string>

#include "core/base/registry.hpp"
#include "core/filters/filter.hpp"
#include "core/filters/kernel_table.hpp"

namespace splat {

const Registry<Filter>& filter_registry();

/// The registry as the Markdown table of docs/filters.md (`splat --filter-table`), with the
/// mappings each filter supports: both for the kernels of core/filters/kernels.hpp.
std::string filter_table_markdown();

/// Adds a filter made at run time (a registered table kernel): replaces an earlier one of the same
/// name, refuses a built-in one's (UsageError naming `where`).
void add_registered_filter(RegistryEntry<Filter> entry, const std::string& where);

/// Adds `name` to the filter registry as the table kernel of `profile`, usable by name in every
/// mapping, study and sweep (`name:max_footprint=...`). A built-in filter's name is refused; a
/// kernel registered again under the same name is replaced. Register before rendering: the
/// registry is not locked against renders running at the same time.
void register_table_kernel(const std::string& name, std::vector<double> profile, double radius,
                           TableShape shape, const std::string& where);

/// Parses a SPEC such as "jsinc:radius=3,window=lanczos" and creates the filter.
std::unique_ptr<Filter> make_filter(const std::string& spec, const std::string& where);

}  // namespace splat
