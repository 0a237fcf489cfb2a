#include "engine/edit_case.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <map>
#include <sstream>

#include "base/number.hpp"
#include "engine/scene_setup.hpp"
#include "hysim/case_template.hpp"
#include "scenarios/organ_limits.hpp"
#include "scenarios/suggest.hpp"

namespace hysim::engine {
namespace {

using scenarios::PathologyParameters;
using scenarios::PathologyType;
using scenarios::PolypBase;

constexpr std::string_view kTaskKinds[] = {"inspect", "find-and-identify", "resect"};

// The shortest text that reads back as the same double (TOML: an integer or a float).
// The case file's word for what a perforation does ([task] on_perforation).
std::string_view on_perforation_name(scenarios::OnPerforation on) {
  return on == scenarios::OnPerforation::continue_procedure ? "continue" : "end";
}

std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A TOML basic string.
std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"')
      out += "\\\"";
    else if (ch == '\\')
      out += "\\\\";
    else if (ch == '\n')
      out += "\\n";
    else if (ch == '\t')
      out += "\\t";
    else if (ch == '\r')
      out += "\\r";
    else if (c < 0x20 || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "\\u%04x", c);
      out += code;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

// A briefing as a multi-line string when it reads back the same, else a basic string.
std::string multi_line(std::string_view s) {
  bool plain = s.find("\"\"\"") == std::string_view::npos && s.find('\\') == std::string_view::npos &&
               (s.empty() || s.back() != '"');
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && ch != '\n' && ch != '\t') || c == 0x7f) plain = false;
  }
  return plain ? "\"\"\"\n" + std::string(s) + "\"\"\"" : toml_string(s);
}

// The template's comment block above each key, by dotted key ("task.kind", "pathology", ...): the
// comment lines since the last blank line, for a key line or a commented-out key ("# figo = 1").
const std::map<std::string, std::string, std::less<>>& template_comments() {
  static const auto comments = [] {
    std::map<std::string, std::string, std::less<>> out;
    std::istringstream in(kCaseTemplateText);
    std::string line, section, block;
    const auto key_of = [](std::string_view text) -> std::string {
      const auto eq = text.find(" = ");
      if (eq == std::string_view::npos || eq == 0) return {};
      const std::string_view key = text.substr(0, eq);
      for (const char c : key)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return {};
      return std::string(key);
    };
    const auto put = [&](const std::string& key) {
      if (!key.empty() && !out.count(key)) out[key] = block;
      block.clear();
    };
    while (std::getline(in, line)) {
      if (line.empty()) {
        block.clear();
      } else if (line.rfind("[[", 0) == 0 || line.rfind('[', 0) == 0) {
        section = line.substr(line.find_first_not_of('['));
        section = section.substr(0, section.find(']'));
        put(section);
      } else if (line.rfind('#', 0) == 0) {
        const std::string commented = key_of(line.size() > 2 ? std::string_view(line).substr(2) : "");
        if (!commented.empty() && !block.empty())
          put(section.empty() ? commented : section + "." + commented);
        else
          block += line + "\n";
      } else if (const std::string key = key_of(line); !key.empty()) {
        put(section.empty() ? key : section + "." + key);
      }
    }
    return out;
  }();
  return comments;
}

// Writes `key = value` under its template comment.
struct Writer {
  std::string out;
  void comment(std::string_view dotted) {
    const auto& comments = template_comments();
    if (const auto it = comments.find(dotted); it != comments.end()) out += it->second;
  }
  void key(std::string_view section, std::string_view name, const std::string& value) {
    comment(section.empty() ? std::string(name) : std::string(section) + "." + std::string(name));
    out += std::string(name) + " = " + value + "\n";
  }
  void table(std::string_view name, bool array) {
    out += "\n";
    comment(name);
    out += array ? "[[" + std::string(name) + "]]\n" : "[" + std::string(name) + "]\n";
  }
};

// Default sizes when a pathology becomes a shape it was not (the middle of the clinical defaults).
constexpr double kDefaultMyomaDiameterMm = 14.0;
constexpr double kDefaultFigo1Fraction = 0.25;
constexpr double kDefaultFigo2Fraction = 0.6;
constexpr double kDefaultPolypLengthMm = 10.0;
constexpr double kDefaultPolypWidthMm = 5.0;

