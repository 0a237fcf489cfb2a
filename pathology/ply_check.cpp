#include "pathology/ply_check.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "base/number.hpp"

namespace hysim::pathology {

namespace {

enum class PlyFormat : std::uint8_t { ascii, binary_little_endian, binary_big_endian };

struct PlyType {
  const char* name;
  std::size_t bytes;
  bool integer;
};

constexpr std::array<PlyType, 16> kPlyTypes{{{"char", 1, true},
                                             {"uchar", 1, true},
                                             {"short", 2, true},
                                             {"ushort", 2, true},
                                             {"int", 4, true},
                                             {"uint", 4, true},
                                             {"float", 4, false},
                                             {"double", 8, false},
                                             {"int8", 1, true},
                                             {"uint8", 1, true},
                                             {"int16", 2, true},
                                             {"uint16", 2, true},
                                             {"int32", 4, true},
                                             {"uint32", 4, true},
                                             {"float32", 4, false},
                                             {"float64", 8, false}}};

std::optional<PlyType> ply_type(const std::string& name) {
  for (const auto& t : kPlyTypes)
    if (name == t.name) return t;
  return std::nullopt;
}

struct PlyProperty {
  std::string name;
  PlyType value{};
  std::optional<PlyType> count;  //!< set for a list property: the type its length is written in
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  std::uint64_t lines = 0;        //!< header lines, end_header included
  std::uint64_t body_offset = 0;  //!< the byte after end_header's newline
};

std::string quoted(const std::filesystem::path& path) {
  std::string out = "'";
  out += path.string();
  out += "'";
  return out;
}

std::string clipped(const std::string& text, std::size_t n) {
  return text.size() > n ? text.substr(0, n) + "..." : text;
}

// The header, line by line: "ply", one format line, then element / property / comment /
// obj_info lines, then end_header, within kMaxPlyHeaderBytes.
Expected<PlyHeader> read_ply_header(const std::filesystem::path& path, std::istream& in) {
  PlyHeader header;
  bool have_format = false;
  std::string line;
  const auto bad = [&](const std::string& what) {
    return fail(quoted(path) + ":" + std::to_string(header.lines) + ": " + what +
                " (allowed: a PLY header of 'ply', 'format ascii|binary_little_endian|binary_big_endian 1.0', "
                "element, property, comment and obj_info lines, then 'end_header')");
  };
  while (std::getline(in, line)) {
    ++header.lines;
    header.body_offset += line.size() + 1;
    if (header.body_offset > kMaxPlyHeaderBytes)
      return bad("no end_header in the first " + std::to_string(kMaxPlyHeaderBytes) + " bytes");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (const char c : line)
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t') return bad("a control character in the header");
    std::istringstream line_words(line);
    std::vector<std::string> words;
    for (std::string w; line_words >> w;) words.push_back(w);
    const std::string w = words.empty() ? std::string() : words[0];
    if (header.lines == 1) {
      if (words.size() != 1 || w != "ply") return bad("the file does not start with 'ply'");
      continue;
    }
    if (w == "format") {
      if (have_format || words.size() != 3 || words[2] != "1.0" ||
          (words[1] != "ascii" && words[1] != "binary_little_endian" && words[1] != "binary_big_endian"))
        return bad("format line '" + clipped(line, 60) + "'");
      header.format = words[1] == "ascii"                  ? PlyFormat::ascii
                      : words[1] == "binary_little_endian" ? PlyFormat::binary_little_endian
                                                           : PlyFormat::binary_big_endian;
      have_format = true;
    } else if (w == "element") {
      const auto n = base::parse_unsigned(words.size() == 3 ? words[2] : std::string());
      if (!have_format || words.size() != 3 || !n) return bad("element line '" + clipped(line, 60) + "'");
      header.elements.push_back({words[1], n.value, {}});
    } else if (w == "property") {
      if (header.elements.empty()) return bad("property line '" + clipped(line, 60) + "' before any element");
      PlyProperty p;
      if (words.size() == 3 && ply_type(words[1])) {
        p = {words[2], *ply_type(words[1]), std::nullopt};
      } else if (words.size() == 5 && words[1] == "list" && ply_type(words[2]) && ply_type(words[2])->integer &&
                 ply_type(words[3])) {
        p = {words[4], *ply_type(words[3]), ply_type(words[2])};
      } else {
        return bad("property line '" + clipped(line, 60) + "'");
      }
      header.elements.back().properties.push_back(p);
    } else if (w == "end_header") {
      if (words.size() != 1 || !have_format) return bad("end_header before any format line");
      const auto has = [&](const char* e) {
        return std::any_of(header.elements.begin(), header.elements.end(),
                           [&](const PlyElement& el) { return el.name == e; });
      };
      if (!has("vertex") || !has("face")) return bad("the header has no 'element vertex' or no 'element face'");
      return header;
    } else if (w != "comment" && w != "obj_info") {
      return bad("unknown header line '" + clipped(line, 40) + "'");
    }
  }
  return bad("the header has no end_header");
}

bool is_blank(const std::string& line) { return line.find_first_not_of(" \t\r") == std::string::npos; }

// An ASCII body: one line an element, in the header's order, each line holding exactly its
// element's values (a list as its length, then that many values), every one a number.
Status check_ascii_body(const std::filesystem::path& path, std::istream& in, const PlyHeader& header) {
  std::uint64_t expected = 0;
  for (const auto& e : header.elements) expected += e.count;
  std::uint64_t vertices = 0;
  for (const auto& e : header.elements)
    if (e.name == "vertex") vertices = e.count;
  std::uint64_t number = header.lines;
  std::string line;
  std::vector<std::string> words;
  for (const auto& element : header.elements) {
    for (std::uint64_t i = 0; i < element.count; ++i) {
      do {
        if (!std::getline(in, line)) {
          std::uint64_t seen = 0;
          for (const auto& e : header.elements) {
            if (&e == &element) break;
            seen += e.count;
          }
          return fail(quoted(path) + ": the header counts " + std::to_string(expected) +
                      " vertex and face lines, the file has " + std::to_string(seen + i) +
                      " (allowed: a complete PLY file)");
        }
        ++number;
      } while (is_blank(line));
      words.clear();
      std::istringstream line_words(line);
      for (std::string w; line_words >> w;) words.push_back(w);
      const auto at = [&](const std::string& what) {
        return fail(quoted(path) + ":" + std::to_string(number) + ": " + element.name + " " + std::to_string(i) + ": " +
                    what);
      };
      std::size_t next = 0;
      for (const auto& p : element.properties) {
        std::uint64_t n = 1;
        const bool corners =
            element.name == "face" && p.count && (p.name == "vertex_indices" || p.name == "vertex_index");
        if (p.count) {
          if (next >= words.size()) return at("the line ends before the length of '" + p.name + "'");
          const auto length = base::parse_unsigned(words[next], 0, kMaxPlyListLength);
          if (!length)
            return at("'" + p.name + "' has length '" + clipped(words[next], 24) + "' (allowed: 0 to " +
                      std::to_string(kMaxPlyListLength) + ", and as many values after it)");
          n = length.value;
          ++next;
        }
        for (std::uint64_t k = 0; k < n; ++k, ++next) {
          if (next >= words.size())
            return at("the line ends before '" + p.name + "' has its " + std::to_string(n) + " value" +
                      (n == 1 ? "" : "s") + " (allowed: one line per " + element.name + ", every value on it)");
          const bool ok = p.value.integer ? static_cast<bool>(base::parse_signed(words[next])) ||
                                                static_cast<bool>(base::parse_unsigned(words[next]))
                                          : static_cast<bool>(base::parse_real(words[next]));
          if (!ok)
            return at("'" + p.name + "' value '" + clipped(words[next], 24) + "' is not " +
                      (p.value.integer ? "an integer" : "a finite number") + " (allowed: a PLY " + p.value.name + ")");
          if (corners && !base::parse_unsigned(words[next], 0, vertices == 0 ? 0 : vertices - 1))
            return at("corner '" + clipped(words[next], 24) + "' is not a vertex (allowed: 0 to " +
                      std::to_string(vertices == 0 ? 0 : vertices - 1) + ")");
        }
      }
      if (next != words.size())
        return at("the line has " + std::to_string(words.size()) + " values, the header declares " +
                  std::to_string(next) + " (allowed: one line per " + element.name + ")");
    }
  }
  return Status::ok();
}

// A binary body: walked by the header's sizes, each list's length read in its byte order; the
// file must hold every element (what follows the last is not read).
Status check_binary_body(const std::filesystem::path& path, std::istream& in, const PlyHeader& header,
                         std::uint64_t file_bytes) {
  const bool big = header.format == PlyFormat::binary_big_endian;
  std::uint64_t offset = header.body_offset;
  const auto bad = [&](const std::string& what) {
    return fail(quoted(path) + ": byte " + std::to_string(offset) + ": " + what + " (allowed: a complete PLY file)");
  };
  in.clear();
  in.seekg(static_cast<std::streamoff>(header.body_offset));
  // Fixed-size runs are skipped by arithmetic; only list lengths are read.
  const auto skip = [&](std::uint64_t bytes, const std::string& what) -> Status {
    if (bytes > file_bytes - std::min(file_bytes, offset)) return bad("the file ends inside " + what);
    offset += bytes;
    return Status::ok();
  };
  for (const auto& element : header.elements) {
    bool fixed = std::none_of(element.properties.begin(), element.properties.end(),
                              [](const PlyProperty& p) { return p.count.has_value(); });
    if (fixed) {
      std::uint64_t row = 0;
      for (const auto& p : element.properties) row += p.value.bytes;
      if (row != 0 && element.count > (file_bytes - std::min(file_bytes, offset)) / row)
        return bad("the header counts " + std::to_string(element.count) + " " + element.name + " elements of " +
                   std::to_string(row) + " bytes; the file has " +
                   std::to_string(file_bytes - std::min(file_bytes, offset)) + " bytes left");
      offset += row * element.count;
      continue;
    }
    for (std::uint64_t i = 0; i < element.count; ++i) {
      for (const auto& p : element.properties) {
        std::uint64_t n = 1;
        if (p.count) {
          const std::size_t size = p.count->bytes;
          std::array<unsigned char, 8> raw{};
          in.seekg(static_cast<std::streamoff>(offset));
          if (!in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(size)))
            return bad("the file ends before the length of " + element.name + " " + std::to_string(i) + "'s '" +
                       p.name + "'");
          std::uint64_t length = 0;
          for (std::size_t b = 0; b < size; ++b)
            length |= static_cast<std::uint64_t>(raw[big ? size - 1 - b : b]) << (8 * b);
          const bool negative = (raw[big ? 0 : size - 1] & 0x80) != 0 && std::string(p.count->name).front() != 'u';
          if (negative || length > kMaxPlyListLength)
            return bad(element.name + " " + std::to_string(i) + "'s '" + p.name + "' has length " +
                       (negative ? std::string("< 0") : std::to_string(length)) + " (allowed: 0 to " +
                       std::to_string(kMaxPlyListLength) + ")");
          offset += size;
          n = length;
        }
        if (auto s = skip(n * p.value.bytes, element.name + " " + std::to_string(i) + "'s '" + p.name + "'"); !s)
          return s;
      }
    }
  }
  return Status::ok();  // bytes after the last element are not read
}

}  // namespace

Status check_ply_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(quoted(path) + ": cannot open the file");
  auto header = read_ply_header(path, in);
  if (!header) return header.error();
  if (header->format == PlyFormat::ascii) return check_ascii_body(path, in, *header);
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) return fail(quoted(path) + ": cannot read the file size");
  return check_binary_body(path, in, *header, bytes);
}

}  // namespace hysim::pathology
