#include "haptics/hid_backend.hpp"

#include <hidapi.h>
#include <unistd.h>

#include <algorithm>
#include <array>

#include "haptics/report_codec.hpp"

namespace hysim::haptics {
namespace {

std::string narrow(const wchar_t* w) {
  std::string out;
  if (!w) return out;
  for (; *w; ++w) out += (*w > 0 && *w < 128) ? static_cast<char>(*w) : '?';
  return out;
}

bool hidapi_ready() {
  // hid_init once per process (under the global mutex held by the caller).
  static bool ok = hid_init() == 0;
  return ok;
}

constexpr double kLivenessInterval_s = 0.1;  // how often a silent device's sysfs node is checked

}  // namespace

std::mutex& hidapi_global_mutex() {
  static std::mutex m;
  return m;
}

std::vector<HidEntry> enumerate_hid() {
  std::lock_guard lock(hidapi_global_mutex());
  std::vector<HidEntry> out;
  if (!hidapi_ready()) return out;
  hid_device_info* list = hid_enumerate(0, 0);
  for (hid_device_info* d = list; d; d = d->next) {
    HidEntry e;
    e.path = d->path ? d->path : "";
    e.vendor_id = d->vendor_id;
    e.product_id = d->product_id;
    e.usage_page = d->usage_page;
    e.usage = d->usage;
    e.interface_number = d->interface_number;
    e.manufacturer = narrow(d->manufacturer_string);
    e.product = narrow(d->product_string);
    e.serial = narrow(d->serial_number);
    out.push_back(std::move(e));
  }
  hid_free_enumeration(list);
  return out;
}

HidDriver::HidDriver(HidEntry entry, const Profile& profile)
    : entry_(std::move(entry)), profile_(profile), spec_(profile.spec) {}

HidDriver::~HidDriver() { close(); }

bool HidDriver::node_present() const {
  // A hidraw node that vanished from sysfs has been unplugged (kernel or umockdev testbed).
  const auto slash = entry_.path.find_last_of('/');
  const std::string node = slash == std::string::npos ? entry_.path : entry_.path.substr(slash + 1);
  return ::access(("/sys/class/hidraw/" + node).c_str(), F_OK) == 0;
}

bool HidDriver::open(double now_s) {
  if (handle_) return true;
  std::string path = entry_.path;
  {
    std::lock_guard lock(hidapi_global_mutex());
    if (!hidapi_ready()) {
      error_ = "hidapi failed to initialise";
      return false;
    }
    // After a replug the node may have a new name: find the same device (VID/PID/usage/serial).
    hid_device_info* list = hid_enumerate(entry_.vendor_id, entry_.product_id);
    std::string found;
    for (hid_device_info* d = list; d; d = d->next) {
      const bool usage_ok = entry_.usage_page == 0 || (d->usage_page == entry_.usage_page && d->usage == entry_.usage);
      const bool serial_ok = entry_.serial.empty() || narrow(d->serial_number) == entry_.serial;
      if (usage_ok && serial_ok && d->path) {
        if (found.empty() || d->path == entry_.path) found = d->path;
      }
    }
    hid_free_enumeration(list);
    if (found.empty()) {
      error_ = entry_.path + ": device not present";
      return false;
    }
    path = found;
    handle_ = hid_open_path(path.c_str());
    if (!handle_) {
      error_ = path + ": cannot open (permissions? install haptics/udev/70-hysim.rules)";
      return false;
    }
  }
  entry_.path = path;
  error_.clear();
  // Report sizes from the device's own descriptor, to split reads that carry several reports.
  std::vector<std::uint8_t> descriptor;
  descriptor_.reset();
  if (read_sysfs_report_descriptor(path, descriptor))
    if (auto summary = parse_report_descriptor(descriptor)) descriptor_ = std::move(*summary);
  next_liveness_s_ = now_s + kLivenessInterval_s;
  // Fixed reports on open (e.g. LED on); a device that refuses them still works.
  for (const FixedReport& r : profile_.on_open) hid_write(handle_, r.bytes.data(), r.bytes.size());
  // The device's own specification, if the profile says where it is.
  for (const ReportLayout& f : profile_.features) {
    std::array<unsigned char, 256> buf{};
    buf[0] = f.report_id;
    const int n = hid_get_feature_report(handle_, buf.data(), std::min(buf.size(), f.size));
    if (n > 0) {
      DeviceSpec s = profile_.spec;
      if (decode_feature(profile_, std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), s)) {
        // Never exceed what the profile allows.
        spec_.max_force_n = std::min(profile_.spec.max_force_n, s.max_force_n);
        spec_.max_torque_nm = std::min(profile_.spec.max_torque_nm, s.max_torque_nm);
        spec_.workspace_radius_m = s.workspace_radius_m;
      }
    }
  }
  return true;
}

PollStatus HidDriver::poll(DeviceSample& sample, double now_s, int timeout_ms) {
  if (!handle_) return PollStatus::disconnected;
  std::array<unsigned char, 256> buf{};
  const int n = hid_read_timeout(handle_, buf.data(), buf.size(), timeout_ms);
  if (n < 0) return PollStatus::disconnected;  // hidraw: POLLHUP/ENODEV on unplug
  if (n == 0) {
    if (now_s >= next_liveness_s_) {
      next_liveness_s_ = now_s + kLivenessInterval_s;
      if (!node_present()) return PollStatus::disconnected;
    }
    return PollStatus::nothing;
  }
  // hidraw hands out one report per read; a byte-stream emulation (umockdev) may hand out several
  // at once: split by the descriptor's report sizes when they are known.
  const std::span<const std::uint8_t> data(buf.data(), static_cast<std::size_t>(n));
  bool decoded = false, malformed = false;
  std::size_t at = 0;
  while (at < data.size()) {
    std::size_t size = data.size() - at;
    if (descriptor_) {
      const std::size_t declared = descriptor_->size_of(ReportKind::input, data[at]);
      if (declared > 0 && declared < size) size = declared;
    }
    const DecodeResult r = decode_report(profile_, data.subspan(at, size), sample);
    decoded = decoded || r.ok();
    malformed = malformed || !r.ok();
    at += size;
  }
  return decoded ? PollStatus::sample : (malformed ? PollStatus::malformed : PollStatus::nothing);
}

bool HidDriver::write_force(const SafeOutput& output, double) {
  if (!handle_) return false;
  std::array<std::uint8_t, 256> buf{};
  const std::size_t n = encode_force(profile_, output, buf);
  if (n == 0) return true;
  return hid_write(handle_, buf.data(), n) >= 0;
}

void HidDriver::close() {
  if (!handle_) return;
  hid_close(handle_);
  handle_ = nullptr;
}

}  // namespace hysim::haptics