// The octaves a pathology is designed with: its own, or its type's default.
std::vector<pathology::PerturbationOctave> octaves_of(const PathologyParameters& p) {
  if (p.octaves) return *p.octaves;
  return pathology::default_octaves(p.type == PathologyType::myoma ? pathology::PathologyType::myoma
                                                                   : pathology::PathologyType::polyp);
}

// "A:L,A:L" (amplitude:length per octave), "none" or "default", as `hysim generate --octaves` takes them.
std::string octaves_text(const PathologyParameters& p) {
  if (!p.octaves) return "default";
  if (p.octaves->empty()) return "none";
  std::string out;
  for (const auto& o : *p.octaves)
    out += (out.empty() ? "" : ",") + number_text(o.amplitude) + ":" + number_text(o.filter_length);
  return out;
}

void fill_stalk(PathologyParameters& p) {
  if (p.stalk_width_mm > 0.0 && p.stalk_length_mm > 0.0) return;
  if (p.type == PathologyType::myoma) {
    p.stalk_width_mm = 0.4 * p.diameter_mm;
    p.stalk_length_mm = 0.25 * p.diameter_mm;
  } else {
    p.stalk_width_mm = 0.35 * std::min(p.width1_mm, p.width2_mm);
    p.stalk_length_mm = 0.3 * p.length_mm;
  }
}

void make_type(PathologyParameters& p, PathologyType type) {
  if (p.type == type) return;
  p.type = type;
  p.octaves.reset();  // the new type's default perturbation
  p.stalk_width_mm = p.stalk_length_mm = 0.0;
  if (type == PathologyType::myoma) {
    if (!(p.diameter_mm > 0.0)) p.diameter_mm = kDefaultMyomaDiameterMm;
    p.figo = 1;
    p.intramural_fraction = kDefaultFigo1Fraction;
  } else {
    if (!(p.length_mm > 0.0)) p.length_mm = kDefaultPolypLengthMm;
    if (!(p.width1_mm > 0.0)) p.width1_mm = p.width2_mm = kDefaultPolypWidthMm;
    if (p.base == PolypBase::pedunculated) fill_stalk(p);
  }
}

PathologyParameters new_pathology(PathologyType type) {
  PathologyParameters p;
  p.type = type == PathologyType::myoma ? PathologyType::polyp : PathologyType::myoma;
  p.region = "fundus";
  make_type(p, type);
  return p;
}

// A parsed editor key: root/task/fluid/organ field, or pathology N (0-based) and its key.
struct Key {
  std::string section, name;
  std::optional<std::size_t> pathology;
};

Expected<Key> split_key(std::string_view key) {
  Key k;
  std::string s(key);
  if (s == "session.seed") s = "seed";  // the brief's alias: the session's seed is the case's
  const auto dot = s.find('.');
  if (dot == std::string::npos) {
    k.name = s;
    return k;
  }
  k.section = s.substr(0, dot);
  std::string rest = s.substr(dot + 1);
  if (k.section == "pathology") {
    const auto dot2 = rest.find('.');
    const auto n = base::parse_unsigned(rest.substr(0, dot2), 1, scenarios::kMaxPathologies);
    if (!n || dot2 == std::string::npos)
      return fail("'" + std::string(key) + "' is not a key (allowed: pathology.N.KEY, N from 1 to " +
                  std::to_string(scenarios::kMaxPathologies) + ")");
    k.pathology = static_cast<std::size_t>(n.value - 1);
    rest = rest.substr(dot2 + 1);
  }
  k.name = rest;
  return k;
}

std::vector<std::string> region_choices() {
  std::vector<std::string> out;
  for (const auto r : scenarios::region_names()) out.emplace_back(r);
  return out;
}

EditField make_field(std::string key, FieldKind kind, std::vector<std::string> choices = {}, double lo = 0.0,
                     double hi = 0.0, bool hi_open = false, std::string unit = {}) {
  return {std::move(key), kind, std::move(choices), lo, hi, hi_open, std::move(unit)};
}

std::string index_text(std::size_t k) { return "pathology." + std::to_string(k + 1) + "."; }

