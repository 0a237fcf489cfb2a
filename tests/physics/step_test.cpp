// step(): statics, explosion recovery, no allocation, the stand-in scene over a minute.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "physics/stability.hpp"
#include "physics/step.hpp"
#include "physics/support/allocation_counter.hpp"
#include "physics/support/cavity.hpp"

namespace hysim::physics {
namespace {

// N masses hanging below a fixed node: spring j (above node j) carries (N - j + 1) m g.
struct HangingChain {
  int n = 10;
  double m = 2e-3, k = 40.0, rest = 0.002, g = 9.81;
  Model build(SolverOptions o) const {
    o.gravity_m_s2 = Vec3(0, 0, -g);
    ModelBuilder b;
    // Hung around z = 0, where float positions resolve about 1 nm.
    const double top = rest * n / 2.0;
    b.fix_node(b.add_node({0, 0, top}, 1.0, Material::myometrium));
    for (int j = 1; j <= n; ++j) b.add_node({0, 0, top - rest * j}, m, Material::myometrium);
    for (int j = 1; j <= n; ++j)
      b.add_spring({.a = static_cast<std::uint32_t>(j - 1),
                    .b = static_cast<std::uint32_t>(j),
                    .rest_length_m = rest,
                    .stiffness_n_per_m = k,
                    .damping_n_s_per_m = 0.02});
    auto model = b.build(o);
    EXPECT_TRUE(model) << model.error().message;
    return std::move(*model);
  }
  void expect_static_sag(const Model& model, int ticks) const {
    State s = make_state(model);
    for (int t = 0; t < ticks; ++t) ASSERT_EQ(step(model, s), StepStatus::ok);
    for (int j = 1; j <= n; ++j) {
      const double stretch =
          s.position(static_cast<std::size_t>(j - 1)).z() - s.position(static_cast<std::size_t>(j)).z() - rest;
      EXPECT_NEAR(stretch / ((n - j + 1) * m * g / k), 1.0, 1e-3) << "spring " << j;
    }
  }
};

TEST(Statics, HangingChainSagIsAnalytic) {
  const HangingChain chain;
  SolverOptions o;
  o.mass_scaling = false;  // physical masses, uniform substeps
  o.mass_damping_per_s = 20.0;
  const Model model = chain.build(o);
  EXPECT_EQ(model.regions[static_cast<std::size_t>(Material::myometrium)].max_mass_factor, 1.0);
  chain.expect_static_sag(model, 8000);
}

TEST(Statics, MassScalingLeavesTheStaticCurveUnchanged) {
  // The same chain, a hundred times stiffer, at a 2 ms tick with one substep: most of the mass is
  // added mass, gravity still acts on the physical mass, the sag is still (N - j + 1) m g / k.
  HangingChain chain;
  chain.k = 4000.0;
  SolverOptions o;
  o.tick_s = 2e-3;
  o.substeps_per_tick = 1;
  o.mass_damping_per_s = 20.0;
  const Model model = chain.build(o);
  EXPECT_GT(model.regions[static_cast<std::size_t>(Material::myometrium)].max_mass_factor, 5.0);
  EXPECT_EQ(model.substeps_per_tick, 1);
  chain.expect_static_sag(model, 20000);
}

TEST(Recovery, NaNIsDetectedCountedAndUndone) {
  const Model model = HangingChain{}.build(SolverOptions{});
  State s = make_state(model);
  for (int t = 0; t < 10; ++t) ASSERT_EQ(step(model, s), StepStatus::ok);
  const std::vector<float> before = s.x;
  s.v[4 * 3 + 1] = std::numeric_limits<float>::quiet_NaN();
  s.work.good_x.assign(s.work.good_x.size(), 0.0f);  // step() must refresh the good copy itself
  EXPECT_EQ(step(model, s), StepStatus::restored);
  EXPECT_EQ(s.blowups, 1u);
  EXPECT_EQ(s.x, before);
  EXPECT_TRUE(s.device_force_n.isZero());
}

TEST(Recovery, ExplosionFromAnUnstableStepIsUndone) {
  // Force the substep to three times the critical step: the state grows, the step notices when a
  // node exceeds max_speed, and every tick after that returns to the last good state.
  SolverOptions o;
  o.mass_scaling = false;
  HangingChain chain;
  chain.k = 8000.0;  // critical step 0.5 ms
  Model model = chain.build(o);
  ASSERT_LT(critical_step(model), 0.6e-3);
  model.substep_s = 1.0;  // tampered plan: one 2 ms substep per tick
  State s = make_state(model);
  s.set_position(5, s.position(5) + Vec3(1e-4, 0, 0));
  int restored = 0;
  for (int t = 0; t < 2000; ++t) restored += step(model, s, 2e-3) == StepStatus::restored;
  EXPECT_GT(restored, 0);
  EXPECT_EQ(s.blowups, static_cast<std::uint64_t>(restored));
  for (const float x : s.x) ASSERT_TRUE(std::isfinite(x));
  for (std::size_t i = 0; i < s.node_count(); ++i) EXPECT_LE(s.velocity(i).norm(), o.max_speed_m_s);
}

TEST(Allocation, StepAllocatesNothing) {
  // The stand-in scene at low resolution, with pressure, a tool in contact and pathology contact.
  CavitySpec spec;
  spec.around = 24;
  spec.rings = 10;
  spec.pathology = Pathology::polyp;
  CavityScene scene = make_cavity(spec);
  const auto model = scene.builder.build(default_scene_options());
  ASSERT_TRUE(model) << model.error().message;
  for (const Integrator integrator : {Integrator::symplectic_euler, Integrator::velocity_verlet}) {
    Model m = *model;
    m.options.integrator = integrator;
    State s = make_state(m);
    s.cavity_pressure_pa = mmhg_to_pa(60.0);
    s.tool.active = true;
    s.tool.shape_count = 2;
    s.tool.shapes[0] = {.a_m = Vec3::Zero(), .b_m = Vec3::Zero(), .radius_m = 1.5e-3};
    s.tool.shapes[1] = {.a_m = Vec3(0, 0, -0.004), .b_m = Vec3(0, 0, -0.02), .radius_m = 1.0e-3};
    s.tool.device_position_m = scene.pathology_apex_m + 2e-3 * scene.pathology_normal;
    StepProfile profile;
    step(m, s, 1e-3, &profile);  // warm-up
    const std::size_t before = testing::allocation_count();
    for (int t = 0; t < 200; ++t) {
      s.tool.device_position_m -= 2e-5 * scene.pathology_normal;  // press in
      step(m, s, 1e-3, &profile);
    }
    EXPECT_EQ(testing::allocation_count() - before, 0u) << to_string(integrator);
    EXPECT_TRUE(s.in_contact);
  }
}

// The stand-in myoma cavity at reduced resolution (the full one is benchmarked, not run for a minute
// under sanitizers), same generator and options, at rest, with a 2 mm ball for a tool.
struct ProbedMyoma {
  CavityScene scene;
  Model model;
  State state;
};
ProbedMyoma probed_myoma() {
  CavitySpec spec;
  spec.around = 24;
  spec.rings = 10;
  ProbedMyoma p{make_cavity(spec), {}, {}};
  auto model = p.scene.builder.build(default_scene_options());
  EXPECT_TRUE(model) << model.error().message;
  if (model) p.model = std::move(*model);
  p.state = make_state(p.model);
  p.state.tool.active = true;
  p.state.tool.shape_count = 1;
  p.state.tool.shapes[0] = {.a_m = Vec3::Zero(), .b_m = Vec3::Zero(), .radius_m = 2e-3};
  return p;
}

TEST(Scene, MyomaCavityRunsSixtySecondsAtOneKilohertz) {
  // Pressure swings, the tool presses the myoma and slides off.
  ProbedMyoma p = probed_myoma();
  ASSERT_GT(p.model.node_count(), 0u);
  double max_force = 0.0;
  for (int t = 0; t < 60000; ++t) {
    const double time = t * 1e-3;
    p.state.cavity_pressure_pa = mmhg_to_pa(60.0 + 30.0 * std::sin(0.5 * time));
    const double press = 2e-3 * (1.0 - std::cos(2.0 * time));  // 0 .. 4 mm into the myoma
    p.state.tool.device_position_m = p.scene.pathology_apex_m + (2.5e-3 - press) * p.scene.pathology_normal +
                                     Vec3(3e-3 * std::sin(0.3 * time), 0, 0);
    ASSERT_EQ(step(p.model, p.state), StepStatus::ok) << "tick " << t;
    max_force = std::max(max_force, p.state.device_force_n.norm());
  }
  EXPECT_EQ(p.state.blowups, 0u);
  for (const float x : p.state.x) ASSERT_TRUE(std::isfinite(x));
  EXPECT_GT(max_force, 0.1);  // the myoma was felt
  EXPECT_LE(max_force, p.state.haptic.max_force_n + 1e-9);
}

}  // namespace
}  // namespace hysim::physics

