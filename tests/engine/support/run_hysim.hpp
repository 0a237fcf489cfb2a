// Runs the built `hysim` as a user would (a child process in a folder), for tests that check a
// command end to end. Test support only.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace hysim::engine::testing {

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

//! A file's bytes, whole (empty when it cannot be read).
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

//! Runs hysim with `args` in `dir`; its output is read back whole.
inline RunResult run_hysim(const std::vector<std::string>& args, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / ".hysim-stdout", err = dir / ".hysim-stderr";
  std::string cmd =
      "cd " + shell_quote(dir.string()) + " && " + shell_quote(std::string(HYSIM_BINARY_DIR) + "/engine/hysim");
  for (const auto& a : args) cmd += " " + shell_quote(a);
  cmd += " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string()) + " </dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

}  // namespace hysim::engine::testing
