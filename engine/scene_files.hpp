// A fused scene on disk as `hysim scene --out` writes it: the mesh in millimetres (.ply/.obj/.off/.stl,
// PLY with tissue labels) and, beside it, FILE.labels.json with every vertex's tissue and region.
// `hysim scene` and `hysim edit --export` share it, so an editor export is a scene file.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "base/output_files.hpp"
#include "pathology/scene.hpp"

namespace hysim::engine {

//! The labels file written beside a scene mesh: FILE.labels.json.
std::filesystem::path scene_labels_path(const std::filesystem::path& mesh);

//! Why `mesh` (or its labels beside it) cannot be written, before any work, with the flag named
//! first ("--out 'x.ply' is a folder"); empty if both can be. Also checks the mesh format.
std::optional<std::string> scene_output_problem(const std::string& flag, const std::filesystem::path& mesh,
                                                std::span<const std::filesystem::path> inputs = {});

//! Stages the mesh and its labels in `outputs` (published by its commit); the error says why not.
std::optional<std::string> stage_scene_files(base::OutputSet& outputs, const std::filesystem::path& mesh,
                                             const pathology::Scene& scene);

}  // namespace hysim::engine
