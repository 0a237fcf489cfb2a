#include "engine/pathology_flags.hpp"

#include <charconv>

#include <cmath>
#include <limits>
#include "base/number.hpp"

namespace hysim::engine {

namespace {

using pathology::PathologyParams;
using pathology::PathologyType;
using pathology::PolypBase;

// The allowed range of a numeric flag, for errors found while parsing (validate() repeats it with
// the consistency rules once the values are known).
std::string range_hint(const std::string& flag) {
  if (flag == "--diameter-mm") return "[2, 100] mm";
  if (flag == "--intramural-fraction") return "[0, 0.95)";
  if (flag == "--length-mm") return "[1, 60] mm";
  if (flag == "--width-mm") return "[0.5, 40] mm and at most --length-mm, as W or W1,W2";
  if (flag == "--stalk-width-mm") return "(0, body width) mm";
  if (flag == "--stalk-length-mm") return "(0, diameter] mm for a myoma, (0, 0.8 x length] mm for a polyp";
  if (flag == "--split-tip") return "[0, 0.3]";
  if (flag == "--octaves") return "AMPLITUDE:FILTER_LENGTH pairs, amplitude in [0, 0.25], filter length in [0.01, 0.5]";
  return "a finite number";
}

// A whole-string finite decimal number, read and worded as every number is (base/number.hpp).
Expected<double> parse_double(const std::string& flag, const std::string& text) {
  const auto r = base::parse_real(text);
  if (!r) return fail(base::number_message(flag, text, r.problem, range_hint(flag)));
  return r.value;
}

Expected<std::uint64_t> parse_unsigned(const std::string& flag, const std::string& text, const std::string& range,
                                       base::Hex hex = base::Hex::no) {
  const auto r = base::parse_unsigned(text, 0, UINT64_MAX, hex);
  if (!r) return fail(base::number_message(flag, text, r.problem, range));
  return r.value;
}

Expected<double> parse_mm(const std::string& flag, const std::string& text) {
  auto v = parse_double(flag, text);
  if (!v) return v;
  return *v * 1e-3;
}

Expected<std::vector<pathology::PerturbationOctave>> parse_octaves(const std::string& text) {
  std::vector<pathology::PerturbationOctave> octaves;
  if (text == "none") return octaves;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const std::size_t colon = item.find(':');
    if (colon == std::string::npos)
      return fail("--octaves '" + text + "': each octave is AMPLITUDE:FILTER_LENGTH (e.g. 0.05:0.2), or 'none'");
    auto a = parse_double("--octaves", item.substr(0, colon));
    if (!a) return a.error();
    auto l = parse_double("--octaves", item.substr(colon + 1));
    if (!l) return l.error();
    octaves.push_back({*a, *l});
    start = comma + 1;
  }
  return octaves;
}

}  // namespace

void add_pathology_flags(CLI::App& app, PathologyFlags& f) {
  app.add_option("--type", f.type, "myoma | polyp (required)");
  app.add_option("--diameter-mm", f.diameter_mm, "Myoma diameter [mm], 2-100 (default 20)");
  app.add_option("--figo", f.figo, "Myoma FIGO submucosal type 0 | 1 | 2 (default 1)");
  app.add_option("--intramural-fraction", f.intramural_fraction,
                 "Myoma: fraction of the diameter inside the wall, [0, 0.95) (replaces --figo)");
  app.add_option("--length-mm", f.length_mm, "Polyp length along its axis [mm], 1-60 (default 12)");
  app.add_option("--width-mm", f.width_mm, "Polyp width W or widths W1,W2 [mm], 0.5-40, <= length (default 6)");
  app.add_option("--base", f.base, "Polyp base: sessile | pedunculated (default sessile)");
  app.add_option("--stalk-width-mm", f.stalk_width_mm, "Stalk width [mm] (FIGO 0 myoma, pedunculated polyp)");
  app.add_option("--stalk-length-mm", f.stalk_length_mm, "Stalk length [mm] (FIGO 0 myoma, pedunculated polyp)");
  app.add_option("--split-tip", f.split_tip, "Polyp: depth of a cleft across the tip / length, [0, 0.3] (default 0)");
  app.add_option("--seed", f.seed, "Random seed, unsigned 64-bit (default 1)");
  app.add_option("--resolution", f.resolution, "Grid RINGSxPOINTS, rings 4-512, points 8-512 (default 48x32)");
  app.add_option("--octaves", f.octaves,
                 "Perturbation A:L[,A:L...]: amplitude / local radius in [0, 0.25] (sum too), "
                 "filter length in [0.01, 0.5] of the grid; 'none' for the undistorted shape");
}

