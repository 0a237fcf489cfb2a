#include "base/text_file.hpp"

#include <fstream>

namespace hysim::base {

TextFile read_text_file(const std::filesystem::path& path, std::size_t max_bytes) {
  TextFile f;
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    f.problem = "does not exist";
    return f;
  }
  if (std::filesystem::is_directory(status)) {
    f.problem = "is a folder, not a file";
    return f;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    f.problem = "cannot be opened";
    return f;
  }
  std::string buffer(1 << 16, '\0');
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    f.text.append(buffer.data(), static_cast<std::size_t>(in.gcount()));
    if (f.text.size() > max_bytes) {
      f.text.clear();
      f.problem = "is larger than " + std::to_string(max_bytes) + " bytes";
      return f;
    }
  }
  if (in.bad()) f.problem = "cannot be read";
  return f;
}

}  // namespace hysim::base
