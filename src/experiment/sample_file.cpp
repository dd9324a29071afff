#include <ctxsar/experiment/sample_file.hpp>

#include <ctxsar/core/error.hpp>

#include <charconv>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>

namespace ctxsar::experiment {
namespace {

std::string_view trim(std::string_view s) {
  constexpr std::string_view kBlank = " \t\r\n\v\f";
  const auto first = s.find_first_not_of(kBlank);
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(kBlank);
  return s.substr(first, last - first + 1);
}

}  // namespace

std::vector<double> readSampleFile(const std::filesystem::path& path, std::size_t min_values) {
  const std::string file = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(file, 0, "cannot open: is a directory, expected a file of numbers");
  }
  std::ifstream in(path);
  if (!in) throw InputError(file, 0, "cannot open: expected a readable file of numbers");

  std::vector<double> values;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string_view text = trim(line);
    if (text.empty() || text.front() == '#') continue;
    // from_chars does not take a leading '+'; accept it as people write it (but not "+-1").
    const bool plus = text.front() == '+';
    const std::string_view digits = plus ? text.substr(1) : text;
    double value = 0.0;
    const auto [end, err] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    const bool whole = err == std::errc() && end == digits.data() + digits.size();
    if (!whole || !std::isfinite(value) || (plus && (digits.empty() || digits.front() == '-'))) {
      throw InputError(file, line_number, "expected a number, got '" + std::string(text) + "'");
    }
    values.push_back(value);
  }
  if (in.bad()) throw InputError(file, line_number, "read error");
  if (values.size() < min_values) {
    throw InputError(file, 0,
                     "expected at least " + std::to_string(min_values) + " numbers, got " +
                         std::to_string(values.size()));
  }
  return values;
}

}  // namespace ctxsar::experiment
