#include "scenarios/case.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "base/text_file.hpp"
#include "scenarios/case_bounds.hpp"
#include "scenarios/organ_limits.hpp"
#include "scenarios/placement.hpp"
#include "scenarios/seed.hpp"
#include "scenarios/suggest.hpp"

namespace hysim::scenarios {

namespace {

using namespace std::string_view_literals;

std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string in_quotes(std::string_view s) { return "\"" + std::string(s) + "\""; }

std::string join(std::span<const std::string_view> items, std::string_view sep = ", ") {
  std::string out;
  for (const auto item : items) {
    if (!out.empty()) out += sep;
    out += item;
  }
  return out;
}

std::string join_quoted(std::span<const std::string_view> items) {
  std::string out;
  for (const auto item : items) {
    if (!out.empty()) out += " | ";
    out += in_quotes(item);
  }
  return out;
}

std::string_view type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

std::string limit_text(const Limit& limit, std::string_view unit) {
  std::string out = num(limit.lo) + " to " + (limit.hi_open ? "below " : "") + num(limit.hi);
  if (!unit.empty()) out += " " + std::string(unit);
  return out;
}

// A range end as a diagnostic quotes it.
std::string show(double v) { return num(v); }
std::string show(std::int64_t v) { return std::to_string(v); }

SourcePos to_pos(const toml::source_region& region) {
  return {std::max<std::uint32_t>(1, region.begin.line), std::max<std::uint32_t>(1, region.begin.column)};
}

// Collects diagnostics for one file.
class Checker {
 public:
  Checker(std::string file, std::vector<Diagnostic>& out) : file_(std::move(file)), out_(out) {}

  void error(SourcePos pos, std::string path, std::string message, std::string allowed = {}) {
    out_.push_back({file_, pos.line, pos.column, std::move(path), std::move(message), std::move(allowed)});
  }
  void error(const toml::node& node, std::string path, std::string message, std::string allowed = {}) {
    error(to_pos(node.source()), std::move(path), std::move(message), std::move(allowed));
  }
  std::size_t count() const { return out_.size(); }

  // Reports every key of `table` not in `allowed`, with the closest allowed key as a suggestion.
  void check_keys(const toml::table& table, const std::string& path, std::span<const std::string_view> allowed) {
    for (auto&& [key, value] : table) {
      const std::string_view name = key.str();
      if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
      std::string message = "unknown key";
      if (const auto guess = did_you_mean(name, allowed)) message += "; did you mean '" + *guess + "'?";
      error(to_pos(key.source()), child(path, name), message, join(allowed));
    }
  }

  void missing(const toml::node& table, const std::string& path, std::string_view key, std::string why,
               std::string allowed) {
    error(table, child(path, key), "missing required key" + (why.empty() ? std::string() : ": " + why), allowed);
  }

  static std::string child(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : path + "." + std::string(key);
  }

  // A finite number inside `limit`.
  std::optional<double> number(const toml::node& node, const std::string& path, const Limit& limit,
                               std::string_view unit) {
    double v = 0.0;
    if (const auto* i = node.as_integer())
      v = static_cast<double>(i->get());
    else if (const auto* f = node.as_floating_point())
      v = f->get();
    else {
      error(node, path, "expected a number, got " + std::string(type_name(node)), limit_text(limit, unit));
      return std::nullopt;
    }
    if (!std::isfinite(v)) {
      error(node, path, "not a finite number", limit_text(limit, unit));
      return std::nullopt;
    }
    if (!limit.contains(v)) {
      error(node, path, num(v) + (unit.empty() ? "" : " " + std::string(unit)) + " is out of range",
            limit_text(limit, unit));
      return std::nullopt;
    }
    return v;
  }

  // A { min = ..., max = ... } table at `node` whose ends `read_end(end_node, end_path)` reads and
  // checks (reporting its own errors; `end_allowed` says what an end may be): both ends, no other
  // key, min <= max. The one range reader of the case format, for numbers and integers alike.
  template <class T, class ReadEnd>
  std::optional<std::pair<T, T>> min_max(const toml::node& node, const std::string& path,
                                         const std::string& end_allowed, ReadEnd read_end) {
    const auto* table = node.as_table();
    if (!table) return std::nullopt;
    static constexpr std::array<std::string_view, 2> kKeys{"min", "max"};
    const std::size_t before = count();
    check_keys(*table, path, kKeys);
    const toml::node* lo_node = table->get("min");
    const toml::node* hi_node = table->get("max");
    if (!lo_node) missing(node, path, "min", "a range needs both ends", end_allowed);
    if (!hi_node) missing(node, path, "max", "a range needs both ends", end_allowed);
    std::optional<T> lo, hi;
    if (lo_node) lo = read_end(*lo_node, child(path, "min"));
    if (hi_node) hi = read_end(*hi_node, child(path, "max"));
    if (count() != before || !lo || !hi) return std::nullopt;
    if (*lo > *hi) {
      error(node, path, "min " + show(*lo) + " is greater than max " + show(*hi), "min <= max");
      return std::nullopt;
    }
    return std::pair<T, T>{*lo, *hi};
  }

