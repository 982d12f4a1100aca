#pragma once
/// One registry per concept (STYLE.md 2): `{name, one-line help, parameters, create}`, read by the
/// CLI, the scene parser, the studies and the tests alike, so nothing drifts.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/params.hpp"
#include "core/base/suggest.hpp"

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
  /// Adds an entry, or replaces the one of its name.
  void add(RegistryEntry<T> entry) {
    for (auto& e : m_entries)
      if (e.name == entry.name) {
        e = std::move(entry);
        return;
      }
    m_entries.push_back(std::move(entry));
  }

  const RegistryEntry<T>& find(const std::string& name, const std::string& where) const {
    for (const auto& e : m_entries)
      if (e.name == name) return e;
    std::vector<std::string> names;
    for (const auto& e : m_entries) names.push_back(e.name);
    usage_error(where, "unknown {} '{}'{} (valid: {})", m_concept, name, did_you_mean(name, names),
                fmt::join(names, ", "));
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
        s += fmt::format("    {:<14} = {:<10} {}\n", p.name, default_text(p), p.help);
    }
    return s;
  }

  /// The same as a Markdown table, one row an entry, with `tag_column(entry)` as its second
  /// column (docs/filters.md holds this table, and a test checks that it still does).
  template <class F>
  std::string describe_markdown(const std::string& tag_header, F&& tag_column) const {
    std::string s =
        fmt::format("| name | {} | what it is | parameters (defaults) |\n|---|---|---|---|\n", tag_header);
    for (const auto& e : m_entries) {
      std::string params;
      for (const auto& p : e.params)
        params +=
            fmt::format("{}`{}={}`: {}", params.empty() ? "" : "; ", p.name, default_text(p), cell(p.help));
      s += fmt::format("| `{}` | {} | {} | {} |\n", e.name, tag_column(e), cell(e.help),
                       params.empty() ? "-" : params);
    }
    return s;
  }

 private:
  // Text in a Markdown table's cell: its bars escaped.
  static std::string cell(const std::string& text) {
    std::string s;
    for (char c : text) s += c == '|' ? std::string("\\|") : std::string(1, c);
    return s;
  }
  static std::string default_text(const ParamInfo& p) {
    return p.default_value.is_string()
               ? p.default_value.template get<std::string>()
               : p.default_value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }

  std::string m_concept;
  std::vector<RegistryEntry<T>> m_entries;
};

}  // namespace splat
