#include "scenarios/resolve.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <sstream>

#include "base/random.hpp"
#include "pathology/uterus.hpp"
#include "scenarios/case_bounds.hpp"
#include "scenarios/organ_limits.hpp"
#include "scenarios/seed.hpp"

namespace hysim::scenarios {

namespace {

double draw(base::Rng& rng, const Range& r) { return r.fixed() ? r.min : rng.uniform(r.min, r.max); }

// Index drawn with the given non-negative weights (uniform when they are all zero).
std::size_t weighted(base::Rng& rng, const std::vector<double>& weights) {
  double total = 0.0;
  for (const double w : weights) total += w;
  if (total <= 0.0) return static_cast<std::size_t>(rng.below(weights.size()));
  double u = rng.uniform01() * total;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (u < weights[i]) return i;
    u -= weights[i];
  }
  for (std::size_t i = weights.size(); i-- > 0;)
    if (weights[i] > 0.0) return i;
  return 0;
}

struct Pending {
  std::size_t entry;
  PathologyParameters params;
};

}  // namespace

std::uint64_t choose_seed(const CaseSpec& spec, std::optional<std::uint64_t> command_line) {
  if (command_line) return *command_line;
  if (spec.seed) return *spec.seed;
  return draw_seed();
}

Expected<Session> resolve(const CaseSpec& spec, std::uint64_t seed) {
  const base::Rng root(seed);
  Session session;
  session.seed = seed;
  session.title = spec.title;
  session.briefing = spec.briefing;
  session.task = spec.task;
  session.time_limit_s = spec.time_limit_s;

  // Organ: the case's ranges drawn uniformly, one stream per parameter; the rest from the uterus
  // model's clinical distribution, redrawn until the model's consistency rules hold with the
  // case's values (validation guarantees the defaults do, the fallback).
  OrganValues given;
  for (const auto& [name, r] : spec.organ) {
    auto rng = root.stream("organ/" + name);
    given[name] = draw(rng, r);
  }
  auto organ_rng = root.stream("organ");
  bool organ_ok = false;
  for (int attempt = 0; attempt < 64 && !organ_ok; ++attempt) {
    const pathology::OrganParams drawn = pathology::random_organ_params(organ_rng);
    OrganValues values;
    for (const auto& row : pathology::organ_param_table()) values[row.name] = pathology::organ_param_value(drawn, row);
    for (const auto& [name, v] : given) values[name] = v;
    if (to_organ_params(values)) {
      session.organ = std::move(values);
      organ_ok = true;
    }
  }
  if (!organ_ok) {
    for (const auto& info : organ_parameters()) session.organ[std::string(info.name)] = info.default_value;
    for (const auto& [name, v] : given) session.organ[name] = v;
    if (auto organ = to_organ_params(session.organ); !organ)
      return fail(spec.file + ": the organ cannot be drawn with seed " + std::to_string(seed) + ": " +
                  organ.error().message);
  }

  // Pathologies: count and type per entry, then every instance on its own stream.
  std::vector<Pending> pending;
  for (std::size_t e = 0; e < spec.pathologies.size(); ++e) {
    const auto& entry = spec.pathologies[e];
    auto rng = root.stream("pathology/" + std::to_string(e));
    const PathologyType type =
        entry.type ? *entry.type : (rng.uniform01() < kRandomMyomaShare ? PathologyType::myoma : PathologyType::polyp);
    int count = entry.count.min;
    if (entry.count.clinical)
      count = rng.uniform01() < kMultipleProbability ? 2 + static_cast<int>(rng.below(2)) : 1;
    else if (entry.count.max > entry.count.min)
      count += static_cast<int>(rng.below(static_cast<std::uint64_t>(entry.count.max - entry.count.min + 1)));
    for (int k = 0; k < count; ++k) {
      auto item = root.stream("pathology/" + std::to_string(e) + "/" + std::to_string(k));
      const PolypBase base =
          entry.base ? *entry.base : (item.uniform01() < 0.5 ? PolypBase::pedunculated : PolypBase::sessile);
      std::vector<double> figo_weights(3, 0.0);
      for (int t = 0; t < 3; ++t)
        if (entry.figo_mask & (1u << t))
          figo_weights[static_cast<std::size_t>(t)] = kFigoWeights[static_cast<std::size_t>(t)];
      const int figo = static_cast<int>(weighted(item, figo_weights));
      DimPicks picks{};
      for (auto& t : picks) t = item.uniform01();
      const bool split = item.uniform01() < kSplitTipProbability;
      const std::uint64_t shape_seed = item.next();
      PathologyParameters p = materialize(entry, type, base, figo, picks);
      if (type == PathologyType::polyp && entry.split_tip == SplitTip::random) p.split_tip = split;
      p.shape_seed = shape_seed;
      if (const auto bad = check_consistency(p))
        return fail(spec.file + ": pathology[" + std::to_string(e) + "] drew inconsistent parameters with seed " +
                    std::to_string(seed) + ": " + bad->message);
      pending.push_back({e, p});
    }
  }

  // Placement: entries with one region first, then the rest by clinical weight among the regions
  // that still have room for the base (bases side by side along the region's extent).
  std::map<std::string, double, std::less<>> used;
  auto place_rng = root.stream("placement");
  std::vector<std::size_t> order(pending.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return (spec.pathologies[pending[a].entry].regions.size() == 1) >
           (spec.pathologies[pending[b].entry].regions.size() == 1);
  });
  for (const std::size_t i : order) {
    auto& p = pending[i].params;
    const auto& entry = spec.pathologies[pending[i].entry];
    std::vector<std::string> candidates;
    std::vector<double> weights;
    const double base = base_diameter_mm(p);
    const auto consider = [&](std::string_view region, bool listed) {
      const double w = region_weight(p.type, region);
      if (!listed && w <= 0.0) return;
      if (used[std::string(region)] + base > region_extent_mm(region, session.organ)) return;
      candidates.emplace_back(region);
      weights.push_back(w);
    };
    if (entry.regions.empty())
      for (const auto r : region_names()) consider(r, false);
    else
      for (const auto& r : entry.regions) consider(r, true);
    if (candidates.empty())
      return fail(spec.file + ": pathology[" + std::to_string(pending[i].entry) + "] with a " + std::to_string(base) +
                  " mm base finds no room in its regions of the organ drawn with seed " + std::to_string(seed));
    const std::size_t pick = weighted(place_rng, weights);
    p.region = candidates[pick];
    used[p.region] += base;
  }
  for (auto& item : pending) session.pathologies.push_back(std::move(item.params));
  return session;
}

