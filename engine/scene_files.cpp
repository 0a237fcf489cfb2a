#include "engine/scene_files.hpp"

#include <fstream>

#include "base/json.hpp"
#include "pathology/mesh_io.hpp"

namespace hysim::engine {

std::filesystem::path scene_labels_path(const std::filesystem::path& mesh) {
  std::filesystem::path labels = mesh;
  labels.replace_extension(".labels.json");
  return labels;
}

std::optional<std::string> scene_output_problem(const std::string& flag, const std::filesystem::path& mesh,
                                                std::span<const std::filesystem::path> inputs) {
  if (auto fmt = pathology::mesh_format_from_path(mesh); !fmt) return flag + " " + fmt.error().message;
  for (const auto& [name, path] : {std::pair{flag, mesh}, std::pair{flag + " (labels)", scene_labels_path(mesh)}})
    if (const auto problem = base::output_problem(path, inputs)) return name + " '" + path.string() + "' " + *problem;
  return std::nullopt;
}

std::optional<std::string> stage_scene_files(base::OutputSet& outputs, const std::filesystem::path& mesh,
                                             const pathology::Scene& scene) {
  if (auto s = pathology::write_mesh(outputs.stage(mesh), scene.mesh); !s) return s.error().message;
  base::Json tissue = base::Json::array(), region = base::Json::array();
  for (std::size_t v = 0; v < scene.mesh.vertex_count(); ++v)
    tissue.push_back(physics::to_string(scene.mesh.tissue[v]));
  for (std::size_t v = 0; v < scene.region.size(); ++v) region.push_back(pathology::to_string(scene.region[v]));
  const base::Json j = {
      {"vertices", scene.mesh.vertex_count()}, {"tissue", std::move(tissue)}, {"region", std::move(region)}};
  const std::filesystem::path labels = scene_labels_path(mesh);
  std::ofstream f(outputs.stage(labels), std::ios::binary);
  f << base::json_text(j) << "\n";
  f.close();
  if (!f) return "cannot write '" + labels.string() + "'";
  return std::nullopt;
}

}  // namespace hysim::engine
