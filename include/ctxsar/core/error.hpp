#pragma once
/// @file
/// The exception types of ctxsar, split as BehaviorTree.CPP splits them: a LogicError is a
/// programming mistake of the caller (misuse of an API); a RuntimeError is something that went
/// wrong at run time; an InputError is bad input (a file, a snapshot, a command line) and names
/// where it is and what was expected.

#include <stdexcept>
#include <string>

namespace ctxsar {

/// Misuse of an API: a precondition the caller should have met.
class LogicError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

/// A failure at run time that a caller may recover from.
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input: what() is "file:line: message" (or "file: message" when the line is unknown).
class InputError : public RuntimeError {
 public:
  /// @param file  the file that holds the bad input ("" when it is not a file)
  /// @param line  1-based line, or 0 when unknown
  /// @param message  what is wrong and what was expected
  InputError(std::string file, int line, std::string message)
      : RuntimeError(format(file, line, message)),
        file_(std::move(file)),
        line_(line),
        message_(std::move(message)) {}

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  /// The message without the file and line.
  const std::string& message() const noexcept { return message_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& message) {
    std::string out = file;
    // Appended piece by piece: GCC 12 at -O3 reports a false -Wrestrict in ":" + std::string&&
    // (GCC bug 105651) wherever this constructor is inlined.
    if (line > 0) {
      out += ':';
      out += std::to_string(line);
    }
    if (!out.empty()) out += ": ";
    return out + message;
  }
  std::string file_;
  int line_;
  std::string message_;
};

}  // namespace ctxsar
