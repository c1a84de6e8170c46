// mechgen generate: every model is loaded, derived and rendered in memory first, so that a
// broken model writes nothing; then each model's folder is replaced as a whole
// (output_directory.cpp), so that a kill or a full disk never leaves it half old, half new.
#include "emit/emitter.hpp"
#include "load/loader.hpp"
#include "plan/plan.hpp"
#include "cli.hpp"
#include "output_directory.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>

namespace mechgen::cli {

namespace {

bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// A C identifier that starts with a letter and whose '_' each join two alphanumeric runs
/// (no leading, trailing or double '_': the emitted names append "_<model>_<kernel>").
bool is_c_prefix(const std::string& text) {
  if (text.empty() || !is_letter(text.front()) || text.back() == '_') return false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '_' ? text[i - 1] == '_' : !(is_letter(c) || is_digit(c))) return false;
  }
  return true;
}

/// C++ names (a letter, then letters, digits and '_') joined by "::"; no "__", which C++
/// reserves.
bool is_cpp_namespace(const std::string& text) {
  if (text.find("__") != std::string::npos) return false;
  size_t begin = 0;
  while (true) {
    const size_t end = std::min(text.find("::", begin), text.size());
    if (end == begin || !is_letter(text[begin])) return false;
    for (size_t i = begin; i < end; ++i)
      if (!(is_letter(text[i]) || is_digit(text[i]) || text[i] == '_')) return false;
    if (end == text.size()) return true;
    begin = end + 2;
  }
}

}  // namespace

int generate(const std::vector<std::string>& args) {
  std::vector<std::string> models;
  std::string output = "generated";
  EmitOptions options;
  CompileOptions compile_options;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-o" || a == "--output") output = option_value(args, i);
    else if (a == "--bake") compile_options.bake_parameters = true;
    else if (a == "--c-prefix") options.c_prefix = option_value(args, i);
    else if (a == "--namespace") options.cpp_namespace = option_value(args, i);
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown option " + a);
    else models.push_back(a);
  }
  if (models.empty()) throw UsageError("generate needs at least one model file");
  if (!is_c_prefix(options.c_prefix))
    throw UsageError("--c-prefix must be a C identifier without a trailing or double '_': '" + options.c_prefix + "'");
  if (!options.cpp_namespace.empty() && !is_cpp_namespace(options.cpp_namespace))
    throw UsageError("--namespace must be C++ names joined by '::': '" + options.cpp_namespace + "'");
  // Load, derive and render every model before writing anything.
  std::vector<std::pair<std::string, std::vector<GeneratedFile>>> rendered;
  for (const std::string& path : models) {
    const Model model = load_model(path);
    const Derivation derivation = plan(derive(model));
    rendered.emplace_back(model.name, emit(compile(derivation, compile_options), options));
  }
  for (const auto& [name, files] : rendered) {
    const std::filesystem::path folder = std::filesystem::path(output) / name;
    const Replacement done = replace_directory(folder, files);
    if (done.up_to_date) {
      std::cout << "mechgen: " << folder.string() << " is up to date (" << files.size() << " files)\n";
      continue;
    }
    std::cout << "mechgen: wrote " << files.size() << " files to " << folder.string();
    if (done.unchanged > 0) std::cout << " (" << done.unchanged << " unchanged, kept)";
    std::cout << '\n';
  }
  return success;
}

}  // namespace mechgen::cli
