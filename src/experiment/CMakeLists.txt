# The experiment layer: statistics of the paper's experiment (Lilliefors, Grubbs, Welch).
# Boost.Math and Boost.Random are header-only; nlohmann_json is public because stats_json.hpp
# includes it.
ctxsar_library(experiment
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/stats.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/stats_json.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/sample_file.cpp
  PUBLIC_LINKS ctxsar::core nlohmann_json::nlohmann_json
  PRIVATE_LINKS Boost::boost)
