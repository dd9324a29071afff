# The live layer (docs/live.md): hot reload, pause/step/resume, the threaded context loop, and
# `ctxsar run --repl` / `--listen` driven through a pseudo-terminal and sockets. Concurrent:
# labelled `concurrent` (run under ThreadSanitizer with `ctest -L concurrent`).
if(TARGET ctxsar_mission)
  ctxsar_test(live_mission_live_test SOURCES mission_live_test.cpp
    LINKS ctxsar::mission nlohmann_json::nlohmann_json LABELS concurrent)
  ctxsar_test(live_process_test SOURCES live_process_test.cpp
    LINKS ctxsar::sim nlohmann_json::nlohmann_json util LABELS concurrent)
  target_compile_definitions(live_process_test PRIVATE CTXSAR_BINARY="$<TARGET_FILE:ctxsar>")
  add_dependencies(live_process_test ctxsar)
endif()