  // A number, or a { min, max } table of numbers, inside `limit`.
  std::optional<Range> range(const toml::node& node, const std::string& path, const Limit& limit,
                             std::string_view unit) {
    const std::string allowed = limit_text(limit, unit) + ", as a number or { min = ..., max = ... }";
    if (node.is_number()) {
      const auto v = number(node, path, limit, unit);
      if (!v) return std::nullopt;
      return Range{*v, *v};
    }
    if (!node.is_table()) {
      error(node, path, "expected a number or a { min, max } range, got " + std::string(type_name(node)), allowed);
      return std::nullopt;
    }
    const auto ends = min_max<double>(node, path, limit_text(limit, unit), [&](const toml::node& end, std::string p) {
      return number(end, p, limit, unit);
    });
    if (!ends) return std::nullopt;
    return Range{ends->first, ends->second};
  }

  // A { min, max } table of integers inside [lo, hi].
  std::optional<std::pair<std::int64_t, std::int64_t>> integer_range(const toml::node& node, const std::string& path,
                                                                     std::int64_t lo, std::int64_t hi) {
    return min_max<std::int64_t>(node, path, integer_allowed(lo, hi),
                                 [&](const toml::node& end, std::string p) { return integer(end, p, lo, hi); });
  }

  static std::string integer_allowed(std::int64_t lo, std::int64_t hi) {
    return "an integer " + std::to_string(lo) + " to " + std::to_string(hi);
  }

  // An integer inside [lo, hi].
  std::optional<std::int64_t> integer(const toml::node& node, const std::string& path, std::int64_t lo,
                                      std::int64_t hi) {
    const std::string allowed = integer_allowed(lo, hi);
    const auto* i = node.as_integer();
    if (!i) {
      error(node, path, "expected an integer, got " + std::string(type_name(node)), allowed);
      return std::nullopt;
    }
    if (i->get() < lo || i->get() > hi) {
      error(node, path, std::to_string(i->get()) + " is out of range", allowed);
      return std::nullopt;
    }
    return i->get();
  }

  // One of `options`, with a suggestion when misspelt.
  std::optional<std::string> choice(const toml::node& node, const std::string& path,
                                    std::span<const std::string_view> options) {
    const auto* s = node.as_string();
    if (!s) {
      error(node, path, "expected a string, got " + std::string(type_name(node)), join_quoted(options));
      return std::nullopt;
    }
    const std::string& value = s->get();
    if (std::find(options.begin(), options.end(), value) != options.end()) return value;
    std::string message = in_quotes(value) + " is not a known value";
    if (const auto guess = did_you_mean(value, options)) message += "; did you mean " + in_quotes(*guess) + "?";
    error(node, path, message, join_quoted(options));
    return std::nullopt;
  }

  // Printable text: a title is one line; a briefing may have line breaks and tabs. Escape
  // sequences and other control characters never reach the trainee's terminal or window.
  std::optional<std::string> text(const toml::node& node, const std::string& path, std::size_t max_chars,
                                  bool multi_line) {
    const std::string allowed = "a non-empty string of at most " + std::to_string(max_chars) + " characters" +
                                (multi_line ? ", without control characters but line breaks and tabs"
                                            : " on one line, without control characters");
    const auto* s = node.as_string();
    if (!s) {
      error(node, path, "expected a string, got " + std::string(type_name(node)), allowed);
      return std::nullopt;
    }
    const auto& value = s->get();
    if (value.find_first_not_of(" \t\r\n") == std::string::npos) {
      error(node, path, "is empty", allowed);
      return std::nullopt;
    }
    if (value.size() > max_chars) {
      error(node, path, "is " + std::to_string(value.size()) + " characters long", allowed);
      return std::nullopt;
    }
    for (std::size_t i = 0; i < value.size(); ++i) {
      const auto c = static_cast<unsigned char>(value[i]);
      const bool allowed_break = multi_line && (c == '\n' || c == '\t' || c == '\r');
      if ((c < 0x20 || c == 0x7f) && !allowed_break) {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02x", c);
        error(node, path, "has the control character " + std::string(code) + " at character " + std::to_string(i + 1),
              allowed);
        return std::nullopt;
      }
    }
    return value;
  }

 private:
  std::string file_;
  std::vector<Diagnostic>& out_;
};

constexpr std::array<std::string_view, 8> kRootKeys{"format", "title", "briefing",  "seed",
                                                    "task",   "organ", "pathology", "fluid"};
constexpr std::array<std::string_view, 4> kTaskKeys{"kind", "time_limit_s", "energy", "on_perforation"};
// [task] on_perforation: what a perforation does to the procedure (docs/session.md, The scope and the wall).
constexpr std::array<std::string_view, 2> kOnPerforation{"end", "continue"};
constexpr std::array<std::string_view, 4> kFluidKeys{"medium", "mean_arterial_pressure_mmhg", "deficit_warning_ml",
                                                     "deficit_stop_ml"};
constexpr std::array<std::string_view, 3> kTaskKinds{"inspect", "find-and-identify", "resect"};
constexpr std::array<std::string_view, 5> kPolypOnly{"length_mm", "width_mm", "widths_mm", "base", "split_tip"};
constexpr std::array<std::string_view, 3> kMyomaOnly{"diameter_mm", "figo", "intramural_fraction"};
constexpr std::array<std::string_view, 3> kTypes{"myoma", "polyp", "random"};
constexpr std::array<std::string_view, 3> kBases{"sessile", "pedunculated", "random"};
constexpr Limit kTimeLimitS{30.0, 7200.0};
constexpr double kDefaultTimeLimitS = 600.0;

// One [[pathology]] entry as its fields are read into it.
struct PathologyEntry {
  Checker& check;
  const std::string& path;
  PathologySpec spec;
  bool type_ok = false;     // `type` given and known
  bool figo_given = false;  // `figo` given (else the intramural fraction decides the FIGO type)

