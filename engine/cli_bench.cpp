// `hysim bench physics`: spring evaluations per second on lattices of 10^3-10^6 springs (hysim's loop
// and the plain SoA double loop), the per-tick time of the default scene with a myoma and with a
// polyp by phase, substeps per region, and the myoma/polyp force-displacement curves, as one JSON
// object (--json) or a short report.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "base/json.hpp"
#include "engine/bench_cases.hpp"
#include "engine/bench_realtime.hpp"
#include "engine/cli_number.hpp"
#include "engine/commands.hpp"
#include "engine/demo_input.hpp"
#include "engine/probe_site.hpp"
#include "engine/scene_setup.hpp"
#include "physics/bench.hpp"
#include "physics/lattice.hpp"
#include "physics/probe.hpp"
#include "physics/stability.hpp"
#include "physics/step.hpp"
#include "scenarios/case.hpp"

namespace hysim::engine {

namespace {

Expected<SessionScene> bench_scene(const char* text, const SimulationOptions& sim, int substeps) {
  auto load = scenarios::parse_case(text, "bench case");
  if (!load.ok()) return fail(scenarios::format_all(load.diagnostics));
  auto session = scenarios::resolve(*load.spec, scenarios::choose_seed(*load.spec, std::nullopt));
  if (!session) return session.error();
  auto setup = build_session_scene(*session, sim);
  if (!setup.scene) return fail(setup.error->message);
  if (substeps > 1) {
    // Rebuild the plan at more substeps per tick (less added mass).
    physics::Model& m = setup.scene->model;
    m.options.substeps_per_tick = substeps;
    if (const Status planned = physics::plan_steps(m); !planned) return planned.error();
  }
  return std::move(*setup.scene);
}

struct BenchOptions {
  bool json = false;
  int ticks = 4000;
  int substeps = 1;
  double tick_ms = 1.0;
  double pressure_mmhg = 60.0;
  bool quick = false;
};

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// A figure as the report prints it: six significant digits, null if not finite.
base::Json figure(double v) { return base::rounded_number(v, 6); }

// The 1-minute load average of /proc/loadavg, null if it cannot be read.
base::Json load_average() {
  std::ifstream f("/proc/loadavg");
  double one = 0;
  if (!(f >> one)) return nullptr;
  return one;
}

base::Json phases_json(const physics::TickTiming& t) {
  return {{"springs", figure(t.springs_ms)},
          {"pressure", figure(t.pressure_ms)},
          {"collisions", figure(t.collisions_ms)},
          {"integration", figure(t.integration_ms)},
          {"unit", "ms per tick (mean)"}};
}

base::Json timing_json(const physics::TickTiming& t) {
  return {{"tick_median_ms", figure(t.median_ms)},
          {"tick_p99_ms", figure(t.p99_ms)},
          {"tick_mean_ms", figure(t.mean_ms)},
          {"ticks", t.ticks},
          {"substeps_per_tick", figure(t.substeps_per_tick)},
          {"blowups", t.blowups},
          {"max_device_force_n", figure(t.max_device_force_n)},
          {"phases", phases_json(t)}};
}

// The demonstration carving the bench myoma: every tick timed; the cutting ticks (the loop
// electrode's pedal held) are the ones the resection adds work to, and they re-shape the surface in
// the tick itself, so the slowest of them bounds the surface update.
struct CuttingTiming {
  double median_ms = 0, p99_ms = 0, max_ms = 0, real_time_factor = 0;
  std::size_t cutting_ticks = 0;
};

Expected<CuttingTiming> time_cutting(const SimulationOptions& base, std::size_t wanted_ticks) {
  SimulationOptions sim = base;
  sim.resect = true;
  auto scene = bench_scene(kResectBenchCase, sim, 1);
  if (!scene) return scene.error();
  Simulation s(std::move(*scene), sim);
  DemoInput demo(s);
  std::vector<double> cutting;
  cutting.reserve(wanted_ticks);
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t limit = static_cast<std::uint64_t>(120.0 / sim.tick_s);
  while (cutting.size() < wanted_ticks && s.ticks() < limit && !demo.finished()) {
    const TickInputs in = demo.next(s.ticks(), s.time_s());
    const auto a = std::chrono::steady_clock::now();
    s.tick(in);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
    if (s.resection()->cutting()) cutting.push_back(ms);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CuttingTiming t;
  t.cutting_ticks = cutting.size();
  t.real_time_factor = wall_s > 0 ? s.time_s() / wall_s : 0.0;
  if (cutting.empty()) return t;
  std::sort(cutting.begin(), cutting.end());
  t.median_ms = cutting[cutting.size() / 2];
  t.p99_ms = cutting[std::min(cutting.size() - 1, cutting.size() * 99 / 100)];
  t.max_ms = cutting.back();
  return t;
}

int run_bench(const BenchOptions& opt) {
  using namespace physics;
  // Lattices 10^3 .. 10^6 springs.
  const std::size_t sizes[] = {1000, 10000, 100000, 1000000};
  base::Json lattices = base::Json::array();
  LatticeSpeed largest;
  for (const std::size_t target : sizes) {
    if (opt.quick && target > 100000) continue;
    const Model lattice = make_speed_lattice(target);
    const LatticeSpeed r = measure_lattice(lattice, opt.quick ? 0.2 : 1.0);
    lattices.push_back({{"springs", r.springs},
                        {"evals_per_s", figure(r.evals_per_s)},
                        {"baseline_evals_per_s", figure(r.baseline_evals_per_s)}});
    largest = r;
  }

  // The default scenes: a session's fused organ (default resolution) with a myoma, and with a polyp,
  // stepped exactly as a session steps them, the tool pressing the pathology's tip.
  SimulationOptions sim;
  sim.tick_s = opt.tick_ms * 1e-3;
  sim.initial_pressure_mmhg = opt.pressure_mmhg;
  auto myoma = bench_scene(kMyomaBenchCase, sim, opt.substeps);
  if (!myoma) {
    std::cerr << "hysim bench physics: myoma scene: " << myoma.error().message << "\n";
    return kFailure;
  }
  auto polyp = bench_scene(kPolypBenchCase, sim, opt.substeps);
  if (!polyp) {
    std::cerr << "hysim bench physics: polyp scene: " << polyp.error().message << "\n";
    return kFailure;
  }
  const double pressure = mmhg_to_pa(opt.pressure_mmhg);
  const auto ticks = static_cast<std::size_t>(opt.ticks);
  const auto time_scene = [&](const SessionScene& s) {
    const SceneTarget& target = s.targets.back();  // the pathology's tip
    ToolPath path{.point_m = target.position_m, .outward = target.outward, .depth_m = 2.5e-3, .period_s = 1.0};
    return measure_ticks(s.model, path, pressure, ticks, 200);
  };
  const TickTiming tm = time_scene(*myoma);
  const TickTiming tp = time_scene(*polyp);
  const auto cut = time_cutting(sim, opt.quick ? 500 : 5000);
  if (!cut) {
    std::cerr << "hysim bench physics: resection scene: " << cut.error().message << "\n";
    return kFailure;
  }
  const Model& m = myoma->model;

  // Force-displacement at the device: myoma and polyp tissue blocks, same sphere, same coupling.
  const double disp[] = {0.5e-3, 1.0e-3, 1.5e-3, 2.0e-3};
  BlockSpec block;
  block.nx = block.ny = 13;
  block.nz = 6;
  ProbeSpec probe;
  probe.surface_point_m = Vec3(6e-3, 6e-3, 5e-3);
  probe.settle_ticks = opt.quick ? 400 : 1500;
  base::Json dmm = base::Json::array(), fm = base::Json::array(), fp = base::Json::array(), ratio = base::Json::array();
  block.material = Material::myoma;
  const auto cm = probe_curve(*make_block(block).build(default_scene_options()), probe, disp);
  block.material = Material::polyp;
  const auto cp = probe_curve(*make_block(block).build(default_scene_options()), probe, disp);
  for (std::size_t i = 0; i < cm.size(); ++i) {
    dmm.push_back(figure(disp[i] * 1e3));
    fm.push_back(figure(cm[i].device_force_n));
    fp.push_back(figure(cp[i].device_force_n));
    ratio.push_back(figure(cm[i].device_force_n / cp[i].device_force_n));
  }

  // The same probe on the fused scenes: the device pressed along the surface normal at the point of
  // the pathology's outer half nearest its axis with room for the sphere in front of it (the bench
  // polyp's tip is 2-3 mm from the opposite wall: a 4 mm ball pressed there is wedged, not probing).
  ProbeSpec fused_spec;
  fused_spec.pressure_pa = pressure;
  fused_spec.settle_ticks = opt.quick ? 300 : 1000;
  const double wanted_room = 2.0 * fused_spec.tool_radius_m + 4.0e-3;
  const auto fused_probe = [&](const SessionScene& s, pathology::Tissue tissue, ProbeSite& site) {
    site = probe_site(s, s.targets.back(), tissue, wanted_room).value_or(ProbeSite{});
    ProbeSpec spec = fused_spec;
    spec.surface_point_m = site.point_m;
    spec.outward = site.outward;
    return probe_curve(s.model, spec, disp);
  };
  ProbeSite site_m, site_p;
  const auto fcm = fused_probe(*myoma, pathology::Tissue::myoma, site_m);
  const auto fcp = fused_probe(*polyp, pathology::Tissue::polyp, site_p);
  const auto site_json = [&](const ProbeSite& site) {
    return base::Json{{"room_mm", figure(site.room_m * 1e3)}, {"axis_angle_deg", figure(site.axis_angle_deg)}};
  };
  base::Json ffm = base::Json::array(), ffp = base::Json::array(), fratio = base::Json::array();
  for (std::size_t i = 0; i < fcm.size(); ++i) {
    ffm.push_back(figure(fcm[i].device_force_n));
    ffp.push_back(figure(fcp[i].device_force_n));
    fratio.push_back(figure(fcp[i].device_force_n > 0 ? fcm[i].device_force_n / fcp[i].device_force_n : 0.0));
  }

  base::Json regions = base::Json::object();
  for (std::size_t k = 0; k < kMaterialCount; ++k) {
    const RegionPlan& r = m.regions[k];
    if (r.nodes == 0) continue;
    regions[to_string(static_cast<Material>(k))] = {{"nodes", r.nodes},
                                                    {"substeps", r.substeps},
                                                    {"substeps_unscaled", r.substeps_unscaled},
                                                    {"min_critical_step_us", figure(r.min_critical_step_s * 1e6)},
                                                    {"max_mass_factor", figure(r.max_mass_factor)},
                                                    {"added_mass_fraction", figure(r.added_mass_fraction)}};
  }
  std::size_t free_nodes = 0;
  for (const auto& [begin, end] : m.free_runs) free_nodes += end - begin;

  const base::Json j = {
      {"spring_evals_per_s", figure(largest.evals_per_s)},
      {"lattice_springs", largest.springs},
      {"baseline_soa_evals_per_s", figure(largest.baseline_evals_per_s)},
      {"speedup_vs_baseline", figure(largest.evals_per_s / largest.baseline_evals_per_s)},
      {"lattices", std::move(lattices)},
      {"scene",
       "fused session scene: default organ, seed 2, FIGO 1 myoma 8 mm posterior (polyp scene: sessile 10 mm "
       "fundal polyp)"},
      {"scene_nodes", m.node_count()},
      {"scene_springs", m.spring_count()},
      {"scene_springs_stepped", m.stepped_springs},
      {"scene_free_nodes", free_nodes},
      {"scene_triangles", m.triangle_count()},
      {"tick_ms", figure(opt.tick_ms)},
      {"pressure_mmhg", figure(opt.pressure_mmhg)},
      {"scene_tick_median_ms", figure(tm.median_ms)},
      {"scene_tick_p99_ms", figure(tm.p99_ms)},
      {"substeps_per_tick", m.substeps_per_tick},
      {"phases", phases_json(tm)},
      {"regions", std::move(regions)},
      {"myoma_scene", timing_json(tm)},
      {"polyp_scene", timing_json(tp)},
      {"probe",
       {{"displacement_mm", dmm},
        {"myoma_force_n", std::move(fm)},
        {"polyp_force_n", std::move(fp)},
        {"ratio", std::move(ratio)},
        {"coupling_n_per_m", 600},
        {"tool_radius_mm", 2},
        {"scene", "13x13x6 lattice of 1 mm, bottom fixed"}}},
      {"fused_probe",
       {{"displacement_mm", dmm},
        {"myoma_force_n", std::move(ffm)},
        {"polyp_force_n", std::move(ffp)},
        {"ratio", std::move(fratio)},
        {"myoma_site", site_json(site_m)},
        {"polyp_site", site_json(site_p)},
        {"scene",
         "the fused myoma and polyp scenes, pressed along the surface normal where the sphere has room, "
         "nearest the pathology axis"}}},
      {"cutting_tick_median_ms", figure(cut->median_ms)},
      {"cutting_tick_p99_ms", figure(cut->p99_ms)},
      {"surface_update_ms", figure(cut->max_ms)},
      {"cutting_ticks", cut->cutting_ticks},
      {"resection_real_time_factor", figure(cut->real_time_factor)},
      {"cutting_scene",
       "the demonstration carving a 12 mm FIGO 1 anterior myoma (seed 1); the surface is re-shaped "
       "in the cutting tick, so surface_update_ms is the slowest cutting tick"},
      {"load_average_1min", load_average()}};
  if (opt.json) {
    std::cout << base::json_text(j) << "\n";
  } else {
    std::cout << "springs: " << num(largest.evals_per_s) << " evals/s on " << largest.springs << " springs ("
              << num(largest.evals_per_s / largest.baseline_evals_per_s) << "x the plain SoA loop)\n"
              << "scene (" << m.node_count() << " nodes, " << m.spring_count() << " springs, myoma): tick median "
              << num(tm.median_ms) << " ms, p99 " << num(tm.p99_ms) << " ms\n"
              << "polyp scene: tick median " << num(tp.median_ms) << " ms, p99 " << num(tp.p99_ms) << " ms\n"
              << "cutting (resection demonstration): tick median " << num(cut->median_ms) << " ms, p99 "
              << num(cut->p99_ms) << " ms, slowest (surface update) " << num(cut->max_ms) << " ms, "
              << num(cut->real_time_factor) << "x real time\n"
              << "(--json for every figure)\n";
  }
  return (tm.blowups == 0 && tp.blowups == 0) ? kOk : kFailure;
}

}  // namespace

void add_bench_command(CLI::App& root, Commands& commands) {
  auto* bench = root.add_subcommand("bench", "Measure the speed of a module");
  bench->require_subcommand(1);
  auto* physics = bench->add_subcommand("physics", "Spring evaluations/s, scene tick time by phase, probe curves");
  auto opt = std::make_shared<BenchOptions>();
  physics->add_flag("--json", opt->json, "Print one JSON object");
  physics->add_option("--ticks", opt->ticks, "Timed ticks per scene")->transform(integer_in(100, 1000000));
  physics->add_option("--substeps", opt->substeps, "Substeps per tick (mass scaling covers the rest)")
      ->transform(integer_in(1, 64));
  physics->add_option("--tick-ms", opt->tick_ms, "Tick [ms]")->transform(real_in(0.25, 2.0, "ms"));
  physics->add_option("--pressure-mmhg", opt->pressure_mmhg, "Distension pressure [mmHg]")
      ->transform(real_in(0.0, 200.0, "mmHg"));
  physics->add_flag("--quick", opt->quick, "Smaller lattices and shorter runs (for smoke tests)");
  commands.push_back({physics, [opt] { return run_bench(*opt); }});
  add_bench_realtime_command(*bench, commands);
}

}  // namespace hysim::engine
