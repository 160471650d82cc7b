// RgbImage: an 8-bit RGB raster for plots, with a few drawing primitives and
// PNG output (libpng).
//
// Text is drawn with a built-in 5 x 7 pixel font that covers digits, the
// letters a-z and A-Z, and . - + = [ ] ( ) : / , and space; other characters are
// drawn as blanks. Coordinates are pixels, (0, 0) at the top left.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace eva {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

class RgbImage {
 public:
  RgbImage(int width, int height, Rgb fill = {255, 255, 255});

  int width() const { return width_; }
  int height() const { return height_; }
  Rgb At(int x, int y) const;
  void Set(int x, int y, Rgb c);  // Ignores pixels outside the image.
  void FillRect(int x, int y, int w, int h, Rgb c);
  // Draws `text` with its top-left corner at (x, y), each font pixel as a
  // scale x scale square. Returns the width drawn, in pixels.
  int DrawText(int x, int y, const std::string& text, Rgb c, int scale = 1);
  static int TextWidth(const std::string& text, int scale = 1);

  // Writes the image as PNG, atomically (see atomic_file.h). Throws eva::Error.
  void WritePng(const std::string& path, bool overwrite) const;

 private:
  int width_, height_;
  std::vector<uint8_t> pixels_;  // Row-major RGB.
};

}  // namespace eva
