// `hysim devices`: list connected devices and their profiles, monitor them live, or decode one
// report with a profile (for people writing profiles).
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "engine/cli_number.hpp"
#include "engine/commands.hpp"
#include "haptics/device_handler.hpp"
#include "haptics/profile.hpp"
#include "haptics/report_codec.hpp"
#include "haptics/sample_json.hpp"
#include "haptics/scripted_device.hpp"

namespace hysim::engine {
namespace {

namespace hp = hysim::haptics;

struct DevicesOptions {
  bool monitor = false;
  bool json = false;
  bool all = false;
  long long duration_ms = 0;  // 0: until interrupted
  std::vector<std::string> decode;
  std::string profile_dir;
  std::string script;
  std::string falcon_firmware;
};

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

const char* kPermissionHint =
    "If a device is plugged in but not listed or cannot be opened, it is a permissions problem: install\n"
    "the udev rules (sudo cp haptics/udev/70-hysim.rules /etc/udev/rules.d/ && sudo udevadm control\n"
    "--reload-rules && sudo udevadm trigger), replug the device, and make sure you are in group plugdev.\n";

hp::ProfileSet load_profiles(const DevicesOptions& o) {
  const std::string dir = o.profile_dir.empty() ? hp::default_profile_dir() : o.profile_dir;
  hp::ProfileSet set = hp::load_profile_dir(dir);
  for (const std::string& e : set.errors) std::cerr << "warning: " << e << "\n";
  return set;
}

std::string hex4(unsigned v) {
  char b[8];
  std::snprintf(b, sizeof b, "%04x", v & 0xffffu);
  return b;
}

int run_decode(const DevicesOptions& o) {
  const std::string& which = o.decode[0];
  std::optional<hp::Profile> loaded;
  const hp::Profile* profile = nullptr;
  hp::ProfileSet set;
  // PROFILE is a file (any path ending in .toml or existing) or the name of a shipped profile.
  if (which.find('/') != std::string::npos || which.ends_with(".toml") || std::filesystem::is_regular_file(which)) {
    auto file = hp::load_profile_file(which);
    if (!file) {
      std::cerr << "hysim devices --decode: " << file.error().message << "\n";
      return exit_code(file.error().kind);
    }
    loaded = std::move(*file);
    profile = &*loaded;
  } else {
    set = load_profiles(o);
    profile = hp::find_profile(set, which);
    if (!profile) {
      std::string names;
      for (const hp::Profile& p : set.profiles) names += (names.empty() ? "" : ", ") + p.name;
      std::cerr << "hysim devices --decode: no profile '" << which << "' (available: " << names
                << "; or give a path to a .toml file)\n";
      return kBadInput;
    }
  }
  std::string hex = o.decode[1];
  for (std::size_t i = 2; i < o.decode.size(); ++i) hex += " " + o.decode[i];  // bytes given one per argument
  const Expected<std::vector<std::uint8_t>> parsed = hp::parse_hex(hex);
  if (!parsed) {
    std::cerr << "hysim devices --decode: HEXBYTES '" << hex << "': " << parsed.error().message << "\n";
    return exit_code(parsed.error().kind);
  }
  const std::vector<std::uint8_t>& bytes = *parsed;
  hp::DeviceSample sample;
  sample.oblique_angle_rad = profile->oblique_angle_rad;
  const hp::DecodeResult r = hp::decode_report(*profile, bytes, sample);
  if (!r.ok()) {
    std::cerr << "hysim devices --decode: malformed report: " << hp::describe(r, *profile) << "\n";
    return kBadInput;
  }
  std::cout << hp::decoded_report_json(*profile, bytes, r, sample) << "\n";
  return kOk;
}

int run_list(const DevicesOptions& o) {
  hp::DeviceHandler handler(load_profiles(o));
  if (!o.falcon_firmware.empty()) handler.set_falcon_firmware(o.falcon_firmware);
  const std::vector<hp::DeviceCandidate> found = handler.enumerate();
  int listed = 0, unmatched = 0;
  for (const hp::DeviceCandidate& c : found) {
    const bool supported = c.profile || c.backend == "libusb";
    if (!supported && !o.all) {
      ++unmatched;
      continue;
    }
    ++listed;
    std::cout << c.path << "  " << c.name;
    if (c.backend == "hidapi")
      std::cout << "  [" << hex4(c.hid.vendor_id) << ":" << hex4(c.hid.product_id) << " usage "
                << hex4(c.hid.usage_page) << ":" << hex4(c.hid.usage) << "]";
    std::cout << "  backend " << c.backend << "  profile " << (c.profile ? c.profile->name : "(none)");
    if (c.profile)
      std::cout << " ("
                << (c.profile->spec.role == hp::Role::endoscope    ? "endoscope"
                    : c.profile->spec.role == hp::Role::instrument ? "instrument"
                                                                   : "endoscope+instrument")
                << ")";
    if (!c.note.empty()) std::cout << "  note: " << c.note;
    std::cout << "\n";
  }
  if (listed == 0) {
    std::cout << "No supported device found";
    if (unmatched > 0) std::cout << " (" << unmatched << " other HID device(s) without a profile; --all lists them)";
    std::cout << ".\n" << kPermissionHint;
  } else if (unmatched > 0) {
    std::cout << unmatched << " other HID device(s) without a profile (--all lists them)\n";
  }
  return kOk;
}

std::string human_line(const std::string& name, double t_ms, const hp::DeviceSample& s) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%-28s t=%9.1f ms  %s  pos=(%.2f, %.2f, %.2f) mm  q=(%.3f, %.3f, %.3f, %.3f)  "
                "trans=(%.2f, %.2f, %.2f)  rot=(%.2f, %.2f, %.2f)  buttons=0x%x",
                name.c_str(), t_ms, s.connected ? "connected   " : "DISCONNECTED", s.position_m[0] * 1e3,
                s.position_m[1] * 1e3, s.position_m[2] * 1e3, s.orientation_wxyz[0], s.orientation_wxyz[1],
                s.orientation_wxyz[2], s.orientation_wxyz[3], s.translation_rate[0], s.translation_rate[1],
                s.translation_rate[2], s.rotation_rate[0], s.rotation_rate[1], s.rotation_rate[2], s.buttons);
  return buf;
}

