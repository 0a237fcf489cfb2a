// An 8-bit RGB image in memory (rows top to bottom), PNG files and the PSNR used by golden tests.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace hysim::render {

struct Image {
  int width = 0;                  //!< [px]
  int height = 0;                 //!< [px]
  std::vector<std::uint8_t> rgb;  //!< 3 bytes per pixel, row-major, top row first

  const std::uint8_t* at(int x, int y) const { return &rgb[3 * (static_cast<std::size_t>(y) * width + x)]; }
};

Status save_png(const Image& image, const std::string& path);
Expected<Image> load_png(const std::string& path);

//! Peak signal-to-noise ratio [dB] over all channels (peak 255); +inf for identical images.
//! Images must have the same size (else returns -1).
double psnr(const Image& a, const Image& b);

}  // namespace hysim::render
