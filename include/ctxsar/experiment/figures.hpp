#pragma once
/// @file
/// The experiment's figures, drawn with cairo into PNG files (the analogs of the paper's Fig. 3
/// and more). Cairo stays in the implementation. Each function is thread-safe (it owns its
/// surface) and throws ctxsar::InputError naming the file when the PNG cannot be written or read.

#include <ctxsar/experiment/report.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ctxsar::experiment {

/// Box plots (median, quartiles, whiskers to the farthest value within 1.5 IQR, outliers as dots)
/// of `sample_label`'s values for the two systems: the paper's Fig. 3 analog. A system with no
/// values is drawn as an empty slot.
void drawBoxPlots(const std::vector<double>& context, const std::vector<double>& context_free,
                  const std::string& sample_label, const std::filesystem::path& png);

/// Each system's values as dots on the area axis, with the normal density of the sample's mean
/// and standard deviation (drawn when a sample has at least 2 values and some spread).
void drawNormalFits(const std::vector<double>& context, const std::vector<double>& context_free,
                    const std::string& sample_label, const std::filesystem::path& png);

/// Explored area over time (explored_timeline) for every run of both systems, one colour per
/// system; a run that ended in an unsolvable stall is drawn dashed with a cross at its time to
/// live.
void drawTimelines(const ExperimentData& data, const std::filesystem::path& png);

/// One dot per world at its mean per-seed difference C - NC of the primary outcome, worlds in
/// order of that difference, with the zero line and the mean over worlds: how the effect varies
/// between worlds.
void drawWorldEffects(const std::vector<WorldRow>& rows, const std::string& sample_label,
                      const std::filesystem::path& png);

/// One row of the robustness study's tornado plot: a constant, and the area effect (relative,
/// (C − NC) / NC) with the constant scaled up and down, each with its 95 % interval.
struct TornadoRow {
  std::string label;
  std::optional<double> up, down;
  std::optional<std::pair<double, double>> up_ci, down_ci;
};

/// The tornado plot: a row per constant, ordered by its largest distance from the documented
/// constants' effect (`documented`, a vertical line), the effect at × F and / F as dots with their
/// intervals, and the zero line.
void drawTornado(const std::vector<TornadoRow>& rows, const std::optional<double>& documented,
                 const std::string& factor, const std::filesystem::path& png);

/// The two PNG maps side by side, scaled to the same height, with a caption over each.
/// @throws ctxsar::InputError when a map cannot be read as PNG or the output cannot be written.
void drawMapsSideBySide(const std::filesystem::path& left_png, const std::string& left_caption,
                        const std::filesystem::path& right_png, const std::string& right_caption,
                        const std::filesystem::path& png);

}  // namespace ctxsar::experiment
