// "did you mean ...?" for misspelt configuration keys.
#pragma once

#include <span>
#include <string>
#include <string_view>

namespace proprio::daemon::config_detail {

// Levenshtein distance (insert/delete/substitute cost 1). Total for any input.
[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate a person most likely meant by `typed`, or "" when none is close.
// `section` lets "solver_rat" in [solver] be read as "rat" (the section name repeated).
[[nodiscard]] std::string closest_key(std::string_view typed, std::string_view section,
                                      std::span<const std::string_view> candidates);

}  // namespace proprio::daemon::config_detail