Expected<PathologyParams> pathology_params_from_flags(const PathologyFlags& f) {
  PathologyParams p;
  if (f.type == "myoma") {
    p.type = PathologyType::myoma;
  } else if (f.type == "polyp") {
    p.type = PathologyType::polyp;
  } else if (f.type.empty()) {
    return fail("--type is required: must be myoma or polyp");
  } else {
    return fail("--type '" + f.type + "' is not allowed: must be myoma or polyp");
  }
  const bool myoma = p.type == PathologyType::myoma;
  // Flags of the other type are mistakes, not silently ignored.
  using FlagValue = std::pair<const char*, const std::string*>;
  const std::vector<FlagValue> myoma_only = {
      {"--diameter-mm", &f.diameter_mm}, {"--figo", &f.figo}, {"--intramural-fraction", &f.intramural_fraction}};
  const std::vector<FlagValue> polyp_only = {
      {"--length-mm", &f.length_mm}, {"--width-mm", &f.width_mm}, {"--base", &f.base}, {"--split-tip", &f.split_tip}};
  for (const auto& [flag, value] : myoma ? polyp_only : myoma_only)
    if (!value->empty()) return fail(std::string(flag) + " applies only to --type " + (myoma ? "polyp" : "myoma"));

  if (myoma) {
    if (!f.diameter_mm.empty()) {
      auto d = parse_mm("--diameter-mm", f.diameter_mm);
      if (!d) return d.error();
      p.myoma.diameter_m = *d;
    }
    if (!f.figo.empty() && !f.intramural_fraction.empty())
      return fail("--figo and --intramural-fraction exclude each other: give one");
    if (!f.figo.empty()) {
      if (f.figo != "0" && f.figo != "1" && f.figo != "2")
        return fail("--figo '" + f.figo + "' is not allowed: must be 0, 1 or 2");
      p.myoma.figo = f.figo[0] - '0';
    }
    if (!f.intramural_fraction.empty()) {
      auto v = parse_double("--intramural-fraction", f.intramural_fraction);
      if (!v) return v.error();
      p.myoma.figo = -1;
      p.myoma.intramural_fraction = *v;
    }
  } else {
    if (!f.length_mm.empty()) {
      auto v = parse_mm("--length-mm", f.length_mm);
      if (!v) return v.error();
      p.polyp.length_m = *v;
    }
    if (!f.width_mm.empty()) {
      const std::size_t comma = f.width_mm.find(',');
      if (comma != std::string::npos && f.width_mm.find(',', comma + 1) != std::string::npos)
        return fail("--width-mm '" + f.width_mm + "' is not allowed: give W or W1,W2 in " + range_hint("--width-mm"));
      auto w1 = parse_mm("--width-mm", f.width_mm.substr(0, comma));
      if (!w1) return w1.error();
      p.polyp.width1_m = p.polyp.width2_m = *w1;
      if (comma != std::string::npos) {
        auto w2 = parse_mm("--width-mm", f.width_mm.substr(comma + 1));
        if (!w2) return w2.error();
        p.polyp.width2_m = *w2;
      }
    }
    if (!f.base.empty()) {
      if (f.base == "sessile") {
        p.polyp.base = PolypBase::sessile;
      } else if (f.base == "pedunculated") {
        p.polyp.base = PolypBase::pedunculated;
      } else {
        return fail("--base '" + f.base + "' is not allowed: must be sessile or pedunculated");
      }
    }
    if (!f.split_tip.empty()) {
      auto v = parse_double("--split-tip", f.split_tip);
      if (!v) return v.error();
      p.polyp.split_tip = *v;
    }
  }
  std::optional<double>& stalk_width = myoma ? p.myoma.stalk_width_m : p.polyp.stalk_width_m;
  std::optional<double>& stalk_length = myoma ? p.myoma.stalk_length_m : p.polyp.stalk_length_m;
  if (!f.stalk_width_mm.empty()) {
    auto v = parse_mm("--stalk-width-mm", f.stalk_width_mm);
    if (!v) return v.error();
    stalk_width = *v;
  }
  if (!f.stalk_length_mm.empty()) {
    auto v = parse_mm("--stalk-length-mm", f.stalk_length_mm);
    if (!v) return v.error();
    stalk_length = *v;
  }
  if (!f.seed.empty()) {
    auto s = parse_unsigned("--seed", f.seed, "0 to 18446744073709551615, or 0x hex", base::Hex::allowed);
    if (!s) return s.error();
    p.seed = *s;
  }
  if (!f.resolution.empty()) {
    const std::size_t x = f.resolution.find_first_of("xX");
    const std::string form = "[4, 512]x[8, 512] (RINGSxPOINTS, e.g. 48x32)";
    if (x == std::string::npos)
      return fail(base::number_message("--resolution", f.resolution, base::NumberProblem::not_a_number, form));
    auto rings = parse_unsigned("--resolution", f.resolution.substr(0, x), form);
    auto points = parse_unsigned("--resolution", f.resolution.substr(x + 1), form);
    if (!rings || !points || *rings > 100000 || *points > 100000)
      return fail(base::number_message("--resolution", f.resolution, base::NumberProblem::out_of_range, form));
    p.rings = static_cast<std::uint32_t>(*rings);
    p.points = static_cast<std::uint32_t>(*points);
  }
  if (!f.octaves.empty()) {
    auto octaves = parse_octaves(f.octaves);
    if (!octaves) return octaves.error();
    p.octaves = std::move(*octaves);
  }
  p = pathology::with_defaults(p);
  if (auto s = pathology::validate(p); !s) return s.error();
  return p;
}

}  // namespace hysim::engine
