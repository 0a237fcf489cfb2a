// A PLY file checked before OpenMesh reads it. OpenMesh 9's PLY reader loops forever on a damaged
// end_header and trusts every count it reads: a face that says it has 10^16 corners makes it
// push corners until memory runs out. So the header is parsed line by line, and the body is walked
// element by element, property by property, as the header declares it: every value must be there
// and be a number (ASCII) or fit in the bytes left (binary), and no list may be longer than its
// line (ASCII), the bytes left (binary) or kMaxPlyListLength. What reaches OpenMesh is well formed.
#pragma once

#include <cstddef>
#include <filesystem>

#include "base/expected.hpp"

namespace hysim::pathology {

//! The longest list a PLY element may hold (a face's corners, say): a uchar count's range.
inline constexpr std::size_t kMaxPlyListLength = 255;
//! The header must end within this many bytes.
inline constexpr std::size_t kMaxPlyHeaderBytes = 64 * 1024;

//! Ok for a PLY file whose header and body agree; else one error naming the file, its line
//! (ASCII and header) or byte offset (binary body), the value found and what is allowed.
Status check_ply_file(const std::filesystem::path& path);

}  // namespace hysim::pathology
