#include "base/output_files.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <system_error>

namespace hysim::base {

namespace fs = std::filesystem;

namespace {

// The same file by any spelling: equivalent() when both exist, else the normalised absolute path.
bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec) && !ec;
  return fs::absolute(a, ec).lexically_normal() == fs::absolute(b, ec).lexically_normal();
}

}  // namespace

std::optional<std::string> output_problem(const fs::path& path, std::span<const fs::path> inputs) {
  if (path.empty()) return "is empty (allowed: a file path)";
  if (path.filename().empty() || path.filename() == "." || path.filename() == "..") return "names a folder, not a file";
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (fs::is_directory(status)) return "is a folder, not a file";
  if (fs::exists(status) && !fs::is_regular_file(status)) return "is not a regular file";
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  const auto folder_status = fs::status(folder, ec);
  if (!fs::exists(folder_status)) return "is in a folder that does not exist ('" + folder.string() + "')";
  if (!fs::is_directory(folder_status)) return "is in '" + folder.string() + "', which is not a folder";
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    return "is in a folder that cannot be written ('" + folder.string() + "')";
  for (const fs::path& input : inputs)
    if (!input.empty() && same_file(path, input)) return "is the input file '" + input.string() + "' itself";
  return std::nullopt;
}

OutputSet::~OutputSet() {
  if (!committed_) discard();
}

fs::path OutputSet::stage(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  std::string name = ".";
  name += target.stem().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += "-";
  name += std::to_string(counter.fetch_add(1));
  name += target.extension().string();
  const fs::path temporary = (target.has_parent_path() ? target.parent_path() : fs::path()) / name;
  entries_.push_back({target, temporary});
  return temporary;
}

void OutputSet::discard() {
  std::error_code ignored;
  for (const Entry& e : entries_) fs::remove(e.temporary, ignored);
}

std::optional<std::string> OutputSet::commit() {
  // Every target is checked before the first rename, so a folder in the way fails before any
  // file is replaced.
  for (const Entry& e : entries_) {
    std::error_code ec;
    if (!fs::is_regular_file(e.temporary, ec)) {
      discard();
      return "'" + e.target.string() + "': nothing was written";
    }
    if (fs::is_directory(e.target, ec)) {
      discard();
      return "'" + e.target.string() + "' is a folder, not a file";
    }
  }
  std::vector<fs::path> created;
  for (const Entry& e : entries_) {
    std::error_code ec;
    const bool existed = fs::exists(e.target, ec);
    fs::rename(e.temporary, e.target, ec);
    if (ec) {
      discard();
      std::error_code ignored;
      for (const fs::path& p : created) fs::remove(p, ignored);
      return "'" + e.target.string() + "': cannot move the written file into place (" + ec.message() + ")";
    }
    if (!existed) created.push_back(e.target);
  }
  committed_ = true;
  return std::nullopt;
}

std::optional<std::string> write_file_atomically(const fs::path& path, std::string_view text) {
  OutputSet set;
  const fs::path temporary = set.stage(path);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) return "'" + path.string() + "': cannot write the file";
  }
  return set.commit();
}

}  // namespace hysim::base
