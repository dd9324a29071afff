#pragma once
// Small helpers shared by the tests of bad input.

#include <ctxsar/core/error.hpp>

#include <gtest/gtest.h>

#include <string>

namespace ctxsar::testing {

/// Runs f and returns the InputError it throws; records a test failure when it throws none.
template <typename F>
InputError inputError(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError";
  return InputError("", 0, "none");
}

inline bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

}  // namespace ctxsar::testing
