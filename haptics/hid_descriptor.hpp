// A small HID report descriptor reader: report sizes per (kind, report ID) and top-level usages, to
// check a profile against a device's real descriptor (read from sysfs: hidapi 0.13.1 has no
// hid_get_report_descriptor).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace hysim::haptics {

enum class ReportKind : std::uint8_t { input, output, feature };

//! One report a descriptor declares: its ID and its length in bytes including the ID byte.
struct DescribedReport {
  ReportKind kind = ReportKind::input;
  std::uint8_t report_id = 0;
  std::size_t size_bytes = 0;
};

struct DescriptorSummary {
  std::vector<DescribedReport> reports;
  std::vector<std::pair<std::uint16_t, std::uint16_t>> top_level_usages;  //!< (usage page, usage)
  //! Size in bytes (with ID byte) of a report, 0 if not declared.
  std::size_t size_of(ReportKind kind, std::uint8_t report_id) const;
};

//! The reports and usages a descriptor declares, or why it cannot be read (bad_input).
Expected<DescriptorSummary> parse_report_descriptor(std::span<const std::uint8_t> descriptor);

//! The descriptor of /dev/hidrawN from /sys/class/hidraw/hidrawN/device/report_descriptor.
bool read_sysfs_report_descriptor(const std::string& hidraw_path, std::vector<std::uint8_t>& descriptor);

//! Hex text with '#' comments (the .rdesc data files) to bytes, or why not (bad_input).
Expected<std::vector<std::uint8_t>> parse_descriptor_text(const std::string& text);

}  // namespace hysim::haptics
