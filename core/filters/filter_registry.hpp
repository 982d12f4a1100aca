#pragma once
/// The one registry of filters (STYLE.md 2), read by `--filter`, `--list-filters`, the scene
/// parser, the studies and the tests. Entries tagged "forward" are texture-space kernels that the
/// forward renderer can also splat.

#include <memory>
#include <string>

#include "core/base/registry.hpp"
#include "core/filters/filter.hpp"

namespace splat {

const Registry<Filter>& filter_registry();

/// The registry as the Markdown table of docs/filters.md (`splat --filter-table`), with the
/// mappings each filter supports: both for the kernels of core/filters/kernels.hpp.
std::string filter_table_markdown();

/// Adds a filter made at run time (a registered table kernel): replaces an earlier one of the same
/// name, refuses a built-in one's (UsageError naming `where`).
void add_registered_filter(RegistryEntry<Filter> entry, const std::string& where);

/// Parses a SPEC such as "jsinc:radius=3,window=lanczos" and creates the filter.
std::unique_ptr<Filter> make_filter(const std::string& spec, const std::string& where);

}  // namespace splat