// A script is played in its own time, not the wall clock's: every event is printed once at its
// script time, however busy the machine (a sample the polling loop would see is what a device
// reports; malformed and NaN reports are dropped, as the device layer drops them).
int play_script(const DevicesOptions& o) {
  auto script = hp::load_device_script(o.script);
  if (!script) {
    std::cerr << "hysim devices --script: " << script.error().message << "\n";
    return exit_code(script.error().kind);
  }
  const std::string name = std::filesystem::path(o.script).filename().string();
  const double end_ms = o.duration_ms > 0 ? static_cast<double>(o.duration_ms)
                                          : (script->events.empty() ? 0.0 : script->events.back().t_s * 1e3) + 1;
  hp::ScriptedDriver driver(std::move(*script), nullptr, false);
  hp::DeviceSample sample;
  sample.connected = driver.open(0.0);
  for (std::int64_t t = 0; static_cast<double>(t) < end_ms; ++t) {
    const double now_s = static_cast<double>(t) * 1e-3;
    if (!sample.connected) {
      if (!driver.open(now_s)) continue;
      sample.connected = true;
    }
    for (;;) {
      const hp::DeviceSample previous = sample;
      const hp::PollStatus status = driver.poll(sample, now_s, 0);
      if (status == hp::PollStatus::nothing) break;
      if (status == hp::PollStatus::malformed) continue;
      if (status == hp::PollStatus::disconnected) sample.connected = false;
      if (status == hp::PollStatus::sample && !std::isfinite(sample.position_m[0])) {
        sample = previous;
        continue;
      }
      ++sample.sequence;
      const double t_ms = static_cast<double>(t);
      std::cout << (o.json ? hp::sample_json(name, t_ms, sample) : human_line(name, t_ms, sample)) << "\n";
      if (!sample.connected) break;
    }
  }
  return kOk;
}

int run_monitor(const DevicesOptions& o) {
  if (!o.script.empty()) return play_script(o);
  std::vector<std::unique_ptr<hp::Device>> devices;
  hp::DeviceHandler handler(load_profiles(o));
  if (!o.falcon_firmware.empty()) handler.set_falcon_firmware(o.falcon_firmware);
  {
    for (const hp::DeviceCandidate& c : handler.enumerate()) {
      if (!(c.profile || c.backend == "libusb") || !c.note.empty()) continue;
      std::unique_ptr<hp::Device> d = handler.open(c);
      if (d->state() == hp::DeviceState::absent) {
        std::cerr << "warning: " << static_cast<hp::NullDevice&>(*d).reason() << "\n";
        continue;
      }
      devices.push_back(std::move(d));
    }
  }
  if (devices.empty()) {
    std::cerr << "No supported device to monitor.\n" << kPermissionHint;
    return kOk;
  }
  g_interrupted.store(false);
  auto previous = std::signal(SIGINT, on_sigint);
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::uint64_t> seen(devices.size(), 0);
  // Poll the lock-free slots like the haptic loop would; print each new sample once.
  while (!g_interrupted.load()) {
    const double t_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (o.duration_ms > 0 && t_ms >= static_cast<double>(o.duration_ms)) break;
    for (std::size_t i = 0; i < devices.size(); ++i) {
      const hp::DeviceSample s = devices[i]->latest();
      if (s.sequence == seen[i]) continue;
      seen[i] = s.sequence;
      const std::string& name = devices[i]->info().name;
      std::cout << (o.json ? hp::sample_json(name, t_ms, s) : human_line(name, t_ms, s)) << "\n";
    }
    std::cout.flush();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::signal(SIGINT, previous);
  for (auto& d : devices) d->stop();
  return kOk;
}

}  // namespace

void add_devices_command(CLI::App& root, Commands& commands) {
  auto* app = root.add_subcommand("devices", "List, monitor or decode input devices (SpaceMouse, haptic devices)");
  auto o = std::make_shared<DevicesOptions>();
  auto* monitor = app->add_flag("--monitor", o->monitor, "Print live decoded state of every supported device");
  app->add_flag("--json", o->json, "With --monitor: one JSON object per line (position in mm)")->needs(monitor);
  app->add_option("--duration-ms", o->duration_ms, "With --monitor: stop after N ms (default: until Ctrl-C)")
      ->transform(integer_in(1, 86400000))
      ->needs(monitor);
  app->add_option("--script", o->script, "With --monitor: play a device script file instead of hardware")
      ->needs(monitor);
  app->add_option("--decode", o->decode,
                  "Decode one report: PROFILE (name or .toml path) and HEXBYTES (one argument, or one per byte)")
      ->expected(2, 4096)
      ->excludes(monitor);
  app->add_flag("--all", o->all, "Also list HID devices no profile matches");
  app->add_option("--profiles", o->profile_dir, "Profile directory (default: $HYSIM_PROFILE_DIR or the shipped ones)");
  app->add_option("--falcon-firmware", o->falcon_firmware, "Firmware file for the Novint Falcon");
  commands.push_back({app, [o] {
                        if (!o->decode.empty()) return run_decode(*o);
                        if (o->monitor) return run_monitor(*o);
                        return run_list(*o);
                      }});
}

}  // namespace hysim::engine
