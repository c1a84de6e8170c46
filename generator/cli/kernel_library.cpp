// The compiled kernels of `mechgen eval` and `mechgen check`: each model's shared library
// (libmechgen_<model>.so, built by CMake from generated/<model>/mechgen_<model>.cpp), found on
// a search path and loaded with dlopen at run time. mechgen itself links no generated code, so
// that it builds whatever state generated/ is in.
#include "emit/emitter.hpp"
#include "cli.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <system_error>

namespace mechgen::cli {

namespace {

namespace fs = std::filesystem;

bool defaults_disabled() {
  const char* v = std::getenv("MECHGEN_NO_DEFAULT_KERNELS");
  return v && *v && std::strcmp(v, "0") != 0;
}

/// <executable's directory>/../kernels, or "" when the executable cannot be found.
std::string beside_executable() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (error || exe.empty()) return "";
  return (exe.parent_path().parent_path() / "kernels").lexically_normal().string();
}

/// Throws "LIBRARY: the table <symbol> is malformed: WHAT".
[[noreturn]] void malformed(const std::string& library, const std::string& symbol, const std::string& what) {
  throw std::runtime_error(library + ": the table " + symbol + " is malformed: " + what);
}

void check_names(const std::string& library, const std::string& symbol, const std::string& what, int n,
                 const char* const* names) {
  if (n < 0) malformed(library, symbol, what + " count " + std::to_string(n) + " < 0");
  if (n > 0 && !names) malformed(library, symbol, what + " names are a null pointer");
  for (int i = 0; i < n; ++i)
    if (!names[i]) malformed(library, symbol, what + " name " + std::to_string(i) + " is a null pointer");
}

/// Checks what eval and check read of a table before they read it.
void check_table(const std::string& library, const std::string& symbol, const mechgen_model_info* m) {
  if (!m->name) malformed(library, symbol, "the model name is a null pointer");
  if (!m->model_hash) malformed(library, symbol, "the model hash is a null pointer");
  check_names(library, symbol, "parameter", m->n_params, m->param_names);
  if (m->n_params > 0 && !m->param_defaults) malformed(library, symbol, "the parameter defaults are a null pointer");
  if (m->n_kernels < 0) malformed(library, symbol, "kernel count " + std::to_string(m->n_kernels) + " < 0");
  if (m->n_kernels > 0 && !m->kernels) malformed(library, symbol, "the kernels are a null pointer");
  for (int k = 0; k < m->n_kernels; ++k) {
    const mechgen_kernel_info& kernel = m->kernels[k];
    const std::string which = "kernel " + std::to_string(k);
    if (!kernel.name) malformed(library, symbol, which + ": the name is a null pointer");
    check_names(library, symbol, std::string(kernel.name) + ": input", kernel.n_in, kernel.input_names);
    check_names(library, symbol, std::string(kernel.name) + ": output", kernel.n_out, kernel.output_names);
    if (!kernel.run_d || !kernel.run_f) malformed(library, symbol, std::string(kernel.name) + ": an entry point is a null pointer");
  }
}

/// dlopen'ed libraries stay loaded for the process: their tables are used until exit.
std::map<std::string, void*>& handles() {
  static std::map<std::string, void*> opened;
  return opened;
}

}  // namespace

std::vector<std::string> kernel_search_path(const std::string& kernels_option) {
  std::vector<std::string> dirs;
  if (!kernels_option.empty()) dirs.push_back(kernels_option);
  if (const char* path = std::getenv("MECHGEN_KERNEL_PATH")) {
    std::string entry;
    for (const char* c = path;; ++c) {
      if (*c == ':' || *c == '\0') {
        if (!entry.empty()) dirs.push_back(entry);
        entry.clear();
        if (*c == '\0') break;
      } else {
        entry += *c;
      }
    }
  }
  if (!defaults_disabled()) {
#ifdef MECHGEN_DEFAULT_KERNEL_DIR
    dirs.push_back(MECHGEN_DEFAULT_KERNEL_DIR);
#endif
    const std::string beside = beside_executable();
    if (!beside.empty() && (dirs.empty() || dirs.back() != beside)) dirs.push_back(beside);
  }
  return dirs;
}

