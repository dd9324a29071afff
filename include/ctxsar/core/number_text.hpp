#pragma once
/// @file
/// Numbers as text that reads back exactly, for settings shown to people and passed on.

#include <charconv>
#include <map>
#include <string>

namespace ctxsar {

/// The shortest text that parses back to exactly `v` ("0.1", "181", "3.14159265").
inline std::string shortestNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// "k1=v1 k2=v2", keys in order, values as shortestNumber(); "" for an empty map.
inline std::string keyValuesText(const std::map<std::string, double>& values) {
  std::string out;
  for (const auto& [key, v] : values) {
    if (!out.empty()) out += ' ';
    out += key;
    out += '=';
    out += shortestNumber(v);
  }
  return out;
}

}  // namespace ctxsar
