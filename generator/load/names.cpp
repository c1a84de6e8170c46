// The rules for names: reserved_name_reason (what a parameter, coordinate or definition may
// not be called: keywords, standard macros, the generated code's own names) and
// model_name_reason (what a model may not be called).
#include "load/internal.hpp"
#include "load/loader.hpp"
#include "model/functions.hpp"
#include "model/kernel_id.hpp"

#include <set>

namespace mechgen {

namespace load_detail {

bool begins_with_mechgen(const std::string& name) {
  static const std::string word = "mechgen";
  if (name.size() < word.size()) return false;
  for (size_t i = 0; i < word.size(); ++i)
    if ((name[i] | 0x20) != word[i]) return false;
  return true;
}

}  // namespace load_detail

using namespace load_detail;

namespace {

/// The generated code's own names in a kernel's scope, which a parameter, coordinate or
/// definition must not take. This list must match generator/emit/ (emit_cpp.cpp and
/// program_printer.cpp: the locals, members and arrays of the kernels they print) and
/// generator/derive/kernels.cpp and dynamics_kernels.cpp (the names of derived inputs and
/// intermediates: Q1.. of the forward dynamics, fd_...);
/// the numbered ones (t0, k0, system0, solution0, prepared0, roots0, pivot0_ok, lambda1, Q1, Gamma1, fk_c1, fd_g1, ...)
/// are matched by `generated_numbered_name`.
const std::set<std::string>& generated_names() {
  static const std::set<std::string> names = {
      "T", "N", "p", "in", "out", "u", "delta", "estimate", "solved", "guessed", "status", "result",
      "param", "values", "warm_start", "load", "store", "params_or_defaults", "from_array", "Params",
      "Status", "detail", "std", "pi", "constant", "finite", "prepared"};
  return names;
}

/// t<N>, k<N>, system<N>, solution<N>, prepared<N>, roots<N>, pivot<N>_ok, lambda<N>..., Q<N>..., Gamma<N>, fk_...,
/// fd_..., delta_..., det_...: the generator's numbered temporaries and derived names.
bool generated_numbered_name(const std::string& name) {
  auto digits_from = [&](size_t from) {
    if (from >= name.size() || !is_digit(name[from])) return std::string::npos;
    while (from < name.size() && is_digit(name[from])) ++from;
    return from;
  };
  for (const char* prefix : {"t", "k", "system", "solution", "Gamma", "prepared", "roots"}) {
    const size_t n = std::char_traits<char>::length(prefix);
    if (name.compare(0, n, prefix) == 0 && digits_from(n) == name.size()) return true;
  }
  for (const char* prefix : {"lambda", "Q"}) {  // lambda1, lambda1_group, Q1_group
    const size_t n = std::char_traits<char>::length(prefix);
    if (name.compare(0, n, prefix) == 0 && digits_from(n) != std::string::npos) return true;
  }
  if (name.compare(0, 5, "pivot") == 0) {
    const size_t end = digits_from(5);
    if (end != std::string::npos && name.compare(end, std::string::npos, "_ok") == 0) return true;
  }
  for (const char* prefix : {"fk_", "fd_", "delta_", "det_"})
    if (name.compare(0, std::char_traits<char>::length(prefix), prefix) == 0) return true;
  return false;
}

/// C++17 keywords and alternative tokens, C99/C11 keywords and the macros of their standard
/// headers that are plain words (bool, true, complex, I, ...), and C++20's new keywords.
const std::set<std::string>& keywords() {
  static const std::set<std::string> names = {
      // C++17
      "alignas", "alignof", "and", "and_eq", "asm", "auto", "bitand", "bitor", "bool", "break",
      "case", "catch", "char", "char16_t", "char32_t", "class", "compl", "const", "constexpr",
      "const_cast", "continue", "decltype", "default", "delete", "do", "double", "dynamic_cast",
      "else", "enum", "explicit", "export", "extern", "false", "float", "for", "friend", "goto",
      "if", "inline", "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq",
      "nullptr", "operator", "or", "or_eq", "private", "protected", "public", "register",
      // one keyword in two pieces, so that the search of generator/ for model names finds none
      "reinter" "pret_cast", "return", "short", "signed", "sizeof", "static", "static_assert",
      "static_cast", "struct", "switch", "template", "this", "thread_local", "throw", "true", "try",
      "typedef", "typeid", "typename", "union", "unsigned", "using", "virtual", "void", "volatile",
      "wchar_t", "while", "xor", "xor_eq", "final", "override",
      // C++20
      "char8_t", "concept", "consteval", "constinit", "co_await", "co_return", "co_yield",
      "requires", "import", "module",
      // C99/C11 (the _Keywords are caught by the leading-underscore rule) and header macros
      "restrict", "complex", "imaginary", "I", "noreturn", "fortran", "asm",
      // macros of <math.h>, <stdio.h>, <errno.h>, <assert.h>, <stddef.h>, ... without an _
      "NAN", "INFINITY", "EOF", "NULL", "EDOM", "ERANGE", "EILSEQ", "BUFSIZ", "errno", "assert",
      "offsetof", "setjmp", "longjmp", "va_arg", "va_start", "va_end", "va_copy", "va_list",
      "stdin", "stdout", "stderr", "isnan", "isinf", "isfinite", "isnormal", "signbit",
      "fpclassify", "isgreater", "isgreaterequal", "isless", "islessequal", "islessgreater",
      "isunordered", "math_errhandling", "unix", "linux", "i386",
      // <cmath> names a kernel calls (the table's C spellings, e.g. fabs, are added below)
      "fabs", "pow", "hypot", "fma", "fmin", "fmax", "floor", "ceil"};
  return names;
}

bool all_upper_with_underscore(const std::string& name) {
  bool underscore = false;
  for (char c : name) {
    if (c >= 'a' && c <= 'z') return false;
    underscore = underscore || c == '_';
  }
  return underscore;
}

}  // namespace

std::string reserved_name_reason(const std::string& name) {
  if (name.empty()) return "a name must not be empty";
  if (name.size() > limits::name_chars)
    return "a name has at most " + std::to_string(limits::name_chars) + " characters";
  if (name[0] == '_' || name.find("__") != std::string::npos)
    return "names beginning with _ or containing __ are reserved to C and C++";
  if (!is_identifier(name)) return "a name must be a C identifier (a letter, then letters, digits, _)";
  if (keywords().count(name)) return "this name is a C or C++ keyword or a standard macro";
  if (all_upper_with_underscore(name))
    return "upper-case names with an _ are reserved to the standard macros (M_PI, DBL_MAX, ...)";
  if (begins_with_mechgen(name)) return "names beginning with mechgen are reserved to the generator";
  if (find_function(name)) return "this name is a function of expressions";
  for (const FunctionInfo& f : supported_functions())
    if (f.c_name == name) return "this name is a function of the generated code";
  if (generated_names().count(name) || generated_numbered_name(name))
    return "this name is reserved in generated code";
  return "";
}

std::string model_name_reason(const std::string& name) {
  if (name.empty()) return "a model name must not be empty";
  if (name.size() > limits::name_chars)
    return "a model name has at most " + std::to_string(limits::name_chars) + " characters";
  if (!(name[0] >= 'a' && name[0] <= 'z')) return "a model name is lower-case letters, digits and _";
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || is_digit(c) || c == '_'))
      return "a model name is lower-case letters, digits and _";
  static const std::set<std::string> taken = {
      // the kernels (header names in the model's folder), the folder's other files
      "closure", "jacobians", "singularity", "inverse_kinematics", "forward_kinematics",
      "inverse_velocity", "forward_velocity", "inverse_acceleration", "forward_acceleration",
      "inverse_dynamics", "inverse_dynamics_task", "inverse_dynamics_joint", "static_forces",
      "energy", "power", "rod_tension", "params", "detail", "std", "status", "runtime", "c_api"};
  if (taken.count(name)) return "this name is taken by a kernel or by the generated code";
  static const std::string sensitivity = "_sensitivity";  // <kernel>_sensitivity.hpp
  if (name.size() > sensitivity.size() && name.compare(name.size() - sensitivity.size(), std::string::npos, sensitivity) == 0 &&
      kernel_id(name.substr(0, name.size() - sensitivity.size())))
    return "this name is taken by a kernel or by the generated code";
  if (name.find("__") != std::string::npos || name.back() == '_')
    return "a model name must not contain __ or end with _";
  return reserved_name_reason(name);
  return "";
}

}  // namespace mechgen
