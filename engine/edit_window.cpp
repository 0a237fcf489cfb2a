#include "engine/edit_window.hpp"

#include <imgui.h>

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "base/output_files.hpp"
#include "engine/cli.hpp"
#include "engine/edit_view.hpp"
#include "engine/scene_files.hpp"
#include "render/renderer.hpp"

namespace hysim::engine {
namespace {

//! Width of the controls' band [px].
constexpr int kPanelWidth = 440;

// Builds documents on a worker thread: the latest request wins (a slider dragged over ten values
// while one build runs builds the last of them next), results are taken by the UI thread.
class Builder {
 public:
  explicit Builder(std::string label) : label_(std::move(label)), thread_([this] { run(); }) {}
  ~Builder() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  Builder(const Builder&) = delete;
  Builder& operator=(const Builder&) = delete;

  void request(const EditCase& c, std::uint64_t generation) {
    {
      std::lock_guard lock(mutex_);
      pending_ = c;
      pending_generation_ = generation;
    }
    wake_.notify_one();
  }
  //! A finished build and the generation it was asked as, if one is ready.
  std::optional<std::pair<std::uint64_t, EditBuild>> take() {
    std::lock_guard lock(mutex_);
    if (!done_) return std::nullopt;
    auto out = std::move(done_);
    done_.reset();
    return out;
  }
  bool busy() const {
    std::lock_guard lock(mutex_);
    return busy_ || pending_.has_value();
  }

 private:
  void run() {
    for (;;) {
      EditCase c;
      std::uint64_t generation = 0;
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [this] { return stop_ || pending_.has_value(); });
        if (stop_) return;
        c = std::move(*pending_);
        pending_.reset();
        generation = pending_generation_;
        busy_ = true;
      }
      EditBuild b = build_edit(c, label_);
      std::lock_guard lock(mutex_);
      done_ = std::pair{generation, std::move(b)};
      busy_ = false;
    }
  }

  std::string label_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<EditCase> pending_;
  std::uint64_t pending_generation_ = 0;
  std::optional<std::pair<std::uint64_t, EditBuild>> done_;
  bool busy_ = false, stop_ = false;
  std::thread thread_;  // last: started once everything it uses exists
};

// The header a field is under: "case", "task", "fluid", "organ" or "pathology.N".
std::string section_of(const std::string& key) {
  const auto dot = key.find('.');
  if (dot == std::string::npos) return "case";
  if (key.rfind("pathology.", 0) == 0) return key.substr(0, key.find('.', dot + 1));
  return key.substr(0, dot);
}

// The window's state between frames.
struct EditorUi {
  EditCase document;
  std::uint64_t generation = 1;
  std::optional<EditBuild> shown;  // the last good build, on screen
  std::string error, error_key;    // why the current document cannot be built
  std::string status;              // the last save or export
  char save_path[512] = {};
  char export_path[512] = {};
  std::map<std::string, std::array<char, 8192>> texts;  // text fields' buffers, by key
  std::string editing;                                  // the text field being typed into
};

void copy_text(char* out, std::size_t size, const std::string& text) { std::snprintf(out, size, "%s", text.c_str()); }

