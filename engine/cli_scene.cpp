// `hysim scene`: an organ with one or more fused pathologies (paper section 4) as one mesh file in
// millimetres with tissue labels (PLY property + a separate JSON), an optional JSON summary and
// the Figure 2 stage meshes.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "base/json.hpp"
#include "base/number.hpp"
#include "base/output_files.hpp"
#include "base/random.hpp"
#include "engine/commands.hpp"
#include "engine/pathology_flags.hpp"
#include "engine/scene_files.hpp"
#include "pathology/mesh_io.hpp"
#include "pathology/scene.hpp"

namespace hysim::engine {
namespace {

using namespace hysim::pathology;

struct SceneOptions {
  std::map<std::string, std::vector<std::string>> values;  // per pathology flag, every occurrence
  std::string location, pathologies, seed = "1", organ, out, stages;
  bool json = false;
};

constexpr const char* kPathologyFlags[] = {
    "--type",       "--diameter-mm", "--figo",           "--intramural-fraction", "--length-mm",
    "--width-mm",   "--base",        "--stalk-width-mm", "--stalk-length-mm",     "--split-tip",
    "--resolution", "--octaves"};

std::string& field(PathologyFlags& f, const std::string& flag) {
  if (flag == "--type") return f.type;
  if (flag == "--diameter-mm") return f.diameter_mm;
  if (flag == "--figo") return f.figo;
  if (flag == "--intramural-fraction") return f.intramural_fraction;
  if (flag == "--length-mm") return f.length_mm;
  if (flag == "--width-mm") return f.width_mm;
  if (flag == "--base") return f.base;
  if (flag == "--stalk-width-mm") return f.stalk_width_mm;
  if (flag == "--stalk-length-mm") return f.stalk_length_mm;
  if (flag == "--split-tip") return f.split_tip;
  if (flag == "--resolution") return f.resolution;
  return f.octaves;
}

base::Json vec_mm(const Vec3& v) { return {v.x() * 1e3, v.y() * 1e3, v.z() * 1e3}; }

// The Figure 2 stage meshes `--stages` writes.
constexpr const char* kStageFiles[] = {"before_merge.ply", "rim_connections.ply", "after_relaxation.ply"};
// Pathologies one scene may carry (the case files' limit as well).
constexpr std::uint64_t kMaxPathologies = 8;

// A pathology's parameters under the keys of its flags (--diameter-mm: "diameter_mm"), in mm.
base::Json params_json(const PathologyParams& p) {
  base::Json j = {{"type", to_string(p.type)}};
  if (p.type == PathologyType::myoma) {
    j["diameter_mm"] = p.myoma.diameter_m * 1e3;
    j["figo"] = figo_type(p.myoma);
    j["intramural_fraction"] = p.myoma.intramural_fraction;
    if (p.myoma.stalk_width_m) j["stalk_width_mm"] = *p.myoma.stalk_width_m * 1e3;
    if (p.myoma.stalk_length_m) j["stalk_length_mm"] = *p.myoma.stalk_length_m * 1e3;
  } else {
    j["length_mm"] = p.polyp.length_m * 1e3;
    j["width_mm"] = {p.polyp.width1_m * 1e3, p.polyp.width2_m * 1e3};
    j["base"] = to_string(p.polyp.base);
    if (p.polyp.stalk_width_m) j["stalk_width_mm"] = *p.polyp.stalk_width_m * 1e3;
    if (p.polyp.stalk_length_m) j["stalk_length_mm"] = *p.polyp.stalk_length_m * 1e3;
    j["split_tip"] = p.polyp.split_tip;
  }
  return j;
}

// The `--json` summary: the draw, the organ, each pathology (requested, built, fused), the model
// and the timings.
base::Json summary_json(std::uint64_t seed, int redraws, const std::string& first_draw_error, const Scene& scene,
                        double write_ms, const std::string& out, const std::filesystem::path& labels) {
  base::Json j = {{"seed", seed}, {"redraws", redraws}};
  if (redraws > 0) j["first_draw_error"] = first_draw_error;
  j["notes"] = outcome_notes(scene);
  base::Json dropped = base::Json::array();
  for (const auto& outcome : scene.outcomes)
    if (!outcome.built)
      dropped.push_back({{"requested", params_json(outcome.requested)},
                         {"attempts", outcome.attempts},
                         {"reason", outcome.first_failure}});
  j["dropped"] = std::move(dropped);

  base::Json organ = {{"source", scene.organ.source}};
  if (!scene.organ.from_file)
    for (const auto& row : organ_param_table()) organ[row.name] = organ_param_value(scene.organ.params, row);
  organ["wall_thickness_mm"] = scene.organ.wall_thickness_m * 1e3;
  organ["free_depth_mm"] = scene.organ.free_depth_m * 1e3;
  organ["cavity_volume_ml"] = scene.organ.cavity_volume_m3 * 1e6;
  organ["left_ostium_mm"] = vec_mm(scene.organ.left_ostium.position_m);
  organ["right_ostium_mm"] = vec_mm(scene.organ.right_ostium.position_m);
  j["organ"] = std::move(organ);

  double relax_ms = 0;
  base::Json pathologies = base::Json::array();
  for (std::size_t k = 0; k < scene.pathologies.size(); ++k) {
    const auto& p = scene.pathologies[k];
    relax_ms += p.timings_ms[3];
    base::Json q = {{"type", to_string(p.type)},       {"region", to_string(p.region)},
                    {"origin_mm", vec_mm(p.origin_m)}, {"axis", {p.axis.x(), p.axis.y(), p.axis.z()}},
                    {"height_mm", p.height_m * 1e3},   {"socket_depth_mm", p.socket_depth_m * 1e3}};
    if (p.type == PathologyType::myoma) {
      q["diameter_mm"] = p.params.myoma.diameter_m * 1e3;
      q["figo"] = figo_type(p.params.myoma);
      q["intramural_fraction"] = p.params.myoma.intramural_fraction;
    } else {
      q["length_mm"] = p.params.polyp.length_m * 1e3;
      q["width_mm"] = {p.params.polyp.width1_m * 1e3, p.params.polyp.width2_m * 1e3};
      q["base"] = to_string(p.params.polyp.base);
    }
    const PathologyOutcome* outcome = nullptr;
    for (const auto& o2 : scene.outcomes)
      if (o2.built == k) outcome = &o2;
    q["requested"] = params_json(outcome ? outcome->requested : p.params);
    q["built"] = params_json(p.params);
    q["drawn"] = outcome && outcome->drawn;
    q["placement_attempts"] = outcome ? outcome->attempts : 1;
    q["shrinks"] = outcome ? outcome->shrinks : 0;
    q["seed"] = p.params.seed;
    q["organ_rim"] = p.organ_rim.size();
    q["pathology_rim"] = p.pathology_rim.size();
    q["strip_triangles"] = p.strip.size();
    q["relaxation_iterations"] = p.relax_iterations;
    q["relaxation_residual_n"] = p.relax_residual_n;
    q["collision_corrected"] = p.collision_corrected;
    q["collision_max_move_mm"] = p.collision_max_move_m * 1e3;
    if (p.type == PathologyType::myoma) {
      q["lining_pull"] = p.lining_pull;
      q["room"] = {{"pushed_mm", p.room_pushed_m * 1e3},
                   {"widened_mm", p.room_widened_m * 1e3},
                   {"flattened_mm", p.room_flattened_m * 1e3}};
    }
    pathologies.push_back(std::move(q));
  }
  j["pathologies"] = std::move(pathologies);

  const auto& m = scene.model;
  j["vertices"] = scene.mesh.vertex_count();
  j["triangles"] = scene.mesh.triangle_count();
  j["nodes"] = m.node_count();
  j["springs"] = m.spring_count();
  base::Json by_kind = base::Json::object();
  for (std::size_t k = 0; k < physics::kSpringKindCount; ++k) {
    const auto kind = static_cast<physics::SpringKind>(k);
    by_kind[physics::to_string(kind)] = m.count_springs(kind);
  }
  j["springs_by_kind"] = std::move(by_kind);
  j["timings_ms"] = {{"organ", scene.timings.organ_ms},
                     {"design", scene.timings.design_ms},
                     {"fusion", scene.timings.fusion_ms},
                     {"relaxation", relax_ms},
                     {"model", scene.timings.model_ms},
                     {"verify", scene.timings.verify_ms},
                     {"write", write_ms}};
  j["total_ms"] = scene.timings.total_ms() + write_ms;
  j["out"] = out;
  j["labels"] = labels.string();
  return j;
}

int bad_input(const std::string& message) {
  std::cerr << "hysim scene: " << message << "\n";
  return kBadInput;
}

int run_scene(CLI::App* app, const SceneOptions& o) {
  SceneRequest request;
  if (const auto seed = base::parse_unsigned(o.seed, 0, UINT64_MAX, base::Hex::allowed); seed) {
    request.seed = seed.value;
  } else {
    return bad_input(base::number_message("--seed", o.seed, seed.problem, "0 to 18446744073709551615, or 0x hex"));
  }
  if (o.out.empty()) return bad_input("--out is required");
  // Every output is checked before any work: the mesh, the labels beside it, the stage folder.
  const std::filesystem::path out(o.out);
  const std::filesystem::path labels = scene_labels_path(out);
  const std::filesystem::path inputs[] = {o.organ};
  if (const auto problem = scene_output_problem("--out", out, inputs)) return bad_input(*problem);
  if (!o.stages.empty()) {
    std::error_code ec;
    if (std::filesystem::exists(o.stages, ec) && !std::filesystem::is_directory(o.stages, ec))
      return bad_input("--stages '" + o.stages + "' is a file, not a folder");
    const std::filesystem::path stage_dir(o.stages);
    const auto parent = stage_dir.has_parent_path() ? stage_dir.parent_path() : std::filesystem::path(".");
    if (!std::filesystem::is_directory(stage_dir, ec) && !std::filesystem::is_directory(parent, ec))
      return bad_input("--stages '" + o.stages + "' is in a folder that does not exist ('" + parent.string() + "')");
    for (const char* name : kStageFiles)
      if (std::filesystem::is_directory(stage_dir / name, ec))
        return bad_input("--stages '" + o.stages + "': '" + (stage_dir / name).string() + "' is a folder, not a file");
  }
  if (!o.location.empty()) {
    auto r = region_from_string(o.location);
    if (!r) return bad_input("--location " + r.error().message);
    request.location = *r;
  }
  if (!o.pathologies.empty()) {
    const auto n = base::parse_unsigned(o.pathologies, 0, kMaxPathologies);
    if (!n)
      return bad_input(base::number_message("--pathologies", o.pathologies, n.problem,
                                            "an integer 0 to " + std::to_string(kMaxPathologies)));
    request.count = static_cast<unsigned>(n.value);
  }
  // Group the pathology flags: each --type starts a pathology; flags before the first --type are an error.
  std::vector<PathologyFlags> groups;
  std::map<std::string, std::size_t> used;
  for (const CLI::Option* opt : app->parse_order()) {
    const std::string flag = "--" + opt->get_single_name();
    if (!o.values.count(flag)) continue;
    const std::string value = o.values.at(flag)[used[flag]++];
    if (flag == "--type") groups.emplace_back();
    if (groups.empty()) return bad_input(flag + " given before any --type: each pathology starts with --type");
    std::string& slot = field(groups.back(), flag);
    if (!slot.empty()) return bad_input(flag + " given twice for pathology " + std::to_string(groups.size()));
    slot = value;
  }
  if (groups.size() > kMaxPathologies)
    return bad_input(std::to_string(groups.size()) + " pathologies given (--type " + std::to_string(groups.size()) +
                     " times) (allowed: 1 to " + std::to_string(kMaxPathologies) + ")");
  if (request.count && !groups.empty() && *request.count < groups.size())
    return bad_input("--pathologies " + o.pathologies + " is fewer than the " + std::to_string(groups.size()) +
                     " pathologies given with --type (allowed: " + std::to_string(groups.size()) + " to " +
                     std::to_string(kMaxPathologies) + ")");
  for (std::size_t k = 0; k < groups.size(); ++k) {
    groups[k].seed = std::to_string(base::derive_seed(request.seed, "design/" + std::to_string(k)));
    auto params = pathology_params_from_flags(groups[k]);
    if (!params) return bad_input("pathology " + std::to_string(k + 1) + ": " + params.error().message);
    request.pathologies.push_back({*params, std::nullopt});
  }
  if (!o.organ.empty()) {
    auto organ = load_organ(o.organ);
    if (!organ) return bad_input("--organ " + organ.error().message);
    request.organ = std::move(*organ);
  }
  request.keep_stages = !o.stages.empty();
  const auto t0 = std::chrono::steady_clock::now();
  SceneResult result = build_scene(request);
  // A case the seed drew (no pathology flags) that cannot be built is redrawn, as sessions do
  // (engine::draw_session_scene): same seed, same attempts. The first failure is still reported.
  int redraws = 0;
  std::string first;  // why the first draw could not be built
  const std::uint64_t seed = request.seed;
  if (request.pathologies.empty() && !result.scene && result.error->kind == ErrorKind::does_not_fit) {
    first = result.error->message;
    for (int k = 1; k < 16 && !result.scene; ++k) {
      request.seed = base::derive_seed(seed, "redraw/" + std::to_string(k));
      result = build_scene(request);
      redraws = k;
    }
    request.seed = seed;
    if (result.scene)
      std::cerr << "hysim scene: the first draw of seed " << seed << " cannot be built (" << first << "); redrawn "
                << redraws << " time" << (redraws > 1 ? "s" : "") << "\n";
  }
  if (!result.scene) {
    std::cerr << "hysim scene: " << result.error->message << "\n";
    return exit_code(result.error->kind);
  }
  const Scene& scene = *result.scene;
  for (const std::string& note : outcome_notes(scene)) std::cerr << "hysim scene: " << note << "\n";
  // Outputs: the mesh, the labels JSON and the stages, published together or not at all.
  auto tw = std::chrono::steady_clock::now();
  base::OutputSet outputs;
  if (const auto error = stage_scene_files(outputs, out, scene)) {
    std::cerr << "hysim scene: " << *error << "\n";
    return kFailure;
  }
  if (!o.stages.empty()) {
    const std::filesystem::path dir(o.stages);
    std::error_code ec;
    const bool made_dir = !std::filesystem::exists(dir, ec);
    std::filesystem::create_directories(dir, ec);
    if (ec) return bad_input("--stages '" + o.stages + "': cannot create the folder: " + ec.message());
    const TriangleMesh* meshes[] = {&scene.stages.before_merge, &scene.stages.rim_connections,
                                    &scene.stages.after_relaxation};
    for (std::size_t k = 0; k < std::size(kStageFiles); ++k) {
      if (auto s = write_mesh(outputs.stage(dir / kStageFiles[k]), *meshes[k]); !s) {
        std::cerr << "hysim scene: " << s.error().message << "\n";
        if (made_dir) std::filesystem::remove_all(dir, ec);
        return kFailure;
      }
    }
  }
  if (const auto error = outputs.commit()) {
    std::cerr << "hysim scene: " << *error << "\n";
    return kFailure;
  }
  const double write_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tw).count();
  (void)t0;
  if (o.json)
    std::cout << base::json_text(summary_json(request.seed, redraws, first, scene, write_ms, o.out, labels)) << "\n";
  return kOk;
}

}  // namespace