// The pathology keys of one type (and base or FIGO type), in case file order.
void pathology_fields(std::vector<EditField>& out, std::size_t k, const PathologyParameters& p) {
  const std::string at = index_text(k);
  const auto real = [&](const std::string& name, const scenarios::Limit& l, std::string unit) {
    out.push_back(make_field(at + name, FieldKind::real, {}, l.lo, l.hi, l.hi_open, std::move(unit)));
  };
  out.push_back(make_field(at + "type", FieldKind::choice, {"myoma", "polyp", "none"}));
  out.push_back(make_field(at + "location", FieldKind::choice, region_choices()));
  if (p.type == PathologyType::polyp) {
    real("length_mm", scenarios::kPolypLengthMm, "mm");
    real("width_mm", scenarios::kPolypWidthMm, "mm");
    out.push_back(make_field(at + "widths_mm", FieldKind::pair, {}, scenarios::kPolypWidthMm.lo,
                             scenarios::kPolypWidthMm.hi, false, "mm"));
    out.push_back(make_field(at + "base", FieldKind::choice, {"sessile", "pedunculated"}));
    out.push_back(make_field(at + "split_tip", FieldKind::choice, {"false", "true"}));
  } else {
    real("diameter_mm", scenarios::kMyomaDiameterMm, "mm");
    out.push_back(make_field(at + "figo", FieldKind::choice, {"0", "1", "2"}));
    if (p.figo != 0) real("intramural_fraction", scenarios::kIntramuralFraction, "");
  }
  const bool stalk = p.type == PathologyType::polyp ? p.base == PolypBase::pedunculated : p.figo == 0;
  if (stalk) {
    real("stalk_width_mm", scenarios::kStalkWidthMm, "mm");
    real("stalk_length_mm", scenarios::kStalkLengthMm, "mm");
  }
  out.push_back(make_field(at + "perturbation", FieldKind::text));
  const auto octaves = octaves_of(p);
  for (std::size_t o = 0; o < octaves.size(); ++o) {
    const std::string octave = "perturbation." + std::to_string(o + 1) + ".";
    real(octave + "amplitude", scenarios::Limit{0.0, 0.25}, "");
    real(octave + "length", scenarios::Limit{0.01, 0.5}, "");
  }
}

// Every key a pathology may have, whatever its type.
constexpr std::string_view kAllPathologyKeys[] = {
    "type",        "location", "length_mm",           "width_mm",       "widths_mm",       "base",        "split_tip",
    "diameter_mm", "figo",     "intramural_fraction", "stalk_width_mm", "stalk_length_mm", "perturbation"};

std::string join_choices(const std::vector<std::string>& choices) {
  std::string out;
  for (const auto& c : choices) out += (out.empty() ? "\"" : " | \"") + c + "\"";
  return out;
}

std::string limit_text(const EditField& f) {
  return number_text(f.lo) + " to " + (f.hi_open ? "below " : "") + number_text(f.hi) +
         (f.unit.empty() ? "" : " " + f.unit);
}

}  // namespace

EditCase default_edit_case() {
  EditCase c;
  for (const auto& info : scenarios::organ_parameters()) c.organ[std::string(info.name)] = info.default_value;
  PathologyParameters myoma = new_pathology(PathologyType::myoma);
  myoma.region = "anterior";
  myoma.diameter_mm = 12.0;
  myoma.intramural_fraction = 0.4;
  c.pathologies.push_back(myoma);
  return c;
}

EditCase edit_case_from(const scenarios::CaseSpec& spec, const scenarios::Session& session) {
  EditCase c;
  c.source = spec.file;
  c.title = spec.title;
  c.briefing = spec.briefing;
  c.task = spec.task;
  c.time_limit_s = spec.time_limit_s;
  c.energy = spec.energy;
  c.on_perforation = spec.on_perforation;
  c.fluid = spec.fluid;
  c.seed = session.seed;
  c.organ = session.organ;
  c.pathologies = session.pathologies;
  return c;
}

