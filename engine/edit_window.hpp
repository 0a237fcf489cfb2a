// The editor's window (`hysim edit` with a display): Dear ImGui controls for every field of the case
// beside the endoscope view (O: the outside view), the scene rebuilt on a worker thread after
// every change while the window keeps drawing the last good one; Save and Export buttons.
#pragma once

#include <string>

#include "engine/edit_case.hpp"

namespace hysim::engine {

struct EditWindowOptions {
  std::string save = "edited.toml";     //!< the Save button's file
  std::string exported = "edited.ply";  //!< the Export button's mesh file (labels beside it)
  std::string label = "edited case";    //!< the case text's name in diagnostics
  std::string screenshot;               //!< written at close: the endoscope view of the last good scene (empty: none)
  int width = 800, height = 600;        //!< [px] the view beside the controls
};

//! Runs the window until Esc or close; the exit code (1 when no window can be had).
int run_edit_window(EditCase document, const EditWindowOptions& options);

}  // namespace hysim::engine
