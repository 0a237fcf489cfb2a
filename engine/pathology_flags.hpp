// The pathology flags of `hysim generate`, reusable by other subcommands (e.g. `hysim scene`):
// add them to a CLI::App, then convert what was given into validated PathologyParams.
// Values are taken as text and parsed here, so every error is one line naming the flag.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "base/expected.hpp"
#include "pathology/designer.hpp"

namespace hysim::engine {

//! The raw flag values; must outlive parsing. Empty string = flag not given.
struct PathologyFlags {
  std::string type, diameter_mm, figo, intramural_fraction, length_mm, width_mm, base, stalk_width_mm, stalk_length_mm,
      split_tip, seed, resolution, octaves;
};

//! Adds --type, --diameter-mm, --figo, --intramural-fraction, --length-mm, --width-mm, --base,
//! --stalk-width-mm, --stalk-length-mm, --split-tip, --seed, --resolution, --octaves.
void add_pathology_flags(CLI::App& app, PathologyFlags& flags);

//! Millimetres -> metres, defaults filled (pathology::with_defaults), validated
//! (pathology::validate). The error is one line naming the flag, its value and the allowed range.
Expected<pathology::PathologyParams> pathology_params_from_flags(const PathologyFlags& flags);

}  // namespace hysim::engine
