#pragma once
/// Warnings: what the input lacks that a render can do without, said once on stderr as
/// "splat: WHERE: WHAT" (a material a face names that its library does not hold, a model's
/// texture file that is not there). What cannot be rendered correctly is an InputError instead.

#include <string>

namespace splat {

/// Prints the warning unless the same one was printed before in this process.
void warn(const std::string& where, const std::string& what);

}  // namespace splat