std::string case_text(const EditCase& c) {
  Writer w;
  w.out += std::string("# A case written by `hysim edit`") +
           ": every value is fixed, seed included, so every\n# session of it meets exactly the pathology the "
           "editor showed. Check it with `hysim validate FILE`;\n# edit it again with `hysim edit --case FILE`. "
           "The comments are the template's (scenarios/cases/TEMPLATE.toml).\n\n";
  w.key("", "format", std::to_string(scenarios::kCaseFormat));
  w.out += "\n";
  w.key("", "title", toml_string(c.title));
  w.out += "\n";
  w.key("", "briefing", multi_line(c.briefing));
  w.out += "\n";
  w.key("", "seed",
        c.seed <= static_cast<std::uint64_t>(INT64_MAX) ? std::to_string(c.seed) : toml_string(std::to_string(c.seed)));
  w.table("task", false);
  w.key("task", "kind", toml_string(kTaskKinds[static_cast<std::size_t>(c.task)]));
  w.key("task", "time_limit_s", number_text(c.time_limit_s));
  w.key("task", "energy", toml_string(scenarios::to_string(c.energy)));
  w.key("task", "on_perforation", toml_string(on_perforation_name(c.on_perforation)));
  w.table("fluid", false);
  w.key("fluid", "medium", toml_string(scenarios::to_string(c.fluid.medium)));
  w.key("fluid", "mean_arterial_pressure_mmhg", number_text(c.fluid.mean_arterial_pressure_mmhg));
  // The template explains both deficit levels above the first.
  w.key("fluid", "deficit_warning_ml", number_text(c.fluid.warning_ml));
  w.out += "deficit_stop_ml = " + number_text(c.fluid.stop_ml) + "\n";
  w.table("organ", false);
  for (const auto& info : scenarios::organ_parameters()) {
    const auto it = c.organ.find(info.name);
    if (it == c.organ.end()) continue;
    w.key("organ", std::string(info.name) + "_" + std::string(info.unit), number_text(it->second));
  }
  for (const auto& p : c.pathologies) {
    w.table("pathology", true);
    w.key("pathology", "type", toml_string(scenarios::to_string(p.type)));
    w.key("pathology", "location", toml_string(p.region));
    if (p.type == PathologyType::polyp) {
      w.key("pathology", "length_mm", number_text(p.length_mm));
      if (p.width1_mm == p.width2_mm) {
        w.key("pathology", "width_mm", number_text(p.width1_mm));
      } else {
        w.comment("pathology.width_mm");
        w.key("pathology", "widths_mm", "[" + number_text(p.width1_mm) + ", " + number_text(p.width2_mm) + "]");
      }
      w.key("pathology", "base", toml_string(scenarios::to_string(p.base)));
      w.key("pathology", "split_tip", p.split_tip ? "true" : "false");
    } else {
      w.key("pathology", "diameter_mm", number_text(p.diameter_mm));
      w.key("pathology", "figo", std::to_string(p.figo));
      if (p.figo != 0) w.key("pathology", "intramural_fraction", number_text(p.intramural_fraction));
    }
    const bool stalk = p.type == PathologyType::polyp ? p.base == PolypBase::pedunculated : p.figo == 0;
    if (stalk) {
      w.key("pathology", "stalk_width_mm", number_text(p.stalk_width_mm));
      w.key("pathology", "stalk_length_mm", number_text(p.stalk_length_mm));
    }
    if (p.octaves) {
      std::string list;
      for (const auto& o : *p.octaves)
        list += std::string(list.empty() ? "" : ", ") + "{ amplitude = " + number_text(o.amplitude) +
                ", length = " + number_text(o.filter_length) + " }";
      w.comment("pathology.perturbation");
      w.out += "perturbation = [" + list + "]\n";
    }
  }
  return w.out;
}

std::vector<EditField> edit_fields(const EditCase& c) {
  std::vector<EditField> out;
  out.push_back(make_field("title", FieldKind::text));
  out.push_back(make_field("briefing", FieldKind::text));
  out.push_back(make_field("seed", FieldKind::seed));
  out.push_back(
      make_field("task.kind", FieldKind::choice, {kTaskKinds[0].data(), kTaskKinds[1].data(), kTaskKinds[2].data()}));
  out.push_back(make_field("task.time_limit_s", FieldKind::real, {}, 30.0, 7200.0, false, "s"));
  std::vector<std::string> energies(scenarios::kEnergyNames.begin(), scenarios::kEnergyNames.end());
  out.push_back(make_field("task.energy", FieldKind::choice, energies));
  out.push_back(make_field("task.on_perforation", FieldKind::choice, {"end", "continue"}));
  std::vector<std::string> media(scenarios::kMediumNames.begin(), scenarios::kMediumNames.end());
  out.push_back(make_field("fluid.medium", FieldKind::choice, media));
  out.push_back(make_field("fluid.mean_arterial_pressure_mmhg", FieldKind::real, {},
                           scenarios::kMinMeanArterialPressureMmHg, scenarios::kMaxMeanArterialPressureMmHg, false,
                           "mmHg"));
  const double stop = scenarios::guideline_stop_ml(c.fluid.medium);
  out.push_back(
      make_field("fluid.deficit_warning_ml", FieldKind::real, {}, scenarios::kMinDeficitLimitMl, stop, false, "mL"));
  out.push_back(
      make_field("fluid.deficit_stop_ml", FieldKind::real, {}, scenarios::kMinDeficitLimitMl, stop, false, "mL"));
  for (const auto& info : scenarios::organ_parameters())
    out.push_back(make_field("organ." + std::string(info.name) + "_" + std::string(info.unit), FieldKind::real, {},
                             info.min, info.max, false, std::string(info.unit)));
  for (std::size_t k = 0; k < c.pathologies.size(); ++k) pathology_fields(out, k, c.pathologies[k]);
  return out;
}

