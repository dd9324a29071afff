# The context layer: snapshots, the schema and Tc/d, and R (src/context/prolog/, the only
# code that includes SWI-Prolog.h).
ctxsar_library(context
  SOURCES
    snapshot.cpp
    snapshot_json.cpp
    json_text.cpp
    schema.cpp
    prolog/foreign.cpp
    prolog/prolog_runtime.cpp
    prolog/reasoner.cpp
    prolog/prolog_shell.cpp
    replay.cpp
  PUBLIC_LINKS ctxsar::world ctxsar::core
  PRIVATE_LINKS swipl::libswipl nlohmann_json::nlohmann_json)
target_compile_definitions(ctxsar_context PRIVATE
  CTXSAR_SOURCE_PROLOG_DIR="${CTXSAR_SOURCE_PROLOG_DIR}"
  CTXSAR_INSTALL_PROLOG_DIR="${CTXSAR_INSTALL_PROLOG_DIR}")
find_package(Threads REQUIRED)
target_link_libraries(ctxsar_context PRIVATE Threads::Threads)
