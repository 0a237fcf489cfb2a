#include "haptics/profile.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "base/text_file.hpp"

#ifndef HYSIM_HAPTICS_PROFILE_DIR
#define HYSIM_HAPTICS_PROFILE_DIR "haptics/profiles"
#endif

namespace hysim::haptics {
namespace {

struct NamedTarget {
  const char* name;
  Target target;
  Dimension dimension;
};

constexpr NamedTarget kTargets[] = {
    {"none", Target::none, Dimension::none},
    {"position.x", Target::position_x, Dimension::length},
    {"position.y", Target::position_y, Dimension::length},
    {"position.z", Target::position_z, Dimension::length},
    {"orientation.w", Target::orientation_w, Dimension::none},
    {"orientation.x", Target::orientation_x, Dimension::none},
    {"orientation.y", Target::orientation_y, Dimension::none},
    {"orientation.z", Target::orientation_z, Dimension::none},
    {"translation_rate.x", Target::translation_rate_x, Dimension::none},
    {"translation_rate.y", Target::translation_rate_y, Dimension::none},
    {"translation_rate.z", Target::translation_rate_z, Dimension::none},
    {"rotation_rate.x", Target::rotation_rate_x, Dimension::none},
    {"rotation_rate.y", Target::rotation_rate_y, Dimension::none},
    {"rotation_rate.z", Target::rotation_rate_z, Dimension::none},
    {"lens_rotation", Target::lens_rotation, Dimension::angle},
    {"oblique_angle", Target::oblique_angle, Dimension::angle},
    {"gripper", Target::gripper, Dimension::none},
    {"inflow", Target::inflow, Dimension::none},
    {"outflow", Target::outflow, Dimension::none},
    {"buttons", Target::buttons, Dimension::count},
    {"force.x", Target::force_x, Dimension::force},
    {"force.y", Target::force_y, Dimension::force},
    {"force.z", Target::force_z, Dimension::force},
    {"torque.x", Target::torque_x, Dimension::torque},
    {"torque.y", Target::torque_y, Dimension::torque},
    {"torque.z", Target::torque_z, Dimension::torque},
    {"spec.max_force", Target::spec_max_force, Dimension::force},
    {"spec.max_torque", Target::spec_max_torque, Dimension::torque},
    {"spec.max_stiffness", Target::spec_max_stiffness, Dimension::stiffness},
    {"spec.max_damping", Target::spec_max_damping, Dimension::damping},
    {"spec.device_damping", Target::spec_device_damping, Dimension::damping},
    {"spec.workspace_radius", Target::spec_workspace_radius, Dimension::length},
    {"spec.sensed_dof", Target::spec_sensed_dof, Dimension::none},
    {"spec.actuated_dof", Target::spec_actuated_dof, Dimension::none},
};

struct NamedUnit {
  const char* name;
  double to_si;
  Dimension dimension;
};

constexpr NamedUnit kUnits[] = {
    {"1", 1.0, Dimension::none},
    {"m", 1.0, Dimension::length},
    {"mm", 1e-3, Dimension::length},
    {"um", 1e-6, Dimension::length},
    {"rad", 1.0, Dimension::angle},
    {"mrad", 1e-3, Dimension::angle},
    {"deg", std::numbers::pi / 180.0, Dimension::angle},
    {"N", 1.0, Dimension::force},
    {"mN", 1e-3, Dimension::force},
    {"N*m", 1.0, Dimension::torque},
    {"mN*m", 1e-3, Dimension::torque},
    {"N/m", 1.0, Dimension::stiffness},
    {"N*s/m", 1.0, Dimension::damping},
    {"mN*s/m", 1e-3, Dimension::damping},
};

struct NamedType {
  const char* name;
  FieldType type;
};

constexpr NamedType kTypes[] = {{"u8", FieldType::u8},       {"i8", FieldType::i8},       {"u16le", FieldType::u16le},
                                {"i16le", FieldType::i16le}, {"u16be", FieldType::u16be}, {"i16be", FieldType::i16be},
                                {"u32le", FieldType::u32le}, {"i32le", FieldType::i32le}, {"f32le", FieldType::f32le},
                                {"bits", FieldType::bits}};

// A parse failure with the line it refers to; thrown inside this file only, caught at the boundary.
struct ProfileError {
  std::string message;
  std::int64_t line = 0;
};

[[noreturn]] void fail(const toml::node* node, const std::string& message) {
  throw ProfileError{message, node ? static_cast<std::int64_t>(node->source().begin.line) : 0};
}

template <class Names>
std::string allowed(const Names& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + std::string(n.name);
  return out;
}

std::string get_string(const toml::table& t, std::string_view key, std::string_view context, bool required,
                       std::string fallback = {}) {
  const toml::node* node = t.get(key);
  if (!node) {
    if (required) fail(&t, std::string(context) + ": missing '" + std::string(key) + "'");
    return fallback;
  }
  if (!node->is_string()) fail(node, std::string(context) + "." + std::string(key) + ": must be a string");
  return std::string(*node->value<std::string>());
}

double get_number(const toml::table& t, std::string_view key, std::string_view context, bool required, double fallback,
                  double lo, double hi) {
  const toml::node* node = t.get(key);
  if (!node) {
    if (required) fail(&t, std::string(context) + ": missing '" + std::string(key) + "'");
    return fallback;
  }
  std::optional<double> v = node->value<double>();
  if (!v || !(node->is_integer() || node->is_floating_point()) || !std::isfinite(*v))
    fail(node, std::string(context) + "." + std::string(key) + ": must be a finite number");
  if (*v < lo || *v > hi) {
    std::ostringstream os;
    os << context << "." << key << " = " << *v << ": out of range [" << lo << ", " << hi << "]";
    fail(node, os.str());
  }
  return *v;
}

std::int64_t get_int(const toml::table& t, std::string_view key, std::string_view context, bool required,
                     std::int64_t fallback, std::int64_t lo, std::int64_t hi) {
  const toml::node* node = t.get(key);
  if (!node) {
    if (required) fail(&t, std::string(context) + ": missing '" + std::string(key) + "'");
    return fallback;
  }
  if (!node->is_integer()) fail(node, std::string(context) + "." + std::string(key) + ": must be an integer");
  const std::int64_t v = *node->value<std::int64_t>();
  if (v < lo || v > hi)
    fail(node, std::string(context) + "." + std::string(key) + " = " + std::to_string(v) + ": out of range [" +
                   std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

const toml::array* get_array(const toml::table& t, std::string_view key, std::string_view context) {
  const toml::node* node = t.get(key);
  if (!node) return nullptr;
  if (!node->is_array()) fail(node, std::string(context) + "." + std::string(key) + ": must be an array");
  return node->as_array();
}

const toml::table& as_table(const toml::node& node, const std::string& context) {
  if (!node.is_table()) fail(&node, context + ": must be a table");
  return *node.as_table();
}

Dimension target_dimension(Target target) {
  for (const auto& t : kTargets)
    if (t.target == target) return t.dimension;
  return Dimension::none;
}

Field parse_field(const toml::table& t, const std::string& context, bool is_output) {
  Field f;
  f.name = get_string(t, "name", context, true);
  const std::string ctx = context + " '" + f.name + "'";
  f.offset = static_cast<std::size_t>(get_int(t, "offset", ctx, true, 0, 0, 4095));
  const std::string type = get_string(t, "type", ctx, true);
  auto ty = std::find_if(std::begin(kTypes), std::end(kTypes), [&](const NamedType& n) { return type == n.name; });
  if (ty == std::end(kTypes)) fail(t.get("type"), ctx + ".type '" + type + "': allowed " + allowed(kTypes));
  f.type = ty->type;
  const std::string target = get_string(t, "target", ctx, true);
  auto ta =
      std::find_if(std::begin(kTargets), std::end(kTargets), [&](const NamedTarget& n) { return target == n.name; });
  if (ta == std::end(kTargets)) fail(t.get("target"), ctx + ".target '" + target + "': allowed " + allowed(kTargets));
  f.target = ta->target;
  const bool output_target = f.target >= Target::force_x && f.target <= Target::torque_z;
  if (is_output != output_target && f.target != Target::none)
    fail(t.get("target"),
         ctx + ".target '" + target + "': " +
             (is_output ? "output reports carry force.* / torque.*" : "force targets belong in output reports"));
  if (f.type == FieldType::bits) {
    if (f.target != Target::buttons && f.target != Target::none)
      fail(t.get("type"), ctx + ": type 'bits' only maps to target 'buttons'");
    f.bit = static_cast<unsigned>(get_int(t, "bit", ctx, false, 0, 0, 7));
    f.count = static_cast<unsigned>(get_int(t, "count", ctx, true, 0, 1, 32));
    f.first_button = static_cast<unsigned>(get_int(t, "first_button", ctx, false, 0, 0, 31));
    if (f.first_button + f.count > 32) fail(t.get("count"), ctx + ": first_button + count exceeds 32 buttons");
    return f;
  }
  if (f.target == Target::buttons) fail(t.get("target"), ctx + ": target 'buttons' needs type 'bits'");
  f.scale = get_number(t, "scale", ctx, false, 1.0, -1e12, 1e12);
  if (f.scale == 0.0) fail(t.get("scale"), ctx + ".scale: must not be 0");
  f.units = get_string(t, "units", ctx, false, "1");
  auto un = std::find_if(std::begin(kUnits), std::end(kUnits), [&](const NamedUnit& n) { return f.units == n.name; });
  if (un == std::end(kUnits)) fail(t.get("units"), ctx + ".units '" + f.units + "': allowed " + allowed(kUnits));
  if (f.target != Target::none && un->dimension != target_dimension(f.target))
    fail(t.get("units"), ctx + ".units '" + f.units + "' does not fit target '" + target + "'");
  f.to_si = un->to_si;
  f.dead_zone = get_number(t, "dead_zone", ctx, false, 0.0, 0.0, 1e12);
  return f;
}

ReportLayout parse_report(const toml::table& t, const std::string& context, bool is_output) {
  ReportLayout r;
  r.report_id = static_cast<std::uint8_t>(get_int(t, "report_id", context, true, 0, 0, 255));
  r.size = static_cast<std::size_t>(get_int(t, "size", context, true, 0, 1, 4096));
  const std::string ctx = context + " (report " + std::to_string(r.report_id) + ")";
  const toml::array* fields = get_array(t, "field", ctx);
  if (!fields || fields->empty()) fail(&t, ctx + ": needs at least one [[...field]]");
  for (const toml::node& n : *fields) {
    Field f = parse_field(as_table(n, ctx + " field"), ctx + " field", is_output);
    const std::size_t first = r.report_id != 0 ? 1 : 0;
    if (f.offset < first) fail(&n, ctx + " field '" + f.name + "': offset 0 is the report ID byte");
    if (f.offset + field_bytes(f) > r.size)
      fail(&n, ctx + " field '" + f.name + "': offset " + std::to_string(f.offset) + " + " +
                   std::to_string(field_bytes(f)) + " bytes exceeds report size " + std::to_string(r.size));
    r.fields.push_back(std::move(f));
  }
  return r;
}

std::vector<std::uint8_t> parse_bytes(const toml::node& node, const std::string& context) {
  const toml::array* a = node.as_array();
  if (!a || a->empty()) fail(&node, context + ": must be a non-empty array of bytes");
  std::vector<std::uint8_t> out;
  for (const toml::node& b : *a) {
    std::optional<std::int64_t> v = b.value<std::int64_t>();
    if (!b.is_integer() || !v || *v < 0 || *v > 255) fail(&b, context + ": bytes must be integers 0..255");
    out.push_back(static_cast<std::uint8_t>(*v));
  }
  return out;
}

Role parse_role(const toml::table& t) {
  const std::string role = get_string(t, "role", "profile", true);
  if (role == "endoscope") return Role::endoscope;
  if (role == "instrument") return Role::instrument;
  if (role == "both") return Role::both;
  fail(t.get("role"), "profile.role '" + role + "': allowed endoscope, instrument, both");
}

Profile parse(const toml::table& root, const std::string& source) {
  Profile p;
  p.source = source;
  const toml::node* schema = root.get("schema");
  if (!schema) fail(&root, "missing 'schema = 1'");
  if (get_int(root, "schema", "profile", true, 0, 1, 1) != 1) fail(schema, "schema: allowed 1");
  p.name = get_string(root, "name", "profile", true);
  p.description = get_string(root, "description", "profile", false);
  p.spec.model_name = get_string(root, "model", "profile", false, p.name);
  p.spec.manufacturer = get_string(root, "manufacturer", "profile", false);
  p.spec.role = parse_role(root);
  p.oblique_angle_rad =
      get_number(root, "oblique_angle_deg", "profile", false, 0.0, 0.0, 90.0) * std::numbers::pi / 180.0;
  p.stall_timeout_s = get_number(root, "stall_timeout_ms", "profile", false, 0.0, 0.0, 60000.0) * 1e-3;

  if (const toml::node* spec = root.get("spec")) {
    const toml::table& s = as_table(*spec, "spec");
    p.spec.max_force_n = get_number(s, "max_force_n", "spec", false, 0.0, 0.0, 100.0);
    p.spec.max_torque_nm = get_number(s, "max_torque_nm", "spec", false, 0.0, 0.0, 10.0);
    p.spec.max_stiffness_n_per_m = get_number(s, "max_stiffness_n_per_m", "spec", false, 0.0, 0.0, 1e6);
    p.spec.max_damping_n_s_per_m = get_number(s, "max_damping_n_s_per_m", "spec", false, 0.0, 0.0, 1e4);
    p.spec.device_damping_n_s_per_m = get_number(s, "device_damping_n_s_per_m", "spec", false, 0.0, 0.0, 1e4);
    p.spec.workspace_radius_m = get_number(s, "workspace_radius_m", "spec", false, 0.0, 0.0, 10.0);
    p.spec.sensed_dof = static_cast<int>(get_int(s, "sensed_dof", "spec", false, 0, 0, 12));
    p.spec.actuated_dof = static_cast<int>(get_int(s, "actuated_dof", "spec", false, 0, 0, 12));
  }

  const toml::array* matches = get_array(root, "match", "profile");
  if (!matches || matches->empty()) fail(&root, "profile: needs at least one [[match]] (vendor_id, product_id)");
  for (const toml::node& n : *matches) {
    const toml::table& m = as_table(n, "match");
    DeviceMatch d;
    d.vendor_id = static_cast<std::uint16_t>(get_int(m, "vendor_id", "match", true, 0, 0, 0xffff));
    d.product_id = static_cast<std::uint16_t>(get_int(m, "product_id", "match", true, 0, 0, 0xffff));
    d.usage_page = static_cast<std::uint16_t>(get_int(m, "usage_page", "match", false, 0, 0, 0xffff));
    d.usage = static_cast<std::uint16_t>(get_int(m, "usage", "match", false, 0, 0, 0xffff));
    d.model = get_string(m, "model", "match", false, p.spec.model_name);
    p.matches.push_back(std::move(d));
  }
  if (const toml::array* inputs = get_array(root, "input", "profile"))
    for (const toml::node& n : *inputs) p.inputs.push_back(parse_report(as_table(n, "input"), "input", false));
  if (p.inputs.empty()) fail(&root, "profile: needs at least one [[input]] report");
  if (const toml::array* outputs = get_array(root, "output", "profile"))
    for (const toml::node& n : *outputs) p.outputs.push_back(parse_report(as_table(n, "output"), "output", true));
  if (p.outputs.size() > 1) fail(&root, "profile: at most one [[output]] force report");
  if (!p.outputs.empty() && p.spec.actuated_dof == 0)
    fail(root.get("output"), "profile: an [[output]] force report needs spec.actuated_dof > 0");
  if (!p.outputs.empty() && !(p.spec.max_force_n > 0.0))
    fail(root.get("output"), "profile: an [[output]] force report needs spec.max_force_n > 0");
  if (const toml::array* features = get_array(root, "feature", "profile"))
    for (const toml::node& n : *features) p.features.push_back(parse_report(as_table(n, "feature"), "feature", false));
  if (const toml::array* fixed = get_array(root, "on_open", "profile"))
    for (const toml::node& n : *fixed) {
      const toml::table& f = as_table(n, "on_open");
      FixedReport r;
      r.name = get_string(f, "name", "on_open", true);
      const toml::node* bytes = f.get("bytes");
      if (!bytes) fail(&f, "on_open '" + r.name + "': missing 'bytes'");
      r.bytes = parse_bytes(*bytes, "on_open '" + r.name + "'.bytes");
      p.on_open.push_back(std::move(r));
    }
  return p;
}

}  // namespace

std::size_t field_bytes(const Field& field) {
  switch (field.type) {
    case FieldType::u8:
    case FieldType::i8:
      return 1;
    case FieldType::u16le:
    case FieldType::i16le:
    case FieldType::u16be:
    case FieldType::i16be:
      return 2;
    case FieldType::u32le:
    case FieldType::i32le:
    case FieldType::f32le:
      return 4;
    case FieldType::bits:
      return (field.bit + field.count + 7) / 8;
  }
  return 1;
}

const char* to_string(Target target) {
  for (const auto& t : kTargets)
    if (t.target == target) return t.name;
  return "?";
}

const char* to_string(FieldType type) {
  for (const auto& t : kTypes)
    if (t.type == type) return t.name;
  return "?";
}

Expected<Profile> parse_profile(std::string_view toml_text, const std::string& source_name) {
  try {
    toml::table root = toml::parse(toml_text, source_name);
    return parse(root, source_name);
  } catch (const toml::parse_error& e) {
    return base::fail(source_name + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  } catch (const ProfileError& e) {
    return base::fail(source_name + ":" + std::to_string(e.line) + ": " + e.message);
  }
}

Expected<Profile> load_profile_file(const std::string& path) {
  auto file = base::read_text_file(path, kMaxProfileBytes);
  if (file.problem)
    return base::fail(path + ": " + *file.problem + " (allowed: a device profile file, .toml, at most " +
                      std::to_string(kMaxProfileBytes) + " bytes)");
  return parse_profile(file.text, path);
}

ProfileSet load_profile_dir(const std::string& directory) {
  ProfileSet set;
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory, ec))
    if (entry.path().extension() == ".toml") files.push_back(entry.path());
  if (ec) {
    set.errors.push_back(directory + ": cannot read profile directory (" + ec.message() + ")");
    return set;
  }
  std::sort(files.begin(), files.end());  // deterministic order: first match wins
  for (const auto& f : files) {
    Expected<Profile> r = load_profile_file(f.string());
    if (r)
      set.profiles.push_back(std::move(*r));
    else
      set.errors.push_back(r.error().message);
  }
  return set;
}

std::string default_profile_dir() {
  if (const char* env = std::getenv("HYSIM_PROFILE_DIR"); env && *env) return env;
  return HYSIM_HAPTICS_PROFILE_DIR;
}

const Profile* find_profile(const ProfileSet& set, std::string_view name) {
  for (const Profile& p : set.profiles)
    if (p.name == name) return &p;
  return nullptr;
}

const DeviceMatch* find_match(const Profile& profile, std::uint16_t vendor_id, std::uint16_t product_id,
                              std::uint16_t usage_page, std::uint16_t usage) {
  for (const DeviceMatch& m : profile.matches) {
    if (m.vendor_id != vendor_id || m.product_id != product_id) continue;
    // Filter on usage where both sides know it (hidapi reports one entry per top-level collection).
    if (m.usage_page != 0 && usage_page != 0 && m.usage_page != usage_page) continue;
    if (m.usage != 0 && usage != 0 && m.usage != usage) continue;
    return &m;
  }
  return nullptr;
}

}  // namespace hysim::haptics
