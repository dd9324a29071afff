# The mission: the S loop and the context loop over the simulator (docs/mission.md).
# cairo draws the mission's pictures (map.png, the parameter timeline); it stays private.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# libpng writes them (png_writer.cpp: a faster setting than cairo's own PNG writer).
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
# fontconfig: only to release its process-wide caches at exit (sans_font.hpp).
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
ctxsar_library(mission
  SOURCES
    snapshot_builder.cpp
    live_context_source.cpp
    module_params.cpp
    victim_manager.cpp
    mission.cpp
    mission_control.cpp
    rule_watcher.cpp
    map_picture.cpp
    parameter_timeline.cpp
    png_writer.cpp
  PUBLIC_LINKS ctxsar::context ctxsar::robot ctxsar::sim ctxsar::world ctxsar::core
  PRIVATE_LINKS nlohmann_json::nlohmann_json PkgConfig::CAIRO PkgConfig::LIBPNG PkgConfig::FONTCONFIG)
