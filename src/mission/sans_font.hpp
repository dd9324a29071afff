#pragma once
/// @file
/// The font of every picture's text (private to the layers that draw: mission, experiment).
///
/// cairo's text API keeps fontconfig's configuration and cairo's font caches for the whole life
/// of the process. The first call registers an exit handler that releases them
/// (cairo_debug_reset_static_data, then FcFini), so that a leak checker (the ASan stage,
/// docs/reliability.md) sees a clean exit instead of ~1 kB of fontconfig blocks in every
/// process that drew text. Nothing may draw text while the process exits.

#include <cairo.h>
#include <fontconfig/fontconfig.h>

#include <cstdlib>
#include <mutex>

namespace ctxsar::mission {

/// Selects the sans-serif face at `size` (user-space units: pixels on an image surface) on `cr`.
/// Thread-safe.
inline void selectSansFont(cairo_t* cr, double size, bool bold = false) {
  static std::once_flag release_at_exit;
  std::call_once(release_at_exit, [] {
    // atexit fails only when its table is full: the caches then live until the end, as before.
    (void)std::atexit([] {
      cairo_debug_reset_static_data();
      FcFini();
    });
  });
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

}  // namespace ctxsar::mission
