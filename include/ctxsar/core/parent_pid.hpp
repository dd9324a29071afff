#pragma once
/// @file
/// How a `ctxsar run` started by an experiment knows to die with it (docs/experiments.md, "How
/// the missions run"): the experiment starts each child with this environment variable set to
/// its own pid (experiment/mission_runner.cpp), and the child asks the kernel to kill it when
/// that process dies (PR_SET_PDEATHSIG, src/app/main.cpp).

namespace ctxsar {

inline constexpr const char* kParentPidVariable = "CTXSAR_PARENT_PID";

}  // namespace ctxsar
