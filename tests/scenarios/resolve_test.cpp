#include "scenarios/resolve.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "scenarios/organ_limits.hpp"
#include "scenarios/placement.hpp"

namespace hysim::scenarios {
namespace {

namespace fs = std::filesystem;
const fs::path kCases = fs::path(HYSIM_SOURCE_DIR) / "scenarios" / "cases";

CaseSpec load(const std::string& name) {
  auto l = load_case_file(kCases / (name + ".toml"));
  EXPECT_TRUE(l.ok()) << format_all(l.diagnostics);
  return *l.spec;
}

bool inside(const std::optional<Range>& r, double v) { return !r || (v >= r->min && v <= r->max); }

// Every library case resolves for many seeds into values inside the case's ranges, consistent,
// placed in allowed regions whose extents hold the bases.
TEST(Resolve, LibraryCasesResolveInsideTheirRangesForManySeeds) {
  for (const auto& entry : fs::directory_iterator(kCases)) {
    if (entry.path().extension() != ".toml") continue;
    const CaseSpec spec = load(entry.path().stem().string());
    for (std::uint64_t seed = 0; seed < 300; ++seed) {
      const auto session = resolve(spec, seed);
      ASSERT_TRUE(session) << entry.path() << " seed " << seed << ": " << session.error().message;
      for (const auto& info : organ_parameters()) {
        const double v = session->organ.at(std::string(info.name));
        EXPECT_GE(v, info.min);
        EXPECT_LE(v, info.max);
        for (const auto& [name, r] : spec.organ)
          if (name == info.name) {
            EXPECT_TRUE(v >= r.min && v <= r.max) << name;
          }
      }
      std::map<std::string, double> used;
      for (const auto& p : session->pathologies) {
        EXPECT_FALSE(check_consistency(p)) << entry.path() << " seed " << seed;
        used[p.region] += base_diameter_mm(p);
      }
      for (const auto& [region, sum] : used) EXPECT_LE(sum, region_extent_mm(region, session->organ)) << region;
      // Map instances back to entries: entries are expanded in order.
      std::size_t k = 0;
      for (const auto& e : spec.pathologies) {
        int n = 0;
        while (k < session->pathologies.size() && n < e.count.max) {
          const auto& p = session->pathologies[k];
          if (e.type && p.type != *e.type) break;
          if (!e.regions.empty()) {
            EXPECT_NE(std::find(e.regions.begin(), e.regions.end(), p.region), e.regions.end()) << p.region;
          }
          if (p.type == PathologyType::polyp) {
            EXPECT_TRUE(inside(e.length_mm, p.length_mm));
            EXPECT_TRUE(inside(e.width1_mm, p.width1_mm));
            EXPECT_TRUE(inside(e.stalk_width_mm, p.stalk_width_mm) || p.base == PolypBase::sessile);
            if (e.base) {
              EXPECT_EQ(p.base, *e.base);
            }
          } else {
            EXPECT_TRUE(inside(e.diameter_mm, p.diameter_mm));
            EXPECT_TRUE(inside(e.intramural_fraction, p.intramural_fraction));
            EXPECT_TRUE(e.figo_mask & (1u << p.figo));
          }
          ++k;
          ++n;
        }
        EXPECT_GE(n, e.count.min);
      }
      EXPECT_EQ(k, session->pathologies.size());
    }
  }
}

// What the resolver hands on is accepted downstream: the uterus model takes the organ, the
// designer generates every pathology.
TEST(Resolve, SessionsAreAcceptedByTheUterusModelAndTheDesigner) {
  for (const auto& entry : fs::directory_iterator(kCases)) {
    if (entry.path().extension() != ".toml") continue;
    const CaseSpec spec = load(entry.path().stem().string());
    for (std::uint64_t seed = 100; seed < 110; ++seed) {
      const auto session = resolve(spec, seed);
      ASSERT_TRUE(session);
      const auto organ = to_organ_params(session->organ);
      EXPECT_TRUE(organ) << entry.path() << ": " << organ.error().message;
      for (const auto& p : session->pathologies) {
        const auto designed = pathology::generate(to_designer(p));
        ASSERT_TRUE(designed) << entry.path() << " seed " << seed << ": " << designed.error().message;
        EXPECT_EQ(designed->type == pathology::PathologyType::myoma, p.type == PathologyType::myoma);
      }
    }
  }
}

TEST(Resolve, SameSeedSameSessionOtherSeedOtherSession) {
  const CaseSpec spec = load("random");
  EXPECT_EQ(to_toml(*resolve(spec, 1234)), to_toml(*resolve(spec, 1234)));
  EXPECT_NE(to_toml(*resolve(spec, 1234)), to_toml(*resolve(spec, 1235)));
  const CaseSpec fixed = load("polyp-sessile");
  EXPECT_NE(resolve(fixed, 1)->organ, resolve(fixed, 2)->organ);  // the healthy organ varies too
}

TEST(Resolve, SeedChoice) {
  CaseSpec spec = load("normal-cavity");
  EXPECT_EQ(choose_seed(spec, 7), 7u);
  spec.seed = 99;
  EXPECT_EQ(choose_seed(spec, std::nullopt), 99u);
  EXPECT_EQ(choose_seed(spec, 7), 7u);
  spec.seed.reset();
  EXPECT_NE(choose_seed(spec, std::nullopt), choose_seed(spec, std::nullopt));
}

// random.toml draws from the clinical frequencies: FIGO 0:1:2 = 86:298:81 among myomas, about
// 20 % of polyp cases multiple, polyps mostly fundal and then cornual.
TEST(Resolve, RandomCaseFollowsClinicalFrequencies) {
  const CaseSpec spec = load("random");
  constexpr int kSeeds = 6000;
  int myoma_cases = 0, polyp_cases = 0, multiple_polyp_cases = 0;
  std::array<int, 3> figo{};
  std::map<std::string, int> polyp_regions;
  for (int s = 0; s < kSeeds; ++s) {
    const auto session = resolve(spec, static_cast<std::uint64_t>(s) * 7919u + 1u);
    ASSERT_TRUE(session);
    const auto& ps = session->pathologies;
    ASSERT_GE(ps.size(), 1u);
    ASSERT_LE(ps.size(), 3u);
    if (ps[0].type == PathologyType::myoma) {
      ++myoma_cases;
      for (const auto& p : ps) ++figo[static_cast<std::size_t>(p.figo)];
    } else {
      ++polyp_cases;
      if (ps.size() > 1) ++multiple_polyp_cases;
      for (const auto& p : ps) ++polyp_regions[p.region];
    }
  }
  // Binomial proportions within 4 standard deviations.
  const auto near = [](double count, double n, double p) {
    return std::abs(count / n - p) < 4.0 * std::sqrt(p * (1 - p) / n);
  };
  EXPECT_TRUE(near(myoma_cases, kSeeds, kRandomMyomaShare));
  EXPECT_TRUE(near(multiple_polyp_cases, polyp_cases, kMultipleProbability))
      << multiple_polyp_cases << "/" << polyp_cases;
  const double myomas = figo[0] + figo[1] + figo[2];
  EXPECT_TRUE(near(figo[0], myomas, 86.0 / 465)) << figo[0];
  EXPECT_TRUE(near(figo[1], myomas, 298.0 / 465)) << figo[1];
  EXPECT_TRUE(near(figo[2], myomas, 81.0 / 465)) << figo[2];
  int most = 0;
  std::string top;
  for (const auto& [r, n] : polyp_regions)
    if (n > most) most = n, top = r;
  EXPECT_EQ(top, "fundus");
  EXPECT_GT(polyp_regions["left-cornu"] + polyp_regions["right-cornu"], polyp_regions["anterior"]);
}

TEST(Resolve, FixedValuesAreTakenExactly) {
  const auto l = parse_case(
      "format = 1\ntitle = \"t\"\nbriefing = \"b\"\n[task]\nkind = \"inspect\"\n[organ]\ncavity_length_mm = 42\n"
      "[[pathology]]\ntype = \"myoma\"\nfigo = 0\ndiameter_mm = 18\nstalk_width_mm = 5\nstalk_length_mm = 4\n"
      "location = \"fundus\"\n",
      "f.toml");
  ASSERT_TRUE(l.ok()) << format_all(l.diagnostics);
  const auto s = resolve(*l.spec, 5);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->organ.at("cavity_length"), 42.0);
  ASSERT_EQ(s->pathologies.size(), 1u);
  const auto& p = s->pathologies[0];
  EXPECT_EQ(p.figo, 0);
  EXPECT_EQ(p.diameter_mm, 18.0);
  EXPECT_EQ(p.stalk_width_mm, 5.0);
  EXPECT_EQ(p.stalk_length_mm, 4.0);
  EXPECT_EQ(p.intramural_fraction, 0.0);
  EXPECT_EQ(p.region, "fundus");
  EXPECT_EQ(base_diameter_mm(p), 5.0);
}

TEST(Resolve, SphereChordBaseAndProtrusion) {
  PathologyParameters m;
  m.type = PathologyType::myoma;
  m.figo = 2;
  m.diameter_mm = 20;
  m.intramural_fraction = 0.5;
  EXPECT_DOUBLE_EQ(base_diameter_mm(m), 20.0);  // cut through the centre
  m.intramural_fraction = 0.9;
  EXPECT_NEAR(base_diameter_mm(m), 2 * std::sqrt(10.0 * 10.0 - 8.0 * 8.0), 1e-12);
  EXPECT_NEAR(protrusion_mm(m), 2.0, 1e-12);
}

}  // namespace
}  // namespace hysim::scenarios