  std::string key_path(std::string_view key) const { return Checker::child(path, key); }
};

// The parser of one key of a [[pathology]] entry, given the key's value.
struct PathologyField {
  std::string_view key;
  void (*parse)(PathologyEntry&, const toml::node&, const PathologyField&);
  std::optional<Range> PathologySpec::*range = nullptr;  // range keys: where the range goes
  Limit limit{};                                         // range keys: the allowed values
  std::string_view unit{};                               // range keys: their unit
};

void parse_type(PathologyEntry& e, const toml::node& node, const PathologyField&) {
  if (const auto type = e.check.choice(node, e.key_path("type"), kTypes)) {
    e.type_ok = true;
    if (*type == "myoma") e.spec.type = PathologyType::myoma;
    if (*type == "polyp") e.spec.type = PathologyType::polyp;
  }
}

void parse_count(PathologyEntry& e, const toml::node& node, const PathologyField&) {
  const std::string allowed = "an integer 1 to " + std::to_string(kMaxPathologies) +
                              ", { min = ..., max = ... }, or \"random\" (20 % multiple)";
  if (const auto* s = node.as_string()) {
    if (s->get() == "random")
      e.spec.count = {1, 3, true};
    else
      e.check.error(node, e.key_path("count"), in_quotes(s->get()) + " is not a count", allowed);
  } else if (node.is_table()) {
    if (const auto ends = e.check.integer_range(node, e.key_path("count"), 1, kMaxPathologies))
      e.spec.count = {static_cast<int>(ends->first), static_cast<int>(ends->second), false};
  } else if (const auto n = e.check.integer(node, e.key_path("count"), 1, kMaxPathologies)) {
    e.spec.count = {static_cast<int>(*n), static_cast<int>(*n), false};
  }
}

void parse_location(PathologyEntry& e, const toml::node& node, const PathologyField&) {
  std::vector<std::string_view> options(region_names().begin(), region_names().end());
  options.push_back("random");
  const std::string path = e.key_path("location");
  if (node.is_string()) {
    if (const auto region = e.check.choice(node, path, options); region && *region != "random")
      e.spec.regions.push_back(*region);
  } else if (const auto* list = node.as_array()) {
    if (list->empty()) e.check.error(node, path, "empty list", "one or more of " + join_quoted(region_names()));
    for (std::size_t i = 0; i < list->size(); ++i) {
      const std::string item_path = path + "[" + std::to_string(i) + "]";
      if (const auto region = e.check.choice(*list->get(i), item_path, region_names())) {
        if (std::find(e.spec.regions.begin(), e.spec.regions.end(), *region) != e.spec.regions.end())
          e.check.error(*list->get(i), item_path, in_quotes(*region) + " is listed twice", "each region once");
        e.spec.regions.push_back(*region);
      }
    }
  } else {
    e.check.error(node, path, "expected a region name or a list of them, got " + std::string(type_name(node)),
                  join_quoted(options));
  }
}

// A number or { min, max } key: into the field's member of the spec, inside its limit.
void parse_range(PathologyEntry& e, const toml::node& node, const PathologyField& field) {
  e.spec.*field.range = e.check.range(node, e.key_path(field.key), field.limit, field.unit);
}

void parse_widths(PathologyEntry& e, const toml::node& node, const PathologyField&) {
  const std::string path = e.key_path("widths_mm");
  const auto* list = node.as_array();
  if (!list || list->size() != 2) {
    e.check.error(node, path, "expected two widths [w1, w2]",
                  "[w1, w2], each " + limit_text(kPolypWidthMm, "mm") + " or { min, max }");
    return;
  }
  e.spec.width1_mm = e.check.range(*list->get(0), path + "[0]", kPolypWidthMm, "mm");
  e.spec.width2_mm = e.check.range(*list->get(1), path + "[1]", kPolypWidthMm, "mm");
}

void parse_base(PathologyEntry& e, const toml::node& node, const PathologyField&) {
  if (const auto base = e.check.choice(node, e.key_path("base"), kBases)) {
    if (*base == "sessile") e.spec.base = PolypBase::sessile;
    if (*base == "pedunculated") e.spec.base = PolypBase::pedunculated;
  }
}

void parse_split_tip(PathologyEntry& e, const toml::node& node, const PathologyField&) {
  if (const auto* b = node.as_boolean())
    e.spec.split_tip = b->get() ? SplitTip::yes : SplitTip::no;
  else if (node.is_string() && node.as_string()->get() == "random")
    e.spec.split_tip = SplitTip::random;
  else
    e.check.error(node, e.key_path("split_tip"),
                  "expected true, false or \"random\", got " + std::string(type_name(node)),
                  "true | false | \"random\"");
}

// The perturbation: a list of { amplitude, length } octaves, fixed values, at most 8, amplitudes
// summing to at most 0.25 (the designer's limits, pathology::validate).
void parse_perturbation(PathologyEntry& e, const toml::node& node, const PathologyField&) {
  const std::string path = e.key_path("perturbation");
  const std::string allowed =
      "a list of at most 8 { amplitude = 0 to 0.25, length = 0.01 to 0.5 } (amplitudes summing to at most 0.25), "
      "or [] for none";
  const auto* list = node.as_array();
  if (!list) {
    e.check.error(node, path, "expected a list of octaves, got " + std::string(type_name(node)), allowed);
    return;
  }
  if (list->size() > 8) {
    e.check.error(node, path, std::to_string(list->size()) + " octaves", allowed);
    return;
  }
  static constexpr std::array<std::string_view, 2> kOctaveKeys{"amplitude", "length"};
  std::vector<pathology::PerturbationOctave> octaves;
  bool ok = true;
  double total = 0.0;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string item = path + "[" + std::to_string(i) + "]";
    const auto* table = list->get(i)->as_table();
    if (!table) {
      e.check.error(*list->get(i), item, "expected { amplitude = ..., length = ... }", allowed);
      ok = false;
      continue;
    }
    const std::size_t before = e.check.count();
    e.check.check_keys(*table, item, kOctaveKeys);
    const toml::node* a = table->get("amplitude");
    const toml::node* l = table->get("length");
    if (!a) e.check.missing(*list->get(i), item, "amplitude", "", "0 to 0.25 (relative to the local radius)");
    if (!l) e.check.missing(*list->get(i), item, "length", "", "0.01 to 0.5 (relative to the grid)");
    std::optional<double> amplitude, length;
    if (a) amplitude = e.check.number(*a, item + ".amplitude", Limit{0.0, 0.25}, "");
    if (l) length = e.check.number(*l, item + ".length", Limit{0.01, 0.5}, "");
    if (e.check.count() != before || !amplitude || !length) {
      ok = false;
      continue;
    }
    total += *amplitude;
    octaves.push_back({*amplitude, *length});
  }
  if (ok && total > 0.25 + 1e-12) {
    e.check.error(node, path, "the amplitudes sum to " + num(total), allowed);
    ok = false;
  }
  if (ok) e.spec.perturbation = std::move(octaves);
}

void parse_figo(PathologyEntry& e, const toml::node& node, const PathologyField&) {
  e.figo_given = true;
  const std::string path = e.key_path("figo");
  const std::string allowed = "0 | 1 | 2, a list of them, { min, max }, or \"random\" (86:298:81)";
  unsigned mask = 0;
  if (node.is_string() && node.as_string()->get() == "random") {
    mask = 0b111;
  } else if (const auto* list = node.as_array()) {
    for (std::size_t i = 0; i < list->size(); ++i)
      if (const auto t = e.check.integer(*list->get(i), path + "[" + std::to_string(i) + "]", 0, 2)) mask |= 1u << *t;
    if (list->empty()) e.check.error(node, path, "empty list", allowed);
  } else if (node.is_table()) {
    if (const auto ends = e.check.integer_range(node, path, 0, 2))
      for (auto k = ends->first; k <= ends->second; ++k) mask |= 1u << k;
  } else if (node.is_integer()) {
    if (const auto k = e.check.integer(node, path, 0, 2)) mask = 1u << *k;
  } else {
    e.check.error(node, path, "expected a FIGO type, got " + std::string(type_name(node)), allowed);
  }
  if (mask != 0) e.spec.figo_mask = mask;
}

// Every key of a [[pathology]] entry and its parser, in the order they are read (widths_mm after
// width_mm: both give the first width).
constexpr std::array<PathologyField, 14> kPathologyFields{{
    {"type", parse_type},
    {"count", parse_count},
    {"location", parse_location},
    {"length_mm", parse_range, &PathologySpec::length_mm, kPolypLengthMm, "mm"},
    {"width_mm", parse_range, &PathologySpec::width1_mm, kPolypWidthMm, "mm"},
    {"widths_mm", parse_widths},
    {"base", parse_base},
    {"split_tip", parse_split_tip},
    {"diameter_mm", parse_range, &PathologySpec::diameter_mm, kMyomaDiameterMm, "mm"},
    {"figo", parse_figo},
    {"intramural_fraction", parse_range, &PathologySpec::intramural_fraction, kIntramuralFraction, ""},
    {"stalk_width_mm", parse_range, &PathologySpec::stalk_width_mm, kStalkWidthMm, "mm"},
    {"stalk_length_mm", parse_range, &PathologySpec::stalk_length_mm, kStalkLengthMm, "mm"},
    {"perturbation", parse_perturbation},
}};
constexpr auto kPathologyKeys = [] {
  std::array<std::string_view, kPathologyFields.size()> keys{};
  for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = kPathologyFields[i].key;
  return keys;
}();

// Parses one [[pathology]] entry; nullopt when any of its fields is wrong.
std::optional<PathologySpec> parse_pathology(Checker& check, const toml::table& table, const std::string& path) {
  const std::size_t before = check.count();
  check.check_keys(table, path, kPathologyKeys);
  PathologyEntry entry{check, path, {}};
  PathologySpec& spec = entry.spec;
  spec.where = to_pos(table.source());
  spec.location_where = spec.where;
  std::map<std::string_view, SourcePos> at;  // where each given key's value is
  for (auto&& [key, value] : table) {
    for (const auto known : kPathologyKeys)
      if (key.str() == known) at[known] = to_pos(key.source());
  }
  const auto key_path = [&](std::string_view key) { return Checker::child(path, key); };

  if (!table.get("type")) check.missing(table, path, "type", "", join_quoted(kTypes));
  if (table.get("location")) spec.location_where = at["location"];
  for (const PathologyField& field : kPathologyFields)
    if (const auto* node = table.get(field.key)) field.parse(entry, *node, field);
  const bool type_ok = entry.type_ok, figo_given = entry.figo_given;
  if (check.count() != before || !type_ok) return std::nullopt;

  // Keys that do not fit the type, the base or the FIGO type.
  const bool may_polyp = !spec.type || *spec.type == PathologyType::polyp;
  const bool may_myoma = !spec.type || *spec.type == PathologyType::myoma;
  for (const auto key : kPolypOnly)
    if (!may_polyp && at.count(key))
      check.error(at[key], key_path(key), "only for polyps, but type = \"myoma\"", "type = \"polyp\" or \"random\"");
  for (const auto key : kMyomaOnly)
    if (!may_myoma && at.count(key))
      check.error(at[key], key_path(key), "only for myomas, but type = \"polyp\"", "type = \"myoma\" or \"random\"");
  if (at.count("width_mm") && at.count("widths_mm"))
    check.error(at["widths_mm"], key_path("widths_mm"), "give either width_mm or widths_mm, not both",
                "width_mm = W (round) or widths_mm = [W1, W2] (elliptical)");
  const bool polyp_stalk = may_polyp && spec.base != PolypBase::sessile;
  const bool myoma_stalk = may_myoma && (spec.figo_mask & 1u) && !(spec.intramural_fraction && !figo_given);
  for (const auto key : {"stalk_width_mm"sv, "stalk_length_mm"sv}) {
    if (!at.count(key) || polyp_stalk || myoma_stalk) continue;
    check.error(at[key], key_path(key), may_polyp ? "a sessile polyp has no stalk" : "only a FIGO 0 myoma has a stalk",
                may_polyp ? "base = \"pedunculated\" or \"random\"" : "figo = 0");
  }
  const auto needs = [&](std::string_view key, std::string_view body, std::string why) {
    if (at.count(key) && !at.count(body))
      check.missing(table, path, body, why, "the body's size as a number or { min, max }");
  };
  if (polyp_stalk) {
    if (!at.count("width_mm") && !at.count("widths_mm"))
      needs("stalk_width_mm", "width_mm", "a stalk width is checked against the polyp's width");
    needs("stalk_length_mm", "length_mm", "a stalk length is checked against the polyp's length");
  }
  if (myoma_stalk) {
    needs("stalk_width_mm", "diameter_mm", "a stalk width is checked against the myoma's diameter");
    needs("stalk_length_mm", "diameter_mm", "a stalk length is checked against the myoma's diameter");
  }
  // FIGO type and intramural fraction must agree: the fraction decides the type.
  if (spec.intramural_fraction && may_myoma) {
    unsigned implied = 0;
    if (spec.intramural_fraction->min < kFigo2MinFraction) implied |= 0b010;
    if (spec.intramural_fraction->max >= kFigo2MinFraction) implied |= 0b100;
    if (!figo_given) {
      spec.figo_mask = implied;
    } else if (spec.figo_mask != implied) {
      check.error(at["figo"], key_path("figo"),
                  "does not match intramural_fraction " + num(spec.intramural_fraction->min) +
                      (spec.intramural_fraction->fixed() ? "" : " to " + num(spec.intramural_fraction->max)) +
                      " (FIGO 0: pedunculated, 1: below 0.5, 2: 0.5 or more)",
                  std::string(implied == 0b110   ? "[1, 2]"
                              : implied == 0b010 ? "1"
                                                 : "2") +
                      " for this fraction");
    }
  }
  if (check.count() != before) return std::nullopt;

  // Internal consistency at every corner of the ranges (the rules grow monotonically, so the
  // corners are the worst cases).
  for (const auto& params : corner_cases(spec)) {
    if (const auto bad = check_consistency(params)) {
      std::string blamed = bad->key;
      if (blamed == "width_mm" && !at.count("width_mm") && at.count("widths_mm")) blamed = "widths_mm";
      const auto it = at.find(blamed);
      check.error(it != at.end() ? it->second : spec.where, key_path(blamed),
                  "inconsistent: " + bad->message +
                      (params.type == PathologyType::myoma && !spec.type   ? " (when drawn as a myoma)"
                       : params.type == PathologyType::polyp && !spec.type ? " (when drawn as a polyp)"
                                                                           : ""),
                  (bad->allowed.empty() ? std::string("what the pathology designer accepts") : bad->allowed) +
                      ", at every value the ranges allow");
      return std::nullopt;
    }
  }
  return spec;
}

// Checks that the pathologies fit the organ at its smallest and the bases fit their regions.
void check_placement(Checker& check, const CaseSpec& spec, const toml::node* pathology_node) {
  OrganValues small;
  for (const auto& p : organ_parameters()) small[std::string(p.name)] = p.min;
  for (const auto& [name, range] : spec.organ) small[name] = range.min;
  const double reach = small["cavity_length"] + small["cervical_canal_length"];
  std::map<std::string, std::pair<double, std::vector<std::size_t>>> fixed;  // region -> (sum of bases, entries)
  double total = 0.0;
  std::vector<std::string> used;
  int instances = 0;
  for (std::size_t i = 0; i < spec.pathologies.size(); ++i) {
    const auto& p = spec.pathologies[i];
    const std::string path = "pathology[" + std::to_string(i) + "]";
    const Bounds bounds = worst_bounds(p);
    instances += p.count.max;
    if (bounds.protrusion_mm > reach)
      check.error(p.where, path,
                  "can reach " + num(bounds.protrusion_mm) +
                      " mm into the cavity, more than cavity and cervical canal "
                      "together (" +
                      num(reach) + " mm in the smallest organ this case allows)",
                  "sizes reaching at most " + num(reach) + " mm");
    std::vector<std::string> regions = p.regions;
    if (regions.empty())
      for (const auto r : region_names())
        if ((p.type != PathologyType::polyp && region_weight(PathologyType::myoma, r) > 0) ||
            (p.type != PathologyType::myoma && region_weight(PathologyType::polyp, r) > 0))
          regions.emplace_back(r);
    double widest = 0.0;
    for (const auto& r : regions) {
      widest = std::max(widest, region_extent_mm(r, small));
      if (std::find(used.begin(), used.end(), r) == used.end()) used.push_back(r);
    }
    if (bounds.base_mm > widest)
      check.error(p.location_where, path + ".location",
                  "a base up to " + num(bounds.base_mm) + " mm wide fits none of its regions (widest " + num(widest) +
                      " mm in the smallest organ this case allows)",
                  "a smaller pathology, a larger organ, or another region");
    total += bounds.base_mm * p.count.max;
    if (regions.size() == 1) {
      auto& slot = fixed[regions.front()];
      slot.first += bounds.base_mm * p.count.max;
      slot.second.push_back(i);
    }
  }
  for (const auto& [region, slot] : fixed) {
    const double extent = region_extent_mm(region, small);
    if (slot.second.size() < 2 && spec.pathologies[slot.second.front()].count.max < 2) continue;
    if (slot.first <= extent) continue;
    std::string who;
    for (const auto i : slot.second) who += (who.empty() ? "pathology[" : ", pathology[") + std::to_string(i) + "]";
    const auto& last = spec.pathologies[slot.second.back()];
    check.error(last.location_where, "pathology[" + std::to_string(slot.second.back()) + "].location",
                "overlapping placement: the bases of " + who + " on " + in_quotes(region) + " need up to " +
                    num(slot.first) + " mm side by side, but the region spans " + num(extent) +
                    " mm in the smallest organ this case allows",
                "bases summing to at most " + num(extent) + " mm on " + in_quotes(region));
  }
  double room = 0.0;
  for (const auto& r : used) room += region_extent_mm(r, small);
  if (pathology_node && total > room && fixed.size() != used.size())
    check.error(*pathology_node, "pathology",
                "overlapping placement: all bases together need up to " + num(total) +
                    " mm, the regions allowed give " + num(room) + " mm",
                "fewer or smaller pathologies");
  if (pathology_node && instances > kMaxPathologies)
    check.error(*pathology_node, "pathology", "up to " + std::to_string(instances) + " pathologies",
                "at most " + std::to_string(kMaxPathologies) + " in one case");
}

// Checks the organ parameters the case sets against the uterus model's consistency rules.
bool organ_ok(Checker& check, const CaseSpec& spec, const toml::table& organ) {
  if (spec.organ.empty() || spec.organ.size() > 16) return true;
  for (unsigned corner = 0; corner < (1u << spec.organ.size()); ++corner) {
    OrganValues values;
    for (const auto& info : organ_parameters()) values[std::string(info.name)] = info.default_value;
    for (std::size_t i = 0; i < spec.organ.size(); ++i)
      values[spec.organ[i].first] = (corner >> i) & 1u ? spec.organ[i].second.max : spec.organ[i].second.min;
    const auto params = to_organ_params(values);
    if (params) continue;
    // The model's message starts with the parameter it blames: "cornual_depth 12 mm is ...".
    const std::string& message = params.error().message;
    const std::string name = message.substr(0, message.find(' '));
    std::string key = name;
    if (const auto info = find_organ_parameter(name)) key += "_" + std::string(info->unit);
    const toml::node* node = organ.get(key);
    check.error(node ? to_pos(node->source()) : to_pos(organ.source()), "organ." + key,
                "inconsistent organ: " + message.substr(0, message.find(": must be")),
                (message.find(": must be ") != std::string::npos ? message.substr(message.find(": must be ") + 10)
                                                                 : std::string("what the uterus model accepts")) +
                    ", at every value the ranges allow (other parameters at their defaults)");
    return false;
  }
  return true;
}

}  // namespace

