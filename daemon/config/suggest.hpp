// "Did you mean": the known key nearest to a misspelt one. Internal to daemon/config.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

namespace plans::config::detail {

// Optimal string alignment distance (insertions, deletions, substitutions and transpositions of
// neighbours each cost 1), ignoring ASCII case.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate nearest to word, if it is near enough to be a plausible typo: at most a third of
// the longer word's length (and at least 1) edits away. Ties go to the earlier candidate.
std::optional<std::string_view> closest(std::string_view word,
                                        std::span<const std::string_view> candidates);

}  // namespace plans::config::detail
