#include "render/image.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

#include <stb_image.h>
#include <stb_image_write.h>

namespace hysim::render {

Status save_png(const Image& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != 3u * image.width * image.height)
    return fail(ErrorKind::internal, "save_png " + path + ": image is empty or inconsistent");
  if (stbi_write_png(path.c_str(), image.width, image.height, 3, image.rgb.data(), 3 * image.width) == 0)
    return fail(ErrorKind::internal, "cannot write PNG " + path + ": " + std::strerror(errno));
  return {};
}

Expected<Image> load_png(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
  if (data == nullptr) return fail(ErrorKind::bad_input, "cannot read PNG " + path + ": " + stbi_failure_reason());
  Image image;
  image.width = w;
  image.height = h;
  image.rgb.assign(data, data + 3u * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  stbi_image_free(data);
  return image;
}

double psnr(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size() || a.rgb.empty()) return -1.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    const double d = static_cast<double>(a.rgb[i]) - static_cast<double>(b.rgb[i]);
    sum += d * d;
  }
  const double mse = sum / static_cast<double>(a.rgb.size());
  if (mse == 0.0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(255.0 * 255.0 / mse);
}

}  // namespace hysim::render
