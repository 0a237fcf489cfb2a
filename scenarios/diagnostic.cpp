#include "scenarios/diagnostic.hpp"

namespace hysim::scenarios {

std::string Diagnostic::format() const {
  std::string out = file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + key_path + ": " + message;
  if (!allowed.empty()) out += " (allowed: " + allowed + ")";
  return out;
}

std::string format_all(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (std::size_t i = 0; i < diagnostics.size() && i < kMaxDiagnosticsPerFile; ++i)
    out += diagnostics[i].format() + "\n";
  if (diagnostics.size() > kMaxDiagnosticsPerFile) {
    const auto& first = diagnostics.front();
    out += first.file + ": " + std::to_string(diagnostics.size() - kMaxDiagnosticsPerFile) + " more errors not shown\n";
  }
  return out;
}

}  // namespace hysim::scenarios