// [fluid]: the medium (by default the first the energy may use), the mean arterial pressure and
// the deficit limits (by default the guideline's for the medium, which also bound them).
void parse_fluid(Checker& check, const toml::table& root, CaseSpec& spec, bool energy_known) {
  FluidSpec& fluid = spec.fluid;
  fluid.medium = default_medium(spec.energy);
  const toml::node* node = root.get("fluid");
  const toml::table* table = node ? node->as_table() : nullptr;
  if (node && !table) {
    check.error(*node, "fluid", "expected a table [fluid], got " + std::string(type_name(*node)),
                "[fluid] with medium = " + join_quoted(kMediumNames));
    return;
  }
  const toml::node* medium = table ? table->get("medium") : nullptr;
  if (table) check.check_keys(*table, "fluid", kFluidKeys);
  if (medium) {
    const auto m = check.choice(*medium, "fluid.medium", kMediumNames);
    if (!m) return;
    fluid.medium = *medium_from_name(*m);
    if (energy_known && !compatible(fluid.medium, spec.energy)) {
      std::vector<std::string_view> allowed;
      for (const auto name : kMediumNames)
        if (compatible(*medium_from_name(name), spec.energy)) allowed.push_back(name);
      check.error(*medium, "fluid.medium",
                  in_quotes(*m) + " cannot be used with energy " + in_quotes(to_string(spec.energy)) +
                      (spec.energy == Energy::monopolar ? " (monopolar current needs an electrolyte-free medium)"
                                                        : " (bipolar current needs saline)"),
                  join_quoted(allowed));
    }
  }
  fluid.warning_ml = guideline_warning_ml(fluid.medium);
  fluid.stop_ml = guideline_stop_ml(fluid.medium);
  if (!table) return;
  if (const auto* map = table->get("mean_arterial_pressure_mmhg"))
    if (const auto v = check.number(*map, "fluid.mean_arterial_pressure_mmhg",
                                    Limit{kMinMeanArterialPressureMmHg, kMaxMeanArterialPressureMmHg}, "mmHg"))
      fluid.mean_arterial_pressure_mmhg = *v;
  const Limit limit{kMinDeficitLimitMl, guideline_stop_ml(fluid.medium)};
  const toml::node* stop = table->get("deficit_stop_ml");
  if (stop)
    if (const auto v = check.number(*stop, "fluid.deficit_stop_ml", limit, "mL")) fluid.stop_ml = *v;
  if (const auto* warning = table->get("deficit_warning_ml")) {
    if (const auto v = check.number(*warning, "fluid.deficit_warning_ml", limit, "mL")) {
      fluid.warning_ml = *v;
      if (fluid.warning_ml >= fluid.stop_ml)
        check.error(*warning, "fluid.deficit_warning_ml",
                    "warns at " + num(fluid.warning_ml) + " mL, not below the stop level " + num(fluid.stop_ml) + " mL",
                    "less than fluid.deficit_stop_ml");
    }
  } else if (fluid.warning_ml >= fluid.stop_ml) {
    fluid.warning_ml = 0.75 * fluid.stop_ml;  // a lowered stop level warns at three quarters of it
  }
}

