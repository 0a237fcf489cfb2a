// Resect scenes for the engine tests: a case's session scene with its resection built, and the
// small cases they cut (the FIGO 1 case is the resection bench scene, engine/bench_cases.hpp).
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <utility>

#include "engine/scene_setup.hpp"
#include "engine/simulation.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine::testing {

//! A 12 mm pedunculated polyp hanging from the fundus, ahead of the scope.
inline constexpr const char* kPedunculatedPolypCase = R"(format = 1
title = "t"
briefing = "b"
[task]
kind = "resect"
[[pathology]]
type = "polyp"
location = "fundus"
base = "pedunculated"
length_mm = 12
width_mm = 7
stalk_width_mm = 3
stalk_length_mm = 5
)";

//! The session scene of a resect case's text for a seed, its resection built (options.resect set).
inline SessionScene resect_scene(const char* text, SimulationOptions options = {}, std::uint64_t seed = 1) {
  auto load = scenarios::parse_case(text, "resect.toml");
  EXPECT_TRUE(load.ok());
  if (!load.ok()) return {};
  auto session = scenarios::resolve(*load.spec, seed);
  EXPECT_TRUE(session) << session.error().message;
  if (!session) return {};
  options.resect = true;
  auto setup = build_session_scene(*session, options);
  EXPECT_TRUE(setup.scene) << (setup.error ? setup.error->message : "");
  if (!setup.scene) return {};
  EXPECT_TRUE(setup.scene->resection.has_value());
  return std::move(*setup.scene);
}

}  // namespace hysim::engine::testing
