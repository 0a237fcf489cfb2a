// Output files as every command writes them: checked before any work, written to temporaries
// beside their targets, and published together by renaming, so a failure at any point leaves
// neither a half-written file nor a temporary behind.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace hysim::base {

//! Why `path` cannot be an output file, before anything is written: its folder is missing or not
//! a folder or not writable, the path itself (or, for `companions`, a file written beside it) is
//! a folder, or it names one of `inputs` (the same file, by any spelling). Empty if it can be.
//! The text is the reason alone, e.g. "is a folder"; callers put the flag and the path before it.
std::optional<std::string> output_problem(const std::filesystem::path& path,
                                          std::span<const std::filesystem::path> inputs = {});

//! A group of output files published together. stage() gives, for each target, the temporary to
//! write (same folder, same extension, so writers that choose a format by extension still work);
//! commit() renames every temporary over its target. Destroyed without a successful commit, it
//! removes every temporary; a commit that fails part-way also removes the targets it had created.
class OutputSet {
 public:
  OutputSet() = default;
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet();

  //! The temporary path to write `target` to.
  std::filesystem::path stage(const std::filesystem::path& target);
  //! Publishes every staged file; the error names the target that could not be moved into place.
  std::optional<std::string> commit();

 private:
  struct Entry {
    std::filesystem::path target, temporary;
  };
  void discard();
  std::vector<Entry> entries_;
  bool committed_ = false;
};

//! Writes `text` to `path` atomically (temporary, then rename); the error says why not.
std::optional<std::string> write_file_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace hysim::base
