#pragma once
/// Errors caused by the user's input, as opposed to broken invariants (those are assertions).
/// Each carries the place it came from (a file and a JSON pointer, a file and a line, or a
/// command-line option) and is printed by `main` as one line: "WHERE: WHAT".

#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace splat {

/// Bad input data: a file that is missing or malformed, a value out of range. Exit code 1.
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what), m_where(std::move(where)) {}
  const std::string& where() const { return m_where; }

 private:
  std::string m_where;
};

/// Bad use of the tool: an unknown option, name or parameter. Exit code 2.
class UsageError : public InputError {
 public:
  using InputError::InputError;
};

template <typename... Args>
[[noreturn]] void input_error(const std::string& where, fmt::format_string<Args...> f, Args&&... args) {
  throw InputError(where, fmt::format(f, std::forward<Args>(args)...));
}

template <typename... Args>
[[noreturn]] void usage_error(const std::string& where, fmt::format_string<Args...> f, Args&&... args) {
  throw UsageError(where, fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace splat
