# The experiment layer: statistics of the paper's experiment (Lilliefors, Grubbs, Welch) and the
# paired statistics of common seeds (paired t, Wilcoxon, bootstrap intervals, power, Holm).
# Boost.Math and Boost.Random are header-only; nlohmann_json is public because stats_json.hpp
# includes it.
ctxsar_library(experiment
  SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/stats.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/stats_json.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/paired.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/sample_file.cpp
  PUBLIC_LINKS ctxsar::core nlohmann_json::nlohmann_json
  PRIVATE_LINKS Boost::boost)

# Running an experiment and writing its outputs (campaign.hpp, report.hpp, figures.hpp). A
# separate target, not exported: it draws with cairo (a private dependency that a robot project
# using find_package(ctxsar) should not need) and runs the ctxsar binary.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the files a result read (provenance.cpp)
add_library(ctxsar_experiment_campaign STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/campaign.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mission_runner.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/sweep.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/condition_table.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/equivalence.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/robustness.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/report.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/figures.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/provenance.cpp)
add_library(ctxsar::experiment_campaign ALIAS ctxsar_experiment_campaign)
target_link_libraries(ctxsar_experiment_campaign PUBLIC ctxsar::experiment
  PRIVATE ctxsar::sim PkgConfig::CAIRO PkgConfig::FONTCONFIG OpenSSL::Crypto)
# The font helper shared with the mission's pictures (src/mission/sans_font.hpp).
target_include_directories(ctxsar_experiment_campaign PRIVATE ${PROJECT_SOURCE_DIR}/src)
ctxsar_target_defaults(ctxsar_experiment_campaign)
