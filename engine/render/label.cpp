#include "render/label.h"

#include <algorithm>
#include <cctype>
#include <map>

namespace clampsim::render {
namespace {

// Rows top to bottom, 5 columns each, '#' set.
const std::map<char, const char*>& Glyphs() {
  static const std::map<char, const char*> g = {
      {'0', " ### #   ##  ### # ###  ##   # ### "}, {'1', "  #   ##    #    #    #    #   ### "},
      {'2', " ### #   #    #   #   #   #   #####"}, {'3', "#####   #   #     #     ##   # ### "},
      {'4', "   #   ##  # # #  # #####   #    # "}, {'5', "######    ####     #    ##   # ### "},
      {'6', "  ##  #   #    #### #   ##   # ### "}, {'7', "#####    #   #   #   #    #    #   "},
      {'8', " ### #   ##   # ### #   ##   # ### "}, {'9', " ### #   ##   # ####    #   #  ##  "},
      {'A', " ### #   ##   #######   ##   ##   #"}, {'B', "#### #   ##   ##### #   ##   ##### "},
      {'C', " ### #   ##    #    #    #   # ### "}, {'D', "#### #   ##   ##   ##   ##   ##### "},
      {'E', "######    #    #### #    #    #####"}, {'F', "######    #    #### #    #    #    "},
      {'G', " ### #   ##    # ####   ##   # ####"}, {'H', "#   ##   ##   #######   ##   ##   #"},
      {'I', " ###   #    #    #    #    #   ### "}, {'J', "  ###   #    #    #    # #  #  ##  "},
      {'K', "#   ##  # # #  ##   # #  #  # #   #"}, {'L', "#    #    #    #    #    #    #####"},
      {'M', "#   ### ### # ## # ##   ##   ##   #"}, {'N', "#   ###  ## # ##  ###   ##   ##   #"},
      {'O', " ### #   ##   ##   ##   ##   # ### "}, {'P', "#### #   ##   ##### #    #    #    "},
      {'Q', " ### #   ##   ##   ## # ##  #  ## #"}, {'R', "#### #   ##   ##### # #  #  # #   #"},
      {'S', " #####    #     ###     #    ##### "}, {'T', "#####  #    #    #    #    #    #  "},
      {'U', "#   ##   ##   ##   ##   ##   # ### "}, {'V', "#   ##   ##   ##   ##   # # #   #  "},
      {'W', "#   ##   ##   ## # ## # ## # # # # "}, {'X', "#   ##   # # #   #   # # #   ##   #"},
      {'Y', "#   ##   # # #   #    #    #    #  "}, {'Z', "#####    #   #   #   #   #    #####"},
      {'.', "                              ##   "}, {'=', "          #####     #####          "},
      {'-', "               #####               "}, {'_', "                              #####"},
      {':', "      ##   ##        ##   ##       "}, {'/', "    #    #   #   #   #   #    #    "},
      {'(', "   #   #   #    #    #     #     # "}, {')', " #     #     #    #    #   #   #   "},
  };
  return g;
}

void Fill(Image* img, int x0, int y0, int w, int h, uint8_t r, uint8_t g, uint8_t b) {
  for (int y = std::max(0, y0); y < std::min(img->height, y0 + h); ++y)
    for (int x = std::max(0, x0); x < std::min(img->width, x0 + w); ++x) {
      uint8_t* p = &img->rgb[(static_cast<size_t>(y) * img->width + x) * 3];
      p[0] = r;
      p[1] = g;
      p[2] = b;
    }
}

}  // namespace

void DrawLabel(const std::string& text, int x, int y, int scale, Image* image) {
  const int advance = 6 * scale, pad = 2 * scale;
  Fill(image, x, y, static_cast<int>(text.size()) * advance + 2 * pad - scale, 7 * scale + 2 * pad,
       250, 250, 250);
  int cx = x + pad;
  for (char c : text) {
    const auto it = Glyphs().find(static_cast<char>(std::toupper(static_cast<unsigned char>(c))));
    if (it != Glyphs().end()) {
      const std::string rows = it->second;
      for (int r = 0; r < 7; ++r)
        for (int k = 0; k < 5; ++k)
          if (static_cast<size_t>(r * 5 + k) < rows.size() && rows[r * 5 + k] == '#')
            Fill(image, cx + k * scale, y + pad + r * scale, scale, scale, 20, 20, 30);
    }
    cx += advance;
  }
}

}  // namespace clampsim::render