// One field's control; returns the new value text when the user changed it.
std::optional<std::string> control(EditorUi& ui, const EditField& f) {
  const std::string section = section_of(f.key);
  const std::string label = (f.key.rfind(section + ".", 0) == 0 ? f.key.substr(section.size() + 1) : f.key) +
                            (f.unit.empty() ? "" : " [" + f.unit + "]");
  const std::string value = field_value(ui.document, f.key).value_or("");
  ImGui::PushID(f.key.c_str());
  std::optional<std::string> out;
  switch (f.kind) {
    case FieldKind::real: {
      double v = std::strtod(value.c_str(), nullptr);
      const double lo = f.lo, hi = f.hi_open ? f.hi - 1e-3 : f.hi;
      if (ImGui::SliderScalar(label.c_str(), ImGuiDataType_Double, &v, &lo, &hi, "%.4g")) {
        char text[64];
        std::snprintf(text, sizeof text, "%.6g", v);
        out = text;
      }
      break;
    }
    case FieldKind::pair: {
      double v[2] = {0.0, 0.0};
      std::sscanf(value.c_str(), "%lf,%lf", &v[0], &v[1]);
      if (ImGui::SliderScalarN(label.c_str(), ImGuiDataType_Double, v, 2, &f.lo, &f.hi, "%.4g")) {
        char text[96];
        std::snprintf(text, sizeof text, "%.6g,%.6g", v[0], v[1]);
        out = text;
      }
      break;
    }
    case FieldKind::choice: {
      if (ImGui::BeginCombo(label.c_str(), value.c_str())) {
        for (const auto& choice : f.choices)
          if (ImGui::Selectable(choice.c_str(), choice == value) && choice != value) out = choice;
        ImGui::EndCombo();
      }
      break;
    }
    case FieldKind::seed: {
      std::uint64_t seed = std::strtoull(value.c_str(), nullptr, 10);
      if (ImGui::InputScalar(label.c_str(), ImGuiDataType_U64, &seed, nullptr, nullptr, "%llu",
                             ImGuiInputTextFlags_EnterReturnsTrue))
        out = std::to_string(seed);
      break;
    }
    case FieldKind::text: {
      // The buffer follows the document except while it is being typed into; applied when left.
      auto& buffer = ui.texts[f.key];
      if (ui.editing != f.key) copy_text(buffer.data(), buffer.size(), value);
      if (f.key == "briefing")
        ImGui::InputTextMultiline(label.c_str(), buffer.data(), buffer.size(), ImVec2(0, 60));
      else
        ImGui::InputText(label.c_str(), buffer.data(), buffer.size());
      if (ImGui::IsItemActive())
        ui.editing = f.key;
      else if (ui.editing == f.key)
        ui.editing.clear();
      if (ImGui::IsItemDeactivatedAfterEdit()) out = std::string(buffer.data());
      break;
    }
  }
  if (f.key == ui.error_key && !ui.error.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "%s", ui.error.c_str());
    ImGui::PopTextWrapPos();
  }
  ImGui::PopID();
  return out;
}

void save_case(EditorUi& ui) {
  if (!ui.shown) return;
  const std::string path = ui.save_path;
  if (const auto problem = base::output_problem(path)) {
    ui.status = "Save: '" + path + "' " + *problem;
  } else if (const auto error = base::write_file_atomically(path, ui.shown->text)) {
    ui.status = "Save: " + *error;
  } else {
    ui.status = "saved " + path;
  }
}

void export_mesh(EditorUi& ui) {
  if (!ui.shown) return;
  const std::string path = ui.export_path;
  if (const auto problem = scene_output_problem("Export", path)) {
    ui.status = *problem;
    return;
  }
  base::OutputSet outputs;
  if (const auto error = stage_scene_files(outputs, path, *ui.shown->scene)) {
    ui.status = "Export: " + *error;
    return;
  }
  if (const auto error = outputs.commit()) {
    ui.status = "Export: " + *error;
    return;
  }
  ui.status = "exported " + path;
}

}  // namespace

