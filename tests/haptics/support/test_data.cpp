#include "haptics/support/test_data.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace hysim::haptics::test {

std::string spacenavigator_dir() { return std::string(HYSIM_SHARED_DIR) + "/data/hid/spacenavigator"; }

std::string profile_dir() { return std::string(HYSIM_SOURCE_DIR) + "/haptics/profiles"; }

ProfileSet shipped_profiles() {
  ProfileSet set = load_profile_dir(profile_dir());
  for (const std::string& e : set.errors) ADD_FAILURE() << e;
  return set;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<std::uint8_t>> umockdev_script_reads(const std::string& path) {
  // umockdev script format: "<op> <delay_ms> <data>", bytes < 32 escaped as '^' + (b + 64), '^' as "^`".
  std::vector<std::vector<std::uint8_t>> out;
  std::istringstream in(read_text(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() < 2 || line[0] != 'r' || line[1] != ' ') continue;
    const auto data_at = line.find(' ', 2);
    if (data_at == std::string::npos) continue;
    std::vector<std::uint8_t> bytes;
    for (std::size_t i = data_at + 1; i < line.size(); ++i) {
      const auto c = static_cast<unsigned char>(line[i]);
      if (c == '^' && i + 1 < line.size()) {
        const auto n = static_cast<unsigned char>(line[++i]);
        bytes.push_back(n == '`' ? static_cast<std::uint8_t>('^') : static_cast<std::uint8_t>(n - 64));
      } else {
        bytes.push_back(c);
      }
    }
    out.push_back(std::move(bytes));
  }
  return out;
}

}  // namespace hysim::haptics::test
