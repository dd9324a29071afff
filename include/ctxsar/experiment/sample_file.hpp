#pragma once
/// @file
/// Reading a sample for `ctxsar stats`: a text file with one number per line.

#include <cstddef>
#include <filesystem>
#include <vector>

namespace ctxsar::experiment {

/// Reads the numbers of `path`, one per line, in file order. Blank lines (only white space) and
/// lines whose first non-blank character is '#' are skipped; surrounding white space and a
/// trailing '\r' are ignored. A number is a finite decimal floating-point literal as
/// std::from_chars reads it ("8730.68", "-1e3"; no thousands separators).
/// @param min_values  the fewest numbers the file must hold
/// @throws ctxsar::InputError "file: cannot open ..." when the file cannot be read,
///         "file:line: expected a number, got '...'" on any other line, and
///         "file: expected at least <min_values> numbers, got <k>" when it holds too few.
std::vector<double> readSampleFile(const std::filesystem::path& path, std::size_t min_values = 3);

}  // namespace ctxsar::experiment
