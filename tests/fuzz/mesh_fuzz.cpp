// libFuzzer target: any bytes as a mesh file in each of the four formats (the first byte picks
// .ply, .obj, .off or .stl), read as `--organ` reads it: the reader, the unit check, the organ
// checks. None may crash or hang; each ends in an organ or one error.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "pathology/mesh_io.hpp"
#include "pathology/uterus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExtensions[] = {".ply", ".obj", ".off", ".stl"};
  const auto dir = std::filesystem::temp_directory_path();
  const auto path = dir / ("hysim-mesh-fuzz-" + std::to_string(::getpid()) + kExtensions[data[0] % 4]);
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  (void)hysim::pathology::load_organ(path);
  std::error_code ec;
  std::filesystem::remove(path, ec);
  return 0;
}