std::optional<std::string> field_value(const EditCase& c, std::string_view key) {
  auto k = split_key(key);
  if (!k) return std::nullopt;
  const std::string& n = k->name;
  if (k->pathology) {
    if (*k->pathology >= c.pathologies.size()) return std::nullopt;
    const PathologyParameters& p = c.pathologies[*k->pathology];
    if (n == "type") return std::string(scenarios::to_string(p.type));
    if (n == "location") return p.region;
    if (n == "length_mm") return number_text(p.length_mm);
    if (n == "width_mm") return number_text(p.width1_mm);
    if (n == "widths_mm") return number_text(p.width1_mm) + "," + number_text(p.width2_mm);
    if (n == "base") return std::string(scenarios::to_string(p.base));
    if (n == "split_tip") return std::string(p.split_tip ? "true" : "false");
    if (n == "diameter_mm") return number_text(p.diameter_mm);
    if (n == "figo") return std::to_string(p.figo);
    if (n == "intramural_fraction") return number_text(p.intramural_fraction);
    if (n == "stalk_width_mm") return number_text(p.stalk_width_mm);
    if (n == "stalk_length_mm") return number_text(p.stalk_length_mm);
    if (n == "perturbation") return octaves_text(p);
    if (n.rfind("perturbation.", 0) == 0) {
      const auto dot = n.find('.', 13);
      const auto octaves = octaves_of(p);
      const auto o = base::parse_unsigned(n.substr(13, dot == std::string::npos ? std::string::npos : dot - 13), 1, 8);
      if (!o || dot == std::string::npos || o.value > octaves.size()) return std::nullopt;
      const auto& octave = octaves[o.value - 1];
      if (n.substr(dot + 1) == "amplitude") return number_text(octave.amplitude);
      if (n.substr(dot + 1) == "length") return number_text(octave.filter_length);
    }
    return std::nullopt;
  }
  const std::string& s = k->section;
  if (s.empty() && n == "title") return c.title;
  if (s.empty() && n == "briefing") return c.briefing;
  if (s.empty() && n == "seed") return std::to_string(c.seed);
  if (s == "task" && n == "kind") return std::string(kTaskKinds[static_cast<std::size_t>(c.task)]);
  if (s == "task" && n == "time_limit_s") return number_text(c.time_limit_s);
  if (s == "task" && n == "energy") return std::string(scenarios::to_string(c.energy));
  if (s == "task" && n == "on_perforation") return std::string(on_perforation_name(c.on_perforation));
  if (s == "fluid" && n == "medium") return std::string(scenarios::to_string(c.fluid.medium));
  if (s == "fluid" && n == "mean_arterial_pressure_mmhg") return number_text(c.fluid.mean_arterial_pressure_mmhg);
  if (s == "fluid" && n == "deficit_warning_ml") return number_text(c.fluid.warning_ml);
  if (s == "fluid" && n == "deficit_stop_ml") return number_text(c.fluid.stop_ml);
  if (s == "organ")
    for (const auto& info : scenarios::organ_parameters())
      if (n == std::string(info.name) + "_" + std::string(info.unit)) {
        const auto it = c.organ.find(info.name);
        return number_text(it != c.organ.end() ? it->second : info.default_value);
      }
  return std::nullopt;
}

