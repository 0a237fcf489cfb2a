// The physician's editor's document (`hysim edit`, docs/editor.md): one concrete case, every value
// fixed (no ranges), its fields named by the case file's own dotted keys (`organ.ap_depth_mm`,
// `pathology.1.diameter_mm`, 1-based pathologies), set from text exactly as the window's controls
// set them, written back as a commented case file (the template's comments) that `hysim validate`
// accepts and that rebuilds the same scene, and built through the session's own scene path.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "pathology/scene.hpp"
#include "scenarios/case.hpp"
#include "scenarios/diagnostic.hpp"
#include "scenarios/placement.hpp"
#include "scenarios/resolve.hpp"

namespace hysim::engine {

//! A case with every value concrete: what the editor shows and saves.
struct EditCase {
  std::string source;  //!< the case file it was loaded from (empty: the built-in default)
  std::string title = "Edited case";
  std::string briefing = "A case edited with hysim edit.\n";
  scenarios::TaskKind task = scenarios::TaskKind::find_and_identify;
  double time_limit_s = 600.0;  //!< [s]
  scenarios::Energy energy = scenarios::Energy::cold;
  scenarios::OnPerforation on_perforation = scenarios::OnPerforation::end;  //!< [task] on_perforation
  scenarios::FluidSpec fluid;
  std::uint64_t seed = 1;        //!< the case's fixed seed: the shapes' perturbation and the placement on the wall
  scenarios::OrganValues organ;  //!< every organ parameter by table name [mm, deg]
  std::vector<scenarios::PathologyParameters> pathologies;  //!< each with its region
};

//! The case `hysim edit` starts from without --case: the default organ and one fixed-size FIGO 1
//! myoma on the anterior wall (12 mm, 40 % intramural), seed 1.
EditCase default_edit_case();

//! The editor's document for a resolved case (its draw, the case's task, energy and fluid).
EditCase edit_case_from(const scenarios::CaseSpec& spec, const scenarios::Session& session);

//! The case file text: every value fixed (numbers in their shortest exact form), each key under
//! its comment from scenarios/cases/TEMPLATE.toml.
std::string case_text(const EditCase& c);

//! How a field is edited.
enum class FieldKind : std::uint8_t {
  real,    //!< a number in [lo, hi]
  choice,  //!< one of `choices`
  pair,    //!< two numbers "A,B", each in [lo, hi] (a polyp's widths_mm)
  text,    //!< a string (title, briefing)
  seed,    //!< an unsigned 64-bit integer, decimal or 0x hex
};

//! One field the editor can set now (a myoma has no length_mm, a sessile polyp no stalk).
struct EditField {
  std::string key;  //!< e.g. "pathology.1.diameter_mm"
  FieldKind kind = FieldKind::real;
  std::vector<std::string> choices;  //!< choice fields
  double lo = 0.0, hi = 0.0;         //!< real and pair fields: the case format's limits
  bool hi_open = false;              //!< hi itself excluded
  std::string unit;                  //!< "mm", "deg", "s", "mmHg", "mL" or empty
};

//! Every field of the case as it stands, in the case file's order.
std::vector<EditField> edit_fields(const EditCase& c);

//! The field's current value as text (what `set_field` takes back); nullopt for an unknown key.
std::optional<std::string> field_value(const EditCase& c, std::string_view key);

//! Sets one field from text as the control would, adjusting what depends on it (a FIGO type moves
//! the intramural fraction into its band and adds or drops the stalk; a type or base change fills
//! the new shape's sizes with defaults; a new medium takes its guideline's deficit limits; an
//! energy the medium cannot carry switches the medium). `pathology.N+1.type` adds a pathology,
//! `pathology.N.type=none` removes one. An unknown key (with the nearest key), a value that is not
//! a number or not one of the choices is a bad_input error naming the key; a number outside its
//! range is left for validation (build_edit), which names it as `hysim validate` does.
Status set_field(EditCase& c, std::string_view key, std::string_view value);

//! The editor key of a validation diagnostic's key path ("pathology[0].widths_mm[1]" ->
//! "pathology.1.widths_mm").
std::string edit_key_of(std::string_view key_path);

//! One build of the document: validated as a case file, resolved, and the scene built exactly as a
//! session builds it (session_scene_request, pathology::build_scene).
struct EditBuild {
  std::string text;                                //!< the case file text that was built
  std::vector<scenarios::Diagnostic> diagnostics;  //!< why the text is not a valid case
  std::optional<Error> error;                      //!< why it cannot be built (one line), else empty
  std::string error_key;                           //!< the editor key the error belongs to (may be empty)
  std::optional<scenarios::Session> session;       //!< the resolved case
  std::optional<pathology::Scene> scene;           //!< the fused scene
  double designer_ms = 0.0, fusion_ms = 0.0;       //!< [ms] the pipeline's design and fusion stages
  double total_ms = 0.0;                           //!< [ms] validation to fused mesh
  bool ok() const { return scene.has_value(); }
};

//! Builds the document; `file` names the case text in diagnostics (the --save target, say).
EditBuild build_edit(const EditCase& c, std::string_view file);

}  // namespace hysim::engine
