// Test data helpers for the haptics tests: the shared umockdev recording and the shipped profiles.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "haptics/profile.hpp"

namespace hysim::haptics::test {

//! <shared>/data/hid/spacenavigator (from the HYSIM_SHARED_DIR compile definition).
std::string spacenavigator_dir();
//! The shipped profile directory <source>/haptics/profiles.
std::string profile_dir();
//! The shipped profiles; fails the calling test on a load error.
ProfileSet shipped_profiles();
//! The data of every 'r' (device -> program) line of a umockdev script file, unescaped.
std::vector<std::vector<std::uint8_t>> umockdev_script_reads(const std::string& path);
//! The whole file as text.
std::string read_text(const std::string& path);

}  // namespace hysim::haptics::test