std::string to_toml(const Session& session) {
  toml::table root;
  root.insert("seed", std::to_string(session.seed));
  root.insert("title", session.title);
  root.insert("task", std::string(to_string(session.task)));
  root.insert("time_limit_s", session.time_limit_s);
  toml::table organ;
  for (const auto& info : organ_parameters())
    organ.insert(std::string(info.name) + "_" + std::string(info.unit), session.organ.at(std::string(info.name)));
  root.insert("organ", std::move(organ));
  toml::array list;
  for (const auto& p : session.pathologies) {
    toml::table t;
    t.insert("type", std::string(to_string(p.type)));
    t.insert("location", p.region);
    if (p.type == PathologyType::polyp) {
      t.insert("length_mm", p.length_mm);
      t.insert("widths_mm", toml::array{p.width1_mm, p.width2_mm});
      t.insert("base", std::string(to_string(p.base)));
      t.insert("split_tip", p.split_tip);
    } else {
      t.insert("diameter_mm", p.diameter_mm);
      t.insert("figo", p.figo);
      t.insert("intramural_fraction", p.intramural_fraction);
    }
    if (p.stalk_width_mm > 0.0) {
      t.insert("stalk_width_mm", p.stalk_width_mm);
      t.insert("stalk_length_mm", p.stalk_length_mm);
    }
    t.insert("base_diameter_mm", base_diameter_mm(p));
    list.push_back(std::move(t));
  }
  root.insert("pathology", std::move(list));
  std::ostringstream out;
  out << root << "\n";
  return out.str();
}

}  // namespace hysim::scenarios
