#pragma once
// A small bitmap font embedded in the source (no font files, no font library): printable ASCII in
// 5 x 8 pixel glyphs (row 6 is the baseline, row 7 holds descenders), drawn on a 6 x 10 cell and
// scaled by whole pixels. Characters outside printable ASCII draw as '?'.

#include <string_view>

#include "renders/image.h"

namespace lama::render {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 8;
inline constexpr int kCellWidth = 6;    // glyph plus one column of spacing
inline constexpr int kCellHeight = 10;  // glyph plus two rows of line spacing

// Whether the glyph of `c` has ink at column x (0-4), row y (0-7).
bool GlyphPixel(char c, int x, int y);

// Width and height in pixels of one line of `text` at `scale`.
int TextWidth(std::string_view text, int scale);
inline int LineHeight(int scale) { return kCellHeight * scale; }

// Draws one line of text with its cell's top-left corner at (x, y); pixels outside the image are
// skipped. With `shadow`, a dark copy one scaled pixel down and right keeps light text readable on
// light backgrounds.
void DrawText(Image* image, int x, int y, std::string_view text, int scale, Rgba color,
              bool shadow = false);

}  // namespace lama::render
