// mechgen generate: every model is loaded, derived and rendered in memory first, so that a
// broken model writes nothing; then each model's folder is replaced as a whole
// (output_directory.cpp), so that a kill or a full disk never leaves it half old, half new.
#include "emit/emitter.hpp"
#include "load/loader.hpp"
#include "plan/plan.hpp"
#include "cli.hpp"
#include "output_directory.hpp"

#include <filesystem>
#include <iostream>
#include <regex>

namespace mechgen::cli {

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
  // C and C++ identifiers; a double underscore is reserved in C++
  static const std::regex c_identifier(R"(^[A-Za-z][A-Za-z0-9]*(_[A-Za-z0-9]+)*$)");
  static const std::regex cpp_namespace(R"(^[A-Za-z][A-Za-z0-9_]*(::[A-Za-z][A-Za-z0-9_]*)*$)");
  if (!std::regex_match(options.c_prefix, c_identifier))
    throw UsageError("--c-prefix must be a C identifier without a trailing or double '_': '" + options.c_prefix + "'");
  if (!options.cpp_namespace.empty() &&
      (!std::regex_match(options.cpp_namespace, cpp_namespace) || options.cpp_namespace.find("__") != std::string::npos))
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