Status set_field(EditCase& c, std::string_view key, std::string_view value) {
  const std::string name = "--set " + std::string(key);
  auto k = split_key(key);
  if (!k) return prefixed("--set: ", k.error());
  // A new pathology: the one after the last, by its type.
  if (k->pathology && *k->pathology == c.pathologies.size() && k->name == "type" &&
      c.pathologies.size() < static_cast<std::size_t>(scenarios::kMaxPathologies)) {
    if (value == "myoma" || value == "polyp") {
      c.pathologies.push_back(new_pathology(value == "myoma" ? PathologyType::myoma : PathologyType::polyp));
      return {};
    }
  }
  const std::vector<EditField> fields = edit_fields(c);
  const std::string canonical = k->pathology         ? index_text(*k->pathology) + k->name
                                : k->section.empty() ? k->name
                                                     : k->section + "." + k->name;
  const auto field = std::find_if(fields.begin(), fields.end(), [&](const EditField& f) { return f.key == canonical; });
  if (field == fields.end()) {
    if (k->pathology && *k->pathology >= c.pathologies.size())
      return fail(name + ": the case has " + std::to_string(c.pathologies.size()) + " patholog" +
                  (c.pathologies.size() == 1 ? "y" : "ies") + " (allowed: pathology.1 to pathology." +
                  std::to_string(c.pathologies.size()) + ", or pathology." + std::to_string(c.pathologies.size() + 1) +
                  ".type=myoma|polyp to add one)");
    if (k->pathology &&
        std::find(std::begin(kAllPathologyKeys), std::end(kAllPathologyKeys), k->name) != std::end(kAllPathologyKeys)) {
      const auto& p = c.pathologies[*k->pathology];
      const std::string at = index_text(*k->pathology);
      std::string why = p.type == PathologyType::myoma
                            ? (p.figo == 0 ? "a FIGO 0 myoma has no " + k->name
                                           : "not a key of a FIGO " + std::to_string(p.figo) + " myoma")
                            : "not a key of a " + std::string(scenarios::to_string(p.base)) + " polyp";
      return fail(name + ": " + why + " (allowed: " + at + "type, base or figo first; the keys now: " + [&] {
        std::string list;
        for (const auto& f : fields)
          if (f.key.rfind(at, 0) == 0) list += (list.empty() ? "" : ", ") + f.key.substr(at.size());
        return list;
      }() + ")");
    }
    std::vector<std::string_view> candidates;
    for (const auto& f : fields) candidates.emplace_back(f.key);
    std::string message = name + ": unknown key";
    if (const auto guess = scenarios::did_you_mean(key, candidates)) message += "; did you mean '" + *guess + "'?";
    std::string allowed;
    for (const auto& f : fields) allowed += (allowed.empty() ? "" : ", ") + f.key;
    return fail(message + " (allowed: " + allowed + ")");
  }
  const EditField& f = *field;
  const std::string text(value);
  double number = 0.0, second = 0.0;
  if (f.kind == FieldKind::real) {
    const auto v = base::parse_real(text);
    if (!v) return fail(base::number_message(name, text, v.problem, limit_text(f)));
    number = v.value;
  } else if (f.kind == FieldKind::pair) {
    std::string t = text;
    if (t.size() >= 2 && t.front() == '[' && t.back() == ']') t = t.substr(1, t.size() - 2);
    const auto comma = t.find(',');
    const auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(' '));
      s.erase(s.find_last_not_of(' ') + 1);
      return s;
    };
    if (comma == std::string::npos)
      return fail(name + ": '" + text + "' is not two widths (allowed: W1,W2 each " + limit_text(f) + ")");
    const auto a = base::parse_real(trim(t.substr(0, comma))), b = base::parse_real(trim(t.substr(comma + 1)));
    if (!a) return fail(base::number_message(name + "[0]", trim(t.substr(0, comma)), a.problem, limit_text(f)));
    if (!b) return fail(base::number_message(name + "[1]", trim(t.substr(comma + 1)), b.problem, limit_text(f)));
    number = a.value;
    second = b.value;
  } else if (f.kind == FieldKind::choice && k->name != "location") {
    // A location is left to validation, which names it and suggests the nearest region as a case
    // file's location is.
    if (std::find(f.choices.begin(), f.choices.end(), text) == f.choices.end()) {
      std::vector<std::string_view> options(f.choices.begin(), f.choices.end());
      std::string message = name + ": \"" + text + "\" is not a known value";
      if (const auto guess = scenarios::did_you_mean(text, options)) message += "; did you mean \"" + *guess + "\"?";
      return fail(message + " (allowed: " + join_choices(f.choices) + ")");
    }
  }

  if (k->pathology) {
    PathologyParameters& p = c.pathologies[*k->pathology];
    const std::string& n = k->name;
    if (n == "type") {
      if (text == "none") {
        c.pathologies.erase(c.pathologies.begin() + static_cast<std::ptrdiff_t>(*k->pathology));
        return {};
      }
      make_type(p, text == "myoma" ? PathologyType::myoma : PathologyType::polyp);
    } else if (n == "location") {
      p.region = text;
    } else if (n == "length_mm") {
      p.length_mm = number;
    } else if (n == "width_mm") {
      p.width1_mm = p.width2_mm = number;
    } else if (n == "widths_mm") {
      p.width1_mm = number;
      p.width2_mm = second;
    } else if (n == "base") {
      p.base = text == "pedunculated" ? PolypBase::pedunculated : PolypBase::sessile;
      if (p.base == PolypBase::pedunculated)
        fill_stalk(p);
      else
        p.stalk_width_mm = p.stalk_length_mm = 0.0;
    } else if (n == "split_tip") {
      p.split_tip = text == "true";
    } else if (n == "diameter_mm") {
      p.diameter_mm = number;
    } else if (n == "figo") {
      const int figo = text[0] - '0';
      if (figo != p.figo) {
        p.figo = figo;
        p.stalk_width_mm = p.stalk_length_mm = 0.0;
        if (figo == 0) {
          p.intramural_fraction = 0.0;
          fill_stalk(p);
        } else if (figo == 1 &&
                   !(p.intramural_fraction > 0.0 && p.intramural_fraction < scenarios::kFigo2MinFraction)) {
          p.intramural_fraction = kDefaultFigo1Fraction;
        } else if (figo == 2 && !(p.intramural_fraction >= scenarios::kFigo2MinFraction)) {
          p.intramural_fraction = kDefaultFigo2Fraction;
        }
      }
    } else if (n == "intramural_fraction") {
      p.intramural_fraction = number;
    } else if (n == "stalk_width_mm") {
      p.stalk_width_mm = number;
    } else if (n == "stalk_length_mm") {
      p.stalk_length_mm = number;
    } else if (n == "perturbation") {
      if (text == "default") {
        p.octaves.reset();
      } else if (text == "none") {
        p.octaves = std::vector<pathology::PerturbationOctave>{};
      } else {
        std::vector<pathology::PerturbationOctave> octaves;
        std::istringstream items(text);
        std::string item;
        while (std::getline(items, item, ',')) {
          const auto colon = item.find(':');
          const auto amplitude = base::parse_real(item.substr(0, colon));
          const auto length = colon == std::string::npos ? base::Parsed<double>{0.0, base::NumberProblem::empty}
                                                         : base::parse_real(item.substr(colon + 1));
          if (colon == std::string::npos || !amplitude || !length)
            return fail(name + ": '" + text + "' is not a list of octaves (allowed: AMPLITUDE:LENGTH,... with " +
                        "amplitude 0 to 0.25 and length 0.01 to 0.5, or none, or default)");
          octaves.push_back({amplitude.value, length.value});
        }
        p.octaves = std::move(octaves);
      }
    } else if (n.rfind("perturbation.", 0) == 0) {
      auto octaves = octaves_of(p);
      const auto o = base::parse_unsigned(n.substr(13, n.find('.', 13) - 13), 1, octaves.size());
      if (n.substr(n.rfind('.') + 1) == "amplitude")
        octaves[o.value - 1].amplitude = number;
      else
        octaves[o.value - 1].filter_length = number;
      p.octaves = std::move(octaves);
    }
    return {};
  }
  const std::string& s = k->section;
  const std::string& n = k->name;
  if (n == "title") {
    c.title = text;
  } else if (n == "briefing") {
    c.briefing = text;
  } else if (n == "seed") {
    const auto seed = base::parse_unsigned(text, 0, UINT64_MAX, base::Hex::allowed);
    if (!seed) return fail(base::number_message(name, text, seed.problem, "0 to 18446744073709551615, or 0x hex"));
    c.seed = seed.value;
  } else if (s == "task" && n == "kind") {
    c.task = text == "inspect"  ? scenarios::TaskKind::inspect
             : text == "resect" ? scenarios::TaskKind::resect
                                : scenarios::TaskKind::find_and_identify;
  } else if (s == "task" && n == "time_limit_s") {
    c.time_limit_s = number;
  } else if (s == "task" && n == "energy") {
    c.energy = *scenarios::energy_from_name(text);
    if (!scenarios::compatible(c.fluid.medium, c.energy)) {
      c.fluid.medium = scenarios::default_medium(c.energy);
      c.fluid.warning_ml = scenarios::guideline_warning_ml(c.fluid.medium);
      c.fluid.stop_ml = scenarios::guideline_stop_ml(c.fluid.medium);
    }
  } else if (s == "task" && n == "on_perforation") {
    c.on_perforation =
        text == "continue" ? scenarios::OnPerforation::continue_procedure : scenarios::OnPerforation::end;
  } else if (s == "fluid" && n == "medium") {
    c.fluid.medium = *scenarios::medium_from_name(text);
    c.fluid.warning_ml = scenarios::guideline_warning_ml(c.fluid.medium);
    c.fluid.stop_ml = scenarios::guideline_stop_ml(c.fluid.medium);
  } else if (s == "fluid" && n == "mean_arterial_pressure_mmhg") {
    c.fluid.mean_arterial_pressure_mmhg = number;
  } else if (s == "fluid" && n == "deficit_warning_ml") {
    c.fluid.warning_ml = number;
  } else if (s == "fluid" && n == "deficit_stop_ml") {
    c.fluid.stop_ml = number;
  } else if (s == "organ") {
    const std::string param = n.substr(0, n.rfind('_'));
    c.organ[param] = number;
  }
  return {};
}

