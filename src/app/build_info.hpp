#pragma once
// The build of this ctxsar binary (generated at build time by cmake/BuildInfo.cmake).
#include <ctxsar/experiment/provenance.hpp>

namespace ctxsar::app {

/// Version, commit (and whether the tree was modified), build type, compiler and flags.
experiment::BuildInfo buildInfo();

}  // namespace ctxsar::app
