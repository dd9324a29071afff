#pragma once
/// @file
/// Writes a cairo RGB24 image surface as an 8-bit RGB PNG with a fast zlib setting (private to
/// the mission library). cairo_surface_write_to_png tries every PNG filter per row at zlib's
/// default level: drawing map.png cost as much as 6 % of a 300 s mission (callgrind).

#include <cairo.h>

#include <filesystem>

namespace ctxsar::mission {

/// The surface must be CAIRO_FORMAT_RGB24 (its pixels flushed). Returns false (errno-style:
/// nothing thrown) when the file cannot be written; the caller names the file in its error.
bool writeRgb24Png(cairo_surface_t* surface, const std::filesystem::path& png);

}  // namespace ctxsar::mission
