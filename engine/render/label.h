#pragma once
// A built-in 5x7 bitmap font for the snapshot label (time and run name), drawn into the
// finished image on the CPU, so it is exact and deterministic. Letters are drawn in capitals;
// characters without a glyph become a blank.
#include <string>

#include "render/renderer.h"

namespace clampsim::render {

// Dark text on a light box, top-left corner at (x, y) px, each font pixel scale x scale px.
void DrawLabel(const std::string& text, int x, int y, int scale, Image* image);

}  // namespace clampsim::render