namespace hysim::physics {
namespace {

TEST(Pressure, TheRestShapeIsInEquilibriumAtTheRestPressure) {
  // The stand-in cavity built distended at 80 mmHg: at 80 mmHg nothing moves; at 40 mmHg the cavity
  // shrinks; below min_pressure_pa the load stops growing.
  CavitySpec spec;
  spec.around = 24;
  spec.rings = 10;
  spec.pathology = Pathology::none;
  CavityScene scene = make_cavity(spec);
  SolverOptions o = default_scene_options();
  o.rest_pressure_pa = mmhg_to_pa(80.0);
  o.min_pressure_pa = mmhg_to_pa(40.0);
  const auto model = scene.builder.build(o);
  ASSERT_TRUE(model) << model.error().message;
  const auto settle = [&](double mmhg) {
    State s = make_state(*model);
    s.cavity_pressure_pa = mmhg_to_pa(mmhg);
    for (int t = 0; t < 3000; ++t) EXPECT_EQ(step(*model, s), StepStatus::ok);
    return enclosed_volume(*model, s);
  };
  const double rest = enclosed_volume(*model, make_state(*model));
  EXPECT_NEAR(settle(80.0), rest, 1e-6 * std::abs(rest));  // gravity sag only
  const double at40 = settle(40.0);
  EXPECT_LT(std::abs(at40), 0.999 * std::abs(rest));
  EXPECT_NEAR(settle(0.0), at40, 1e-6 * std::abs(rest));  // floored at 40 mmHg
}

TEST(Recovery, AfterARestoreTheContactLoadsComeBackGradually) {
  // A load that broke a tick would break the next one the same way: the tissue's share of the
  // contact loads drops to a quarter per restore (floor 1/256) and grows by 10 % per good tick.
  const Model model = HangingChain{}.build(SolverOptions{});
  State s = make_state(model);
  EXPECT_EQ(s.contact_load_scale, 1.0);
  for (int restore = 0; restore < 6; ++restore) {
    s.v[4 * 3 + 1] = std::numeric_limits<float>::quiet_NaN();
    ASSERT_EQ(step(model, s), StepStatus::restored);
  }
  EXPECT_DOUBLE_EQ(s.contact_load_scale, kMinLoadScale);  // 4^-6 is below the floor
  ASSERT_EQ(step(model, s), StepStatus::ok);
  EXPECT_DOUBLE_EQ(s.contact_load_scale, kMinLoadScale * kLoadRecovery);
  for (int t = 0; t < 100; ++t) ASSERT_EQ(step(model, s), StepStatus::ok);
  EXPECT_EQ(s.contact_load_scale, 1.0);  // 1.1^59 > 256: whole again within 60 ticks
}

TEST(Recovery, ARestoredTickRestartsFromRest) {
  // Restoring x and v of a tick that failed would fail again forever under the same input: the
  // restored state keeps the positions and drops the velocities.
  const Model model = HangingChain{}.build(SolverOptions{});
  State s = make_state(model);
  for (int t = 0; t < 10; ++t) ASSERT_EQ(step(model, s), StepStatus::ok);
  s.v[4 * 3 + 1] = std::numeric_limits<float>::quiet_NaN();
  ASSERT_EQ(step(model, s), StepStatus::restored);
  for (const float v : s.v) ASSERT_EQ(v, 0.0f);
  EXPECT_EQ(step(model, s), StepStatus::ok);
}

}  // namespace
}  // namespace hysim::physics