CompiledModel find_compiled_model(const Model& model, const std::string& kernels_option, const std::string& c_prefix) {
  const std::string file = "lib" + c_prefix + "_" + model.name + ".so";
  const std::string symbol = c_prefix + "_" + model.name + "_model";
  const std::vector<std::string> dirs = kernel_search_path(kernels_option);
  CompiledModel found;
  for (const std::string& dir : dirs) {
    std::error_code error;
    const fs::path candidate = fs::path(dir) / file;
    if (fs::is_regular_file(candidate, error)) {
      found.library = fs::absolute(candidate, error).lexically_normal().string();
      break;
    }
  }
  if (found.library.empty()) {
    std::string where;
    for (const std::string& dir : dirs) where += (where.empty() ? "" : ", ") + dir;
    found.why_not = "no compiled kernels found for " + model.name + " (no " + file + " in " +
                    (where.empty() ? "any directory: give --kernels DIR or set MECHGEN_KERNEL_PATH" : where) + ")";
    return found;
  }
  void*& handle = handles()[found.library];
  if (!handle) {
    dlerror();
    handle = dlopen(found.library.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      throw std::runtime_error(found.library + ": cannot load the compiled kernels: " + (why ? why : "dlopen failed"));
    }
  }
  dlerror();
  const auto* info = static_cast<const mechgen_model_info*>(dlsym(handle, symbol.c_str()));
  if (const char* why = dlerror())
    throw std::runtime_error(found.library + ": no table " + symbol + " (" + why + ")");
  if (!info) throw std::runtime_error(found.library + ": the table " + symbol + " is a null pointer");
  check_table(found.library, symbol, info);
  if (model.name != info->name)
    malformed(found.library, symbol, "it is for the model '" + std::string(info->name) + "', not '" + model.name + "'");
  if (content_hash(model.file_content) != info->model_hash) {
    found.why_not = found.library + " was built from another version of the file";
    return found;
  }
  if (info->n_params != static_cast<int>(model.parameters.size()))
    malformed(found.library, symbol, std::to_string(info->n_params) + " parameters, the model file has " +
                                         std::to_string(model.parameters.size()));
  for (int i = 0; i < info->n_params; ++i)
    if (model.parameters[i].name != info->param_names[i])
      malformed(found.library, symbol, "parameter " + std::to_string(i) + " is '" + info->param_names[i] +
                                           "', the model file's is '" + model.parameters[i].name + "'");
  found.info = info;
  found.symbol_prefix = c_prefix + "_" + model.name;
  return found;
}

const mechgen_kernel_info* compiled_kernel(const CompiledModel& compiled, const Kernel& kernel) {
  if (!compiled.info) return nullptr;
  for (int k = 0; k < compiled.info->n_kernels; ++k) {
    const mechgen_kernel_info& c = compiled.info->kernels[k];
    if (kernel.name != c.name) continue;
    auto same = [&](const char* what, const std::vector<Variable>& want, int n, const char* const* names) {
      bool equal = n == static_cast<int>(want.size());
      for (int i = 0; equal && i < n; ++i) equal = want[i].name == names[i];
      if (equal) return;
      std::string derived, library;
      for (const Variable& v : want) derived += " " + v.name;
      for (int i = 0; i < n; ++i) library += std::string(" ") + names[i];
      throw std::runtime_error(compiled.library + ": kernel " + kernel.name + " has the " + what + library +
                               ", the model file's has" + derived);
    };
    same("inputs", kernel.inputs, c.n_in, c.input_names);
    same("outputs", kernel.outputs, c.n_out, c.output_names);
    return &c;
  }
  return nullptr;
}

WarmKernel compiled_warm_kernel(const CompiledModel& compiled, const std::string& kernel) {
  if (!compiled.info) return nullptr;
  void* handle = handles()[compiled.library];
  if (!handle) return nullptr;
  dlerror();
  void* entry = dlsym(handle, (compiled.symbol_prefix + "_" + kernel + "_warm_d").c_str());
  if (dlerror()) return nullptr;
  // POSIX: the object pointer dlsym returns holds the function's address; copied, not cast
  WarmKernel warm = nullptr;
  static_assert(sizeof warm == sizeof entry, "function and object pointers of one size (POSIX)");
  std::memcpy(&warm, &entry, sizeof warm);
  return warm;
}

}  // namespace mechgen::cli