int run_edit_window(EditCase document, const EditWindowOptions& options) {
  render::RendererOptions ro;
  ro.width = options.width;
  ro.height = options.height;
  ro.window = true;
  ro.ui_width = kPanelWidth;
  ro.title = "hysim edit: " + options.label;
  auto created = render::Renderer::create(ro);
  if (!created) {
    std::cerr << "hysim edit: " << created.error().message << "\n";
    return exit_code(created.error().kind);
  }
  render::Renderer& r = *created.value();
  EditorUi ui;
  ui.document = std::move(document);
  copy_text(ui.save_path, sizeof ui.save_path, options.save);
  copy_text(ui.export_path, sizeof ui.export_path, options.exported);
  Builder builder(options.label);
  builder.request(ui.document, ui.generation);
  render::EndoscopeCamera camera;
  std::uint64_t frames = 0;

  r.set_ui([&] {
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(static_cast<float>(kPanelWidth), ImGui::GetIO().DisplaySize.y));
    ImGui::Begin("hysim edit", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    if (builder.busy())
      ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "building... (the view shows the last good scene)");
    else if (ui.shown)
      ImGui::Text("designer %.1f ms, fusion %.1f ms, all %.0f ms", ui.shown->designer_ms, ui.shown->fusion_ms,
                  ui.shown->total_ms);
    const auto fields = edit_fields(ui.document);
    bool beside = false;
    for (const auto& f : fields) beside = beside || f.key == ui.error_key;
    if (!ui.error.empty() && !beside) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "%s", ui.error.c_str());
      ImGui::PopTextWrapPos();
    }
    bool outside = r.view_mode() == render::ViewMode::outside;
    if (ImGui::Checkbox("outside view (O)", &outside))
      r.set_view_mode(outside ? render::ViewMode::outside : render::ViewMode::endoscope);
    ImGui::InputText("##save", ui.save_path, sizeof ui.save_path);
    ImGui::SameLine();
    if (ImGui::Button("Save case")) save_case(ui);
    ImGui::InputText("##export", ui.export_path, sizeof ui.export_path);
    ImGui::SameLine();
    if (ImGui::Button("Export mesh")) export_mesh(ui);
    if (!ui.status.empty()) ImGui::TextWrapped("%s", ui.status.c_str());
    ImGui::Separator();
    ImGui::PushItemWidth(200.0f);
    std::string section;
    bool open = true;
    std::optional<std::pair<std::string, std::string>> change;
    for (const EditField& f : fields) {
      // One collapsing header per section; the pathologies open, the rest folded (the error's open).
      if (const std::string s = section_of(f.key); s != section) {
        section = s;
        const bool pathology = section.rfind("pathology.", 0) == 0;
        const bool has_error = !ui.error_key.empty() && section_of(ui.error_key) == section;
        if (has_error) ImGui::SetNextItemOpen(true);
        open = ImGui::CollapsingHeader(section.c_str(), pathology ? ImGuiTreeNodeFlags_DefaultOpen : 0);
      }
      if (!open) continue;
      if (auto v = control(ui, f); v && !change) change = std::pair{f.key, *v};
    }
    ImGui::PopItemWidth();
    ImGui::Spacing();
    const std::string next = "pathology." + std::to_string(ui.document.pathologies.size() + 1) + ".type";
    if (ImGui::Button("Add myoma")) change = std::pair{next, std::string("myoma")};
    ImGui::SameLine();
    if (ImGui::Button("Add polyp")) change = std::pair{next, std::string("polyp")};
    ImGui::End();
    // A change: applied as --set applies it, then rebuilt off this thread.
    if (change) {
      if (const Status s = set_field(ui.document, change->first, change->second); !s) {
        ui.error = s.error().message;
        ui.error_key = change->first;
      } else {
        builder.request(ui.document, ++ui.generation);
      }
    }
  });

  while (r.window_open()) {
    if (auto result = builder.take()) {
      auto& [generation, b] = *result;
      const bool ok = b.ok();
      const std::string error = ok ? std::string() : b.error->message, key = ok ? std::string() : b.error_key;
      if (ok) {
        const RenderScene view = edit_render_scene(*b.scene);
        if (auto s = r.upload(view.view()); !s) {
          std::cerr << "hysim edit: " << s.error().message << "\n";
          return kFailure;
        }
        camera = edit_start_camera(*b.scene, *b.session);
        std::printf("hysim edit: regenerated in %.1f ms (designer %.1f ms, fusion %.1f ms)\n", b.total_ms,
                    b.designer_ms, b.fusion_ms);
        std::fflush(stdout);
        ui.shown = std::move(b);
      }
      // The reason stays beside its control until the document it belongs to changes.
      if (generation == ui.generation) {
        ui.error = error;
        ui.error_key = key;
      }
    }
    if (ui.shown) {
      if (auto s = r.draw(camera, render::Instrument{}, render::Hud{}); !s) {
        std::cerr << "hysim edit: " << s.error().message << "\n";
        return kFailure;
      }
    }
    r.present();
    ++frames;
    std::this_thread::sleep_for(std::chrono::milliseconds(15));
  }
  std::printf("hysim edit: window closed after %llu frames\n", static_cast<unsigned long long>(frames));
  if (!options.screenshot.empty() && ui.shown) {
    base::OutputSet png;
    if (const auto error = render_edit_png(*ui.shown->scene, *ui.shown->session, png.stage(options.screenshot).string(),
                                           options.width, options.height)) {
      std::cerr << "hysim edit: --screenshot " << options.screenshot << ": " << *error << "\n";
      return kFailure;
    }
    if (const auto error = png.commit()) {
      std::cerr << "hysim edit: " << *error << "\n";
      return kFailure;
    }
    std::printf("hysim edit: wrote %s\n", options.screenshot.c_str());
  }
  return kOk;
}

}  // namespace hysim::engine
