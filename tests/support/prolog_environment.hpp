#pragma once
// The one PrologRuntime of a test binary (libswipl cannot start twice in a process), created
// by a gtest Environment before the first test.

#include <ctxsar/context/prolog_runtime.hpp>

#include <gtest/gtest.h>

#include <memory>

namespace ctxsar::testing {

class PrologEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    context::PrologRuntimeOptions options;
    options.prolog_dir = CTXSAR_SOURCE_DIR "/prolog";
    runtime_ = std::make_unique<context::PrologRuntime>(options);
  }
  static context::PrologRuntime& runtime() { return *runtime_; }

 private:
  static inline std::unique_ptr<context::PrologRuntime> runtime_;
};

}  // namespace ctxsar::testing