namespace hysim::physics {
namespace {

// Sleep: the stand-in cavity with a polyp, built distended at 80 mmHg, let down to 60 mmHg (the walls
// move in by a fraction of a millimetre and come to rest), untouched.
struct Sleepy {
  CavityScene scene;
  Model model;
  explicit Sleepy(double sleep_speed_m_s) {
    CavitySpec spec;
    spec.around = 24;
    spec.rings = 10;
    spec.pathology = Pathology::polyp;
    scene = make_cavity(spec);
    SolverOptions o = default_scene_options();
    o.rest_pressure_pa = mmhg_to_pa(80.0);
    o.sleep_speed_m_s = sleep_speed_m_s;
    auto built = scene.builder.build(o);
    EXPECT_TRUE(built) << built.error().message;
    model = std::move(*built);
  }
  State settled(int ticks) const {
    State s = make_state(model);
    s.cavity_pressure_pa = mmhg_to_pa(60.0);
    s.tool.active = true;
    s.tool.shape_count = 1;
    s.tool.shapes[0] = {.a_m = Vec3::Zero(), .b_m = Vec3::Zero(), .radius_m = 1.5e-3};
    s.tool.device_position_m = scene.pathology_apex_m + 6e-3 * scene.pathology_normal;  // clear of it
    for (int t = 0; t < ticks; ++t) EXPECT_EQ(step(model, s), StepStatus::ok);
    return s;
  }
};

double largest_gap_m(const State& a, const State& b) {
  double gap = 0.0;
  for (std::size_t i = 0; i < a.node_count(); ++i) gap = std::max(gap, (a.position(i) - b.position(i)).norm());
  return gap;
}

TEST(Sleep, IsOffByDefault) {
  const Model model = HangingChain{}.build(SolverOptions{});
  State s = make_state(model);
  for (int t = 0; t < 3000; ++t) ASSERT_EQ(step(model, s), StepStatus::ok);
  EXPECT_FALSE(s.asleep);
  EXPECT_EQ(s.asleep_ticks, 0u);
}

TEST(Sleep, AnUntouchedSceneAtRestSleepsWhereTheAwakeSolverComesToRest) {
  const Sleepy sleepy(1e-4), awake(0.0);
  State s = sleepy.settled(2000);
  const State reference = awake.settled(2000);
  EXPECT_TRUE(s.asleep);
  EXPECT_GE(s.sleeps, 1u);
  EXPECT_GT(s.asleep_ticks, 1000u);  // it settles within a fraction of a second (mass damping 150/s)
  EXPECT_GT(largest_gap_m(s, make_state(sleepy.model)), 50e-6);  // it did move before it slept
  EXPECT_FALSE(reference.asleep);
  EXPECT_EQ(reference.asleep_ticks, 0u);
  // Where it stopped is where the awake solver is: 0.1 mm/s is 0.1 um a tick.
  EXPECT_LT(largest_gap_m(s, reference), 1e-6);
  // Asleep, ticks advance time exactly and move nothing.
  const std::vector<float> x = s.x;
  const double t0 = s.time_s;
  const std::uint64_t ticks = s.ticks;
  for (int t = 0; t < 100; ++t) ASSERT_EQ(step(sleepy.model, s), StepStatus::ok);
  EXPECT_EQ(s.x, x);
  EXPECT_EQ(s.ticks, ticks + 100);
  EXPECT_NEAR(s.time_s - t0, 0.1, 1e-12);
  EXPECT_TRUE(s.asleep);
}

TEST(Sleep, TheToolWakesItInTheTickItTouchesAndFeelsWhatTheAwakeSceneFeels) {
  const Sleepy sleepy(1e-4), awake(0.0);
  State s = sleepy.settled(2000), r = awake.settled(2000);
  ASSERT_TRUE(s.asleep);
  // Press into the polyp at 20 mm/s and out again: the same forces, tick by tick.
  int first_s = -1, first_r = -1;
  double largest = 0.0, worst = 0.0;
  for (int t = 0; t < 600; ++t) {
    const double depth = 2e-5 * (t < 300 ? t : 600 - t);
    for (State* st : {&s, &r})
      st->tool.device_position_m = sleepy.scene.pathology_apex_m + (6e-3 - depth) * sleepy.scene.pathology_normal;
    ASSERT_EQ(step(sleepy.model, s), StepStatus::ok);
    ASSERT_EQ(step(awake.model, r), StepStatus::ok);
    if (first_s < 0 && s.device_force_n.norm() > 0.0) first_s = t;
    if (first_r < 0 && r.device_force_n.norm() > 0.0) first_r = t;
    if (s.in_contact) {
      EXPECT_FALSE(s.asleep) << "tick " << t;
    }
    largest = std::max(largest, r.device_force_n.norm());
    worst = std::max(worst, (s.device_force_n - r.device_force_n).norm());
  }
  ASSERT_GE(first_r, 0);
  EXPECT_EQ(first_s, first_r);
  EXPECT_GT(largest, 0.05);
  EXPECT_LT(worst, 0.01 * largest);
  // Out of contact again, it falls asleep again.
  for (int t = 0; t < 1000; ++t) ASSERT_EQ(step(sleepy.model, s), StepStatus::ok);
  EXPECT_TRUE(s.asleep);
  EXPECT_GE(s.sleeps, 2u);
}

TEST(Sleep, APressureChangeBeyondTheThresholdOrAHandSetNodeWakesIt) {
  const Sleepy sleepy(1e-4);
  State s = sleepy.settled(2000);
  ASSERT_TRUE(s.asleep);
  const double p0 = s.cavity_pressure_pa;
  s.cavity_pressure_pa = p0 + 0.5 * sleepy.model.options.wake_pressure_pa;
  ASSERT_EQ(step(sleepy.model, s), StepStatus::ok);
  EXPECT_TRUE(s.asleep);
  s.cavity_pressure_pa = p0 + 1.5 * sleepy.model.options.wake_pressure_pa;
  ASSERT_EQ(step(sleepy.model, s), StepStatus::ok);
  EXPECT_FALSE(s.asleep);
  // A large change moves the wall, and the scene sleeps again once it has come to rest there.
  s.cavity_pressure_pa = mmhg_to_pa(70.0);
  const std::vector<float> before = s.x;
  for (int t = 0; t < 2000; ++t) ASSERT_EQ(step(sleepy.model, s), StepStatus::ok);
  EXPECT_NE(s.x, before);
  EXPECT_TRUE(s.asleep);
  s.set_position(sleepy.model.free_runs.front()[0], s.position(sleepy.model.free_runs.front()[0]));
  EXPECT_FALSE(s.asleep);
}

// FNV-1a over the bytes of the positions and velocities.
std::uint64_t state_bits_hash(const State& s) {
  std::uint64_t h = 14695981039346656037ull;
  for (const std::vector<float>* a : {&s.x, &s.v}) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(a->data());
    for (std::size_t i = 0; i < a->size() * sizeof(float); ++i) h = (h ^ bytes[i]) * 1099511628211ull;
  }
  return h;
}

TEST(Determinism, TheStandInSceneReachesItsKnownHash) {
  // Box2D style: 500 ticks of the stand-in myoma cavity under a swinging pressure and a pressing
  // tool end in these exact bits on every build of this code (SSE2, no FMA contraction: see
  // cmake/HysimModule.cmake). A change here means the physics computes something else: if that
  // is intended, update the constant and say why in the commit.
  ProbedMyoma p = probed_myoma();
  ASSERT_GT(p.model.node_count(), 0u);
  double largest = 0.0;
  for (int t = 0; t < 500; ++t) {
    p.state.cavity_pressure_pa = mmhg_to_pa(60.0 + 0.06 * t);
    p.state.tool.device_position_m = p.scene.pathology_apex_m + (2.5e-3 - 6e-6 * t) * p.scene.pathology_normal;
    ASSERT_EQ(step(p.model, p.state), StepStatus::ok) << "tick " << t;
    largest = std::max(largest, p.state.device_force_n.norm());
  }
  EXPECT_GT(largest, 0.01) << "the tool touched the myoma";
  EXPECT_EQ(state_bits_hash(p.state), 0x651a2d874eb20ddaull) << std::hex << state_bits_hash(p.state);
}

}  // namespace
}  // namespace hysim::physics