std::string edit_key_of(std::string_view key_path) {
  std::string out(key_path);
  if (out.rfind("pathology[", 0) == 0) {
    const auto close = out.find(']');
    const auto n = base::parse_unsigned(out.substr(10, close - 10));
    if (close != std::string::npos && n) out = "pathology." + std::to_string(n.value + 1) + out.substr(close + 1);
  }
  // An octave of the perturbation is numbered from 1 as well; other list items belong to their key.
  if (const auto at = out.find("perturbation["); at != std::string::npos) {
    const auto close = out.find(']', at);
    const auto n = base::parse_unsigned(out.substr(at + 13, close - at - 13));
    if (close != std::string::npos && n)
      out = out.substr(0, at) + "perturbation." + std::to_string(n.value + 1) + out.substr(close + 1);
  }
  if (const auto bracket = out.find('[', 1); bracket != std::string::npos) out = out.substr(0, bracket);
  return out;
}

EditBuild build_edit(const EditCase& c, std::string_view file) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  EditBuild b;
  b.text = case_text(c);
  scenarios::CaseLoad load = scenarios::parse_case(b.text, file);
  if (!load.ok()) {
    b.diagnostics = load.diagnostics;
    b.error = fail(ErrorKind::bad_input, load.diagnostics.front().format());
    b.error_key = edit_key_of(load.diagnostics.front().key_path);
    return b;
  }
  // Every pathology is given with all its values: the designer's consistency rules (a stalk
  // narrower than the body, ...) are checked here, naming the editor's key.
  for (std::size_t k = 0; k < c.pathologies.size(); ++k)
    if (const auto bad = scenarios::check_consistency(c.pathologies[k])) {
      b.error_key = index_text(k) + bad->key;
      b.error = fail(ErrorKind::bad_input, std::string(file) + ": " + b.error_key + ": " + bad->message +
                                               (bad->allowed.empty() ? "" : " (allowed: " + bad->allowed + ")"));
      return b;
    }
  auto session = scenarios::resolve(*load.spec, c.seed);
  if (!session) {
    b.error = session.error();
    return b;
  }
  auto request = session_scene_request(*session);
  if (!request) {
    b.error = request.error();
    return b;
  }
  b.session = std::move(*session);
  auto built = pathology::build_scene(*request);
  if (!built.scene) {
    b.error = *built.error;
    return b;
  }
  b.scene = std::move(*built.scene);
  b.designer_ms = b.scene->timings.design_ms;
  b.fusion_ms = b.scene->timings.fusion_ms;
  b.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return b;
}

}  // namespace hysim::engine
