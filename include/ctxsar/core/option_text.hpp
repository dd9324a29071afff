#pragma once
/// @file
/// Named options set from the command line as KEY=VALUE (`ctxsar run --sim laser_beams=181`,
/// `--robot navigator.stall_recovery=0`): splitting, reading the number, and the closest known key
/// for "did you mean". Each option set keeps its own table of keys and its own messages.

#include <ctxsar/core/error.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ctxsar {

/// Levenshtein distance between two keys.
inline std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// The known key closest to `key` within 3 edits, or nothing.
template <class Keys>
std::optional<std::string> nearestKey(std::string_view key, const Keys& keys) {
  std::optional<std::string> nearest;
  std::size_t best = std::numeric_limits<std::size_t>::max();
  for (const auto& k : keys) {
    const std::size_t d = editDistance(key, k);
    if (d < best) best = d, nearest = std::string(k);
  }
  if (best > 3) return std::nullopt;
  return nearest;
}

/// "KEY=VALUE" split at the first '='; nothing when either side is empty or there is no '='.
inline std::optional<std::pair<std::string_view, std::string_view>> splitKeyValue(
    std::string_view text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0 || eq + 1 == text.size()) return std::nullopt;
  return std::pair{text.substr(0, eq), text.substr(eq + 1)};
}

/// The whole of `value` as a finite number, or as a whole number in int's range when `integer`;
/// nothing otherwise.
inline std::optional<double> parseOptionNumber(std::string_view value, bool integer) {
  const char* const end = value.data() + value.size();
  if (integer) {
    long long n = 0;
    const auto r = std::from_chars(value.data(), end, n);
    if (r.ec != std::errc() || r.ptr != end || n < std::numeric_limits<int>::min() ||
        n > std::numeric_limits<int>::max())
      return std::nullopt;
    return static_cast<double>(n);
  }
  double v = 0.0;
  const auto r = std::from_chars(value.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace ctxsar
