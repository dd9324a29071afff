#pragma once
/// @file
/// Writing JSON text directly, byte for byte as nlohmann::json's dump() writes the same values:
/// the snapshot lines and decision records are written field by field instead of being built as
/// a tree and then dumped (building and dumping the trees took nine tenths of the cycle
/// records' instructions; docs/performance.md, "Five more exact cuts").

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace ctxsar::context::json_text {

/// A double as dump() writes it: nlohmann's own shortest round-trip digits (Grisu2), "x.0" for
/// integral values, "-0.0", and null for NaN and infinities.
void appendNumber(std::string& out, double value);
/// An integer in decimal.
void appendNumber(std::string& out, std::int64_t value);
inline void appendNumber(std::string& out, int value) {
  appendNumber(out, static_cast<std::int64_t>(value));
}
/// An optional number: the number, or null when it is empty.
inline void appendNumber(std::string& out, const std::optional<double>& value) {
  if (value)
    appendNumber(out, *value);
  else
    out += "null";
}
/// A string, quoted and escaped as dump() does it (UTF-8 kept; invalid UTF-8 throws
/// nlohmann's type_error, as dump() would).
void appendString(std::string& out, std::string_view s);
inline void appendBool(std::string& out, bool b) { out += b ? "true" : "false"; }
/// `"key":` (a key is a string).
inline void appendKey(std::string& out, std::string_view key) {
  appendString(out, key);
  out += ':';
}

}  // namespace ctxsar::context::json_text
