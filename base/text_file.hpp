// Text input files (case files, device scripts, profiles) read with a bound: a folder, a file
// that is too large, or a stream that never ends (a pipe) is refused with the reason, never read
// forever or into all of memory.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace hysim::base {

struct TextFile {
  std::string text;
  std::optional<std::string> problem;  //!< why it could not be read, e.g. "is a folder"
};

//! Reads at most `max_bytes`; the problem says "is a folder", "cannot be opened" or
//! "is larger than N bytes" (callers put the file's name before it).
TextFile read_text_file(const std::filesystem::path& path, std::size_t max_bytes);

}  // namespace hysim::base
