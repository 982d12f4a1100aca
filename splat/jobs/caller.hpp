#pragma once
/// Who made a request: its errors name an option as that caller spells it, `--splat-support` on
/// the command line, `splat_support` in Python, so one job serves both with the right message.

#include <string>
#include <string_view>

namespace splat {

enum class Caller { command_line, python };

/// `name` in the command line's spelling without its dashes ("splat-support"), as `caller`
/// spells it: "--splat-support" or "splat_support".
std::string option_name(Caller caller, std::string_view name);

}  // namespace splat
