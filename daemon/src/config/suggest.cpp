#include "suggest.hpp"

#include <algorithm>
#include <vector>

namespace proprio::daemon::config_detail {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitute});
      diagonal = above;
    }
  }
  return row[b.size()];
}

namespace {
std::string_view strip_section(std::string_view typed, std::string_view section) {
  if (!section.empty() && typed.size() > section.size() + 1 && typed.starts_with(section) &&
      (typed[section.size()] == '_' || typed[section.size()] == '.')) {
    return typed.substr(section.size() + 1);
  }
  return typed;
}
}  // namespace

std::string closest_key(std::string_view typed, std::string_view section,
                        std::span<const std::string_view> candidates) {
  const std::string_view core = strip_section(typed, section);
  std::string_view best;
  std::size_t best_score = static_cast<std::size_t>(-1);
  for (const std::string_view candidate : candidates) {
    std::size_t score = std::min(edit_distance(typed, candidate), edit_distance(core, candidate));
    // A truncated key ("rat" for "rate_hz") is a typo too, not a different word.
    if (core.size() >= 3 && candidate.starts_with(core)) score = std::min<std::size_t>(score, 1);
    if (score < best_score) {
      best_score = score;
      best = candidate;
    }
  }
  // Accept at most one edit per three characters (and at least two), like most CLIs do.
  const std::size_t limit = std::max<std::size_t>(2, typed.size() / 3);
  return best_score <= limit ? std::string(best) : std::string();
}

}  // namespace proprio::daemon::config_detail
