#pragma once
/// "Did you mean": the choice nearest a misspelt word, for the one-line errors of unknown names
/// (subcommands, options, filters, parameters, scene keys and values).

#include <string>
#include <string_view>
#include <vector>

namespace splat {

/// The optimal string alignment distance (Levenshtein with adjacent transpositions), case-blind.
int edit_distance(std::string_view a, std::string_view b);

/// ", did you mean 'NEAREST'?" when one choice is within a third of the word's length in edits
/// (at least one edit) and nearer than any other; ", did you mean 'A' or 'B'?" when two are as
/// near; else "".
std::string did_you_mean(std::string_view word, const std::vector<std::string>& choices);

}  // namespace splat