void add_scene_command(CLI::App& root, Commands& commands) {
  auto* app = root.add_subcommand("scene", "Fuse one or more pathologies into a distended uterus (paper section 4)");
  auto options = std::make_shared<SceneOptions>();
  for (const char* flag : kPathologyFlags) {
    app->add_option(flag, options->values[flag],
                    std::string("Pathology flag as for `hysim generate` (repeatable: each --type starts one)"))
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->allow_extra_args(false);
  }
  app->add_option("--location", options->location,
                  "Region for pathologies: fundus, left-cornu, right-cornu, anterior, posterior, left-wall, "
                  "right-wall, isthmus, cervical-canal (default: drawn with clinical weights)");
  app->add_option("--pathologies", options->pathologies,
                  "Number of pathologies, 0-8 (missing ones drawn from the seed; 0: the healthy organ)");
  app->add_option("--seed", options->seed, "Scene seed, unsigned 64-bit (default 1)");
  app->add_option("--organ", options->organ,
                  "Organ mesh file (.ply/.obj/.off/.stl, mm) instead of the parametric uterus");
  app->add_option("--out", options->out, "Output mesh file (.ply/.obj/.off/.stl, mm); labels beside as .labels.json");
  app->add_flag("--json", options->json, "Print a JSON summary");
  app->add_option("--stages", options->stages,
                  "Folder for before_merge.ply, rim_connections.ply, after_relaxation.ply");
  commands.push_back({app, [app, options] { return run_scene(app, *options); }});
}

}  // namespace hysim::engine
