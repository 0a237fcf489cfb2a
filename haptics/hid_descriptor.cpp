#include "haptics/hid_descriptor.hpp"

#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "haptics/report_codec.hpp"

namespace hysim::haptics {

std::size_t DescriptorSummary::size_of(ReportKind kind, std::uint8_t report_id) const {
  for (const DescribedReport& r : reports)
    if (r.kind == kind && r.report_id == report_id) return r.size_bytes;
  return 0;
}

Expected<DescriptorSummary> parse_report_descriptor(std::span<const std::uint8_t> d) {
  DescriptorSummary out;
  struct Globals {
    std::uint32_t usage_page = 0, report_size = 0, report_count = 0;
    std::uint8_t report_id = 0;
  } g;
  std::vector<Globals> stack;
  std::map<std::pair<int, int>, std::uint64_t> bits;  // (kind, id) -> bits
  bool uses_ids = false;
  int depth = 0;
  std::uint32_t last_usage = 0;
  std::size_t i = 0;
  while (i < d.size()) {
    const std::uint8_t prefix = d[i];
    if (prefix == 0xfe) {  // long item: skip
      if (i + 2 >= d.size()) break;
      i += 3 + d[i + 1];
      continue;
    }
    const std::size_t n = (prefix & 3) == 3 ? 4 : (prefix & 3);
    if (i + 1 + n > d.size()) {
      return fail("item at byte " + std::to_string(i) + " runs past the end");
    }
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < n; ++k) v |= static_cast<std::uint32_t>(d[i + 1 + k]) << (8 * k);
    const int type = (prefix >> 2) & 3, tag = prefix >> 4;
    if (type == 0) {  // main
      const int kind = tag == 8 ? 0 : tag == 9 ? 1 : tag == 11 ? 2 : -1;
      if (kind >= 0) bits[{kind, g.report_id}] += static_cast<std::uint64_t>(g.report_size) * g.report_count;
      if (tag == 10) {  // collection
        if (depth == 0 && v == 1)
          out.top_level_usages.emplace_back(static_cast<std::uint16_t>(g.usage_page),
                                            static_cast<std::uint16_t>(last_usage & 0xffff));
        ++depth;
      }
      if (tag == 12) --depth;
    } else if (type == 1) {  // global
      if (tag == 0) g.usage_page = v;
      if (tag == 7) g.report_size = v;
      if (tag == 9) g.report_count = v;
      if (tag == 8) {
        g.report_id = static_cast<std::uint8_t>(v);
        uses_ids = true;
      }
      if (tag == 10) stack.push_back(g);
      if (tag == 11 && !stack.empty()) {
        g = stack.back();
        stack.pop_back();
      }
    } else if (type == 2 && tag == 0) {  // local usage
      last_usage = v;
    }
    i += 1 + n;
  }
  if (depth != 0) {
    return fail("unbalanced collections");
  }
  for (const auto& [key, b] : bits) {
    if (b == 0) continue;
    DescribedReport r;
    r.kind = static_cast<ReportKind>(key.first);
    r.report_id = static_cast<std::uint8_t>(key.second);
    r.size_bytes = static_cast<std::size_t>((b + 7) / 8) + (uses_ids ? 1 : 0);
    out.reports.push_back(r);
  }
  return out;
}

bool read_sysfs_report_descriptor(const std::string& hidraw_path, std::vector<std::uint8_t>& descriptor) {
  const auto slash = hidraw_path.find_last_of('/');
  const std::string node = slash == std::string::npos ? hidraw_path : hidraw_path.substr(slash + 1);
  std::ifstream in("/sys/class/hidraw/" + node + "/device/report_descriptor", std::ios::binary);
  if (!in) return false;
  descriptor.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !descriptor.empty();
}

Expected<std::vector<std::uint8_t>> parse_descriptor_text(const std::string& text) {
  std::istringstream in(text);
  std::string line, hex;
  while (std::getline(in, line)) hex += line.substr(0, line.find('#')) + " ";
  return parse_hex(hex);
}

}  // namespace hysim::haptics
