#include <ctxsar/context/json_text.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <charconv>
#include <cmath>

namespace ctxsar::context::json_text {

void appendNumber(std::string& out, double value) {
  if (!std::isfinite(value)) {
    out += "null";
    return;
  }
  // The very routine nlohmann's serializer calls for a double (serializer::dump_float), into a
  // buffer of the serializer's size.
  std::array<char, 64> buffer;
  const char* end = nlohmann::detail::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), static_cast<std::size_t>(end - buffer.data()));
}

void appendNumber(std::string& out, std::int64_t value) {
  std::array<char, 24> buffer;
  const auto r = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out.append(buffer.data(), static_cast<std::size_t>(r.ptr - buffer.data()));
}

void appendString(std::string& out, std::string_view s) {
  // Printable ASCII but the quote and the backslash is written as it is; anything else (control
  // characters, UTF-8) goes through nlohmann's escaping and validation.
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c > 0x7f || c == '"' || c == '\\') {
      out += nlohmann::json(std::string(s)).dump();
      return;
    }
  }
  out += '"';
  out += s;
  out += '"';
}

}  // namespace ctxsar::context::json_text
