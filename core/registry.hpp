#pragma once
/// One registry per concept (STYLE.md 2): `{name, one-line help, parameters, create}`, read by the
/// CLI, the scene parser, the studies and the tests alike, so nothing drifts.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "error.hpp"
#include "params.hpp"

namespace splat {

template <typename T>
struct RegistryEntry {
  std::string name;
  std::string help;
  std::vector<ParamInfo> params;
  std::function<std::unique_ptr<T>(const Params&)> create;
  /// Free-form tags ("forward" for kernels that can also be splatted).
  std::vector<std::string> tags;

  bool has_tag(const std::string& tag) const {
    for (const auto& t : tags)
      if (t == tag) return true;
    return false;
  }
};

template <typename T>
class Registry {
 public:
  explicit Registry(std::string concept_name, std::vector<RegistryEntry<T>> entries)
      : m_concept(std::move(concept_name)), m_entries(std::move(entries)) {}

  const std::vector<RegistryEntry<T>>& entries() const { return m_entries; }

  const RegistryEntry<T>& find(const std::string& name, const std::string& where) const {
    for (const auto& e : m_entries)
      if (e.name == name) return e;
    std::vector<std::string> names;
    for (const auto& e : m_entries) names.push_back(e.name);
    usage_error(where, "unknown {} '{}' (valid: {})", m_concept, name, fmt::join(names, ", "));
  }

  /// Parses "name:key=value,..." and creates the object.
  std::unique_ptr<T> create(const std::string& spec_text, const std::string& where) const {
    return create(Spec::parse(spec_text, where));
  }
  std::unique_ptr<T> create(const Spec& spec) const {
    const auto& entry = find(spec.name, spec.where);
    return entry.create(Params(spec, entry.params));
  }

  /// A listing for --list-filters: each entry, its help and its parameters with defaults.
  std::string describe() const {
    std::string s;
    for (const auto& e : m_entries) {
      s += fmt::format("{:<12} {}\n", e.name, e.help);
      for (const auto& p : e.params)
        s += fmt::format("    {:<14} = {:<10} {}\n", p.name,
                         p.default_value.is_string()
                             ? p.default_value.template get<std::string>()
                             : p.default_value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                         p.help);
    }
    return s;
  }

 private:
  std::string m_concept;
  std::vector<RegistryEntry<T>> m_entries;
};

}  // namespace splat