CaseLoad parse_case(std::string_view text, std::string_view file) {
  CaseLoad load;
  Checker check(std::string(file), load.diagnostics);
  if (text.size() > kMaxCaseBytes) {
    check.error(SourcePos{}, "<file>", "is " + std::to_string(text.size()) + " bytes",
                "at most " + std::to_string(kMaxCaseBytes) + " bytes");
    return load;
  }
  toml::table root;
  try {
    root = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    check.error(to_pos(e.source()), "<toml>", "not valid TOML: " + std::string(e.description()),
                "TOML 1.0 (https://toml.io)");
    return load;
  }

  CaseSpec spec;
  spec.file = std::string(file);
  spec.text = std::string(text);
  check.check_keys(root, "", kRootKeys);

  if (const auto* node = root.get("format")) {
    if (const auto* i = node->as_integer(); i && i->get() != kCaseFormat)
      check.error(*node, "format", "case format " + std::to_string(i->get()) + " is not read by this build",
                  std::to_string(kCaseFormat));
    else if (!i)
      check.error(*node, "format", "expected an integer, got " + std::string(type_name(*node)),
                  std::to_string(kCaseFormat));
  } else {
    check.missing(root, "", "format", "the case format version", std::to_string(kCaseFormat));
  }
  if (const auto* node = root.get("title")) {
    if (const auto t = check.text(*node, "title", 200, false)) spec.title = *t;
  } else {
    check.missing(root, "", "title", "", "a short string naming the case");
  }
  if (const auto* node = root.get("briefing")) {
    if (const auto t = check.text(*node, "briefing", 20000, true)) spec.briefing = *t;
  } else {
    check.missing(root, "", "briefing", "the trainee's briefing", "a string (\"\"\"multi-line\"\"\" allowed)");
  }
  if (const auto* node = root.get("seed")) {
    const std::string allowed = "an integer 0 to 9223372036854775807, or a string \"0x...\" / \"12345\" up to 2^64-1";
    if (const auto* i = node->as_integer()) {
      if (i->get() < 0)
        check.error(*node, "seed", "negative seed", allowed);
      else
        spec.seed = static_cast<std::uint64_t>(i->get());
    } else if (const auto* s = node->as_string()) {
      if (const auto seed = parse_seed(s->get()))
        spec.seed = *seed;
      else
        check.error(*node, "seed", in_quotes(s->get()) + " is not a seed", allowed);
    } else {
      check.error(*node, "seed", "expected an integer or a string, got " + std::string(type_name(*node)), allowed);
    }
  }

  spec.time_limit_s = kDefaultTimeLimitS;
  bool energy_known = true;  // false: a misspelt energy, so the medium is not checked against it
  if (const auto* node = root.get("task")) {
    if (const auto* task = node->as_table()) {
      check.check_keys(*task, "task", kTaskKeys);
      if (const auto* kind = task->get("kind")) {
        if (const auto k = check.choice(*kind, "task.kind", kTaskKinds))
          spec.task = *k == "inspect"  ? TaskKind::inspect
                      : *k == "resect" ? TaskKind::resect
                                       : TaskKind::find_and_identify;
      } else {
        check.missing(*node, "task", "kind", "what the trainee does", join_quoted(kTaskKinds));
      }
      if (const auto* limit = task->get("time_limit_s"))
        if (const auto t = check.number(*limit, "task.time_limit_s", kTimeLimitS, "s")) spec.time_limit_s = *t;
      spec.energy = default_energy(spec.task == TaskKind::resect);
      if (const auto* energy = task->get("energy")) {
        const auto e = check.choice(*energy, "task.energy", kEnergyNames);
        if (e) spec.energy = *energy_from_name(*e);
        energy_known = e.has_value();
      }
      if (const auto* on = task->get("on_perforation"))
        if (const auto v = check.choice(*on, "task.on_perforation", kOnPerforation))
          spec.on_perforation = *v == "continue" ? OnPerforation::continue_procedure : OnPerforation::end;
    } else {
      check.error(*node, "task", "expected a table [task], got " + std::string(type_name(*node)), "[task] kind = ...");
    }
  } else {
    check.missing(root, "", "task", "a [task] table", "[task] with kind = " + join_quoted(kTaskKinds));
  }

  parse_fluid(check, root, spec, energy_known);

  if (const auto* node = root.get("organ")) {
    if (const auto* organ = node->as_table()) {
      std::vector<std::string> keys;
      for (const auto& p : organ_parameters()) keys.push_back(std::string(p.name) + "_" + std::string(p.unit));
      const std::vector<std::string_view> views(keys.begin(), keys.end());
      check.check_keys(*organ, "organ", views);
      for (const auto& p : organ_parameters()) {
        const std::string key = std::string(p.name) + "_" + std::string(p.unit);
        if (const auto* value = organ->get(key))
          if (const auto r = check.range(*value, "organ." + key, Limit{p.min, p.max}, p.unit))
            spec.organ.emplace_back(std::string(p.name), *r);
      }
      // The uterus model's consistency rules at every corner of the given ranges, the other
      // parameters at their defaults (the resolver's fallback); the rules are linear comparisons.
      (void)organ_ok(check, spec, *organ);
    } else {
      check.error(*node, "organ", "expected a table [organ], got " + std::string(type_name(*node)),
                  "[organ] with parameters in mm / deg");
    }
  }

  const toml::node* pathology_node = root.get("pathology");
  bool pathologies_ok = true;
  if (pathology_node) {
    if (const auto* list = pathology_node->as_array()) {
      for (std::size_t i = 0; i < list->size(); ++i) {
        const std::string path = "pathology[" + std::to_string(i) + "]";
        if (const auto* table = list->get(i)->as_table()) {
          if (auto p = parse_pathology(check, *table, path))
            spec.pathologies.push_back(std::move(*p));
          else
            pathologies_ok = false;
        } else {
          check.error(*list->get(i), path, "expected a table, got " + std::string(type_name(*list->get(i))),
                      "[[pathology]] tables");
          pathologies_ok = false;
        }
      }
    } else {
      check.error(*pathology_node, "pathology",
                  "expected an array of tables, got " + std::string(type_name(*pathology_node)),
                  "[[pathology]] (double brackets), once per pathology");
      pathologies_ok = false;
    }
  }
  if (spec.task == TaskKind::resect && pathologies_ok && spec.pathologies.empty())
    check.error(pathology_node ? *pathology_node : static_cast<const toml::node&>(root), "pathology",
                "task \"resect\" needs something to resect", "at least one [[pathology]]");
  if (pathologies_ok && load.diagnostics.empty()) check_placement(check, spec, pathology_node);
  // In file order, as a compiler reports them.
  std::stable_sort(load.diagnostics.begin(), load.diagnostics.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  if (load.diagnostics.empty()) load.spec = std::move(spec);
  return load;
}

CaseLoad load_case_file(const std::filesystem::path& path) {
  CaseLoad load;
  const std::string name = path.string();
  auto file = base::read_text_file(path, kMaxCaseBytes);
  if (file.problem) {
    load.diagnostics.push_back({name, 1, 1, "<file>", *file.problem,
                                "a readable case file of at most " + std::to_string(kMaxCaseBytes) + " bytes"});
    return load;
  }
  return parse_case(file.text, name);
}

std::string_view to_string(TaskKind task) {
  switch (task) {
    case TaskKind::inspect:
      return "inspect";
    case TaskKind::find_and_identify:
      return "find-and-identify";
    case TaskKind::resect:
      return "resect";
  }
  return "inspect";
}

}  // namespace hysim::scenarios
