// The C++ target: params.hpp, one header-only template per kernel, and <model>.hpp.
#include "emit/emit_common.hpp"
#include "emit/literals.hpp"
#include "emit/prepared_form.hpp"
#include "emit/program_printer.hpp"
#include "emit/source_text.hpp"

namespace mechgen {

namespace {

/// How a kernel's functions read what the parameters decide: from `p` (Params), or from
/// `prepared`, prepare_<kernel>'s values, with each program split at the parameters.
struct Form {
  const Program* guess = nullptr;
  const Program* step = nullptr;
  const Program* body = nullptr;
  const Program* mode_determinant = nullptr;  ///< the cold start's (null when none)
  bool prepared = false;
};

class CppEmitter {
 public:
  explicit CppEmitter(const EmitContext& context) : c_(context) {}

  std::vector<GeneratedFile> files() const {
    std::vector<GeneratedFile> result;
    result.push_back({"params.hpp", params_header()});
    for (const CompiledModelKernel& k : c_.compiled.kernels) result.push_back({k.kernel.name + ".hpp", kernel_header(k)});
    result.push_back({c_.model.name + ".hpp", umbrella_header()});
    return result;
  }

 private:
  bool has_parameters() const { return !c_.compiled.baked; }
  std::string signature_parameters() const { return has_parameters() ? "const Params<T>& p, " : ""; }

  std::string params_header() const;
  std::string kernel_header(const CompiledModelKernel& compiled) const;
  void print_operation_counts(Printer& out, const CompiledModelKernel& compiled) const;
  void print_straight_line(Printer& out, const Form& form, const Printer::Vars& vars) const;
  void print_newton_detail(Printer& out, const CompiledModelKernel& compiled, const Form& form,
                           const Printer::Vars& v) const;
  void print_newton(Printer& out, const CompiledModelKernel& compiled, const Form& form, const Printer::Vars& vars) const;
  void print_cold_start(Printer& out, const Kernel& kernel, const Form& form, const Printer::Vars& v) const;
  void print_prepared(Printer& out, const CompiledModelKernel& compiled, const Printer::Vars& vars) const;
  /// The singularity kernel (its first output det Γ_dep), which the Newton kernels' cold start
  /// checks the assembly mode with; null when the model has none.
  const CompiledModelKernel* assembly_kernel() const {
    for (const CompiledModelKernel& k : c_.compiled.kernels)
      if (k.kernel.id == KernelId::singularity) return &k;
    return nullptr;
  }
  std::string umbrella_header() const;
  void print_body(Printer& out, const Form& form, const Program& program, std::vector<std::string> arrays,
                  const std::string& target) const;

  const EmitContext c_;
};

std::string CppEmitter::params_header() const {
  const Model& model = c_.model;
  Printer out;
  c_.file_header(out, model.name + ": parameters (" + model.description + ")");
  out.print("#pragma once\n\n#include <mechgen/linear_solve.hpp>\n#include <mechgen/scalar.hpp>\n"
            "#include <mechgen/status.hpp>\n\n#include <array>\n#include <cmath>\n\nnamespace $ns$ {\n\n",
            {{"ns", c_.cpp_namespace}});
  out.print("using ::mechgen::Status;\n\n");
  out.print("/// Number of parameters; Params<T>::from_array reads them in this (declaration) order.\n"
            "inline constexpr int parameter_count = $n$;\n"
            "inline constexpr const char* parameter_names[] = {$names$};\n\n",
            {{"n", std::to_string(model.parameters.size())}, {"names", quoted_names(parameter_names(model))}});
  out.print("/// The mechanism's geometry and inertia, defaults from $file$. Changing a value\n"
            "/// needs no regeneration$baked$.\n"
            "template <typename T>\nstruct Params {\n",
            {{"file", comment_text(c_.file_name())},
             {"baked", has_parameters() ? "" : " (but these kernels were baked with the defaults and ignore it)"}});
  {
    Printer::Scope scope(out);
    for (const Parameter& p : model.parameters) {
      out.print("T $name$ = $value$;  ///< $doc$$unit$\n",
                {{"name", p.name},
                 {"value", spell_constant(make_literal(p.value))},
                 {"doc", comment_text(p.doc.empty() ? p.name : p.doc)},
                 {"unit", p.unit.empty() ? "" : " [" + comment_text(p.unit) + "]"}});
    }
    out.print("\n/// Reads parameter_count values in declaration order.\n"
              "static Params from_array(const T* values) noexcept {\n"
              "  Params p;\n");
    for (size_t i = 0; i < model.parameters.size(); ++i)
      out.print("  p.$name$ = values[$i$];\n", {{"name", model.parameters[i].name}, {"i", std::to_string(i)}});
    out.print("  return p;\n}\n"
              "\n/// The same values in the scalar type U, each U(value): for a batch kernel, every\n"
              "/// parameter in every lane of a SIMD scalar type (<mechgen/simd.hpp>).\n"
              "template <typename U>\n"
              "Params<U> as() const noexcept {\n"
              "  Params<U> q;\n");
    for (const auto& parameter : model.parameters)
      out.print("  q.$name$ = U($name$);\n", {{"name", parameter.name}});
    out.print("  return q;\n}\n");
  }
  out.print("};\n\n}  // namespace $ns$\n", {{"ns", c_.cpp_namespace}});
  return out.text();
}

/// The header's operation counts: per call, or per Newton iteration and what runs once.
void CppEmitter::print_operation_counts(Printer& out, const CompiledModelKernel& compiled) const {
  const Kernel& k = compiled.kernel;
  const CompiledKernel& programs = compiled.programs;
  const bool iterates = programs.newton && !programs.closed_form;
  const std::string equation = k.equation + (k.cite.empty() ? "" : " (" + k.cite + ")");
  out.print("//\n// Implements: $eq$$how$.\n// Operations$per$: $ops$ (status checks not counted).\n",
            {{"eq", comment_text(equation)},
             {"how", programs.closed_form ? ", the direct kinematics in closed form (the model's closed_form)" : ""},
             {"per", iterates ? " per Newton iteration" : ""},
             {"ops", count_text(iterates ? programs.step.count_depending_on("u") : programs.count())}});
  if (iterates) {
    OpCount once = programs.step.count();
    once -= programs.step.count_depending_on("u");
    if (once.total() > 0) out.print("// Before the iterations, once: $ops$.\n", {{"ops", count_text(once)}});
  }
  const OpCount invariant = iterates ? programs.step.parameter_only_count() : programs.parameter_only_count();
  if (invariant.total() > 0)
    out.print("// Of these, $ops$ on parameters only (what --bake folds into constants).\n",
              {{"ops", count_text(invariant)}});
  if (iterates && programs.body.count().total() > 0)
    out.print("// Then, once: $ops$.\n", {{"ops", count_text(programs.body.count())}});
  // the conditioning checks' scales (Program::conditions), the only status checks that compute
  OpCount checks = programs.body.condition_count();
  if (programs.closed_form) checks += programs.guess.condition_count();
  else if (programs.newton) checks += programs.step.condition_count();
  if (checks.total() > 0)
    out.print("// Status: singular where a Jacobian it divides by has Hadamard's ratio |det| / ∏ ‖row‖ (or a\n"
              "// diagonal pivot over its closure row) at most √ε: 1.5e-8 in double, 3.5e-4 in float\n"
              "// (docs/architecture.md, \"How a kernel decides its status\"); that check adds $ops$$per$.\n",
              {{"ops", count_text(checks)}, {"per", iterates ? " (per Newton iteration and once, together)" : ""}});
}

std::string CppEmitter::kernel_header(const CompiledModelKernel& compiled) const {
  const Kernel& k = compiled.kernel;
  Printer out;
  c_.file_header(out, c_.model.name + ": " + k.name + " — " + k.summary);
  print_operation_counts(out, compiled);
  out.print("#pragma once\n\n#include \"params.hpp\"\n");
  if (compiled.programs.newton && !compiled.programs.closed_form) {
    out.print("\n#include <mechgen/newton.hpp>\n");
    if (assembly_kernel()) out.print("#include \"$s$.hpp\"\n", {{"s", assembly_kernel()->kernel.name}});
  }
  out.print("\nnamespace $ns$ {\n\n", {{"ns", c_.cpp_namespace}});
  const std::string n_in = std::to_string(k.inputs.size()), n_out = std::to_string(k.outputs.size());
  out.print("inline constexpr int $k$_input_count = $ni$;\n"
            "inline constexpr int $k$_output_count = $no$;\n"
            "inline constexpr const char* $k$_input_names[] = {$in$};\n"
            "inline constexpr const char* $k$_output_names[] = {$on$};\n\n",
            {{"k", k.name}, {"ni", n_in}, {"no", n_out}, {"in", quoted_names(names_of(k.inputs))},
             {"on", quoted_names(names_of(k.outputs))}});
  const Printer::Vars vars = {{"k", k.name},
                              {"summary", comment_text(k.summary)},
                              {"ni", n_in},
                              {"no", n_out},
                              {"nu", k.newton ? std::to_string(k.newton->unknowns.size()) : "0"},
                              {"inputs", described(k.inputs)},
                              {"outputs", described(k.outputs)},
                              {"p", signature_parameters()},
                              {"pass_p", has_parameters() ? "p, " : ""}};
  const std::optional<Program> mode = compiled.programs.newton && !compiled.programs.closed_form
                                          ? mode_determinant_program(c_.compiled)
                                          : std::nullopt;
  const Form with_params{&compiled.programs.guess, &compiled.programs.step, &compiled.programs.body,
                         mode ? &*mode : nullptr, false};
  if (k.newton) print_newton(out, compiled, with_params, vars);
  else print_straight_line(out, with_params, vars);
  if (has_parameters()) print_prepared(out, compiled, vars);
  out.print("\n}  // namespace $ns$\n", {{"ns", c_.cpp_namespace}});
  return out.text();
}

/// A function body: the program reading `arrays` and writing `target`, up to its return.
void CppEmitter::print_body(Printer& out, const Form& form, const Program& program, std::vector<std::string> arrays,
                            const std::string& target) const {
  Printer::Scope scope(out);
  ProgramPrinter body(out, program);
  if (form.prepared) arrays.push_back("prepared");
  body.declare_arrays(std::move(arrays), has_parameters() && !form.prepared);
  body.print(target);
}

void CppEmitter::print_straight_line(Printer& out, const Form& form, const Printer::Vars& vars) const {
  out.print("/// $summary$\n/// in:  $inputs$\n/// out: $outputs$ (written only on Status::ok)\n"
            "template <typename T>\n"
            "inline ::mechgen::status_of<T> $k$($p$const std::array<T, $ni$>& in, std::array<T, $no$>& out) noexcept {\n",
            vars);
  print_body(out, form, *form.body, {"in"}, "out");
  out.print("}\n");
}

/// detail::<k>_initial_guess and detail::<k>_finish: the guess (or closed form) of the
/// unknowns, and what the kernel computes from them.
void CppEmitter::print_newton_detail(Printer& out, const CompiledModelKernel& compiled, const Form& form,
                                     const Printer::Vars& v) const {
  out.print("namespace detail {\n\n");
  out.print(compiled.programs.closed_form
                ? "/// The exact solution for $unknowns$ in closed form (the model's closed_form).\n"
                : "/// The model's initial guess of $unknowns$ (fast, exact at the home pose).\n",
            v);
  out.print("template <typename T>\n"
            "inline Status $k$_initial_guess($p$const std::array<T, $ni$>& in,\n"
            "                                std::array<T, $nu$>& u) noexcept {\n",
            v);
  print_body(out, form, *form.guess, {"in"}, "u");
  out.print("}\n\n/// What $k$ computes once $unknowns$ are known.\n"
            "template <typename T>\n"
            "inline Status $k$_finish($p$const std::array<T, $ni$>& in, const std::array<T, $nu$>& u,\n"
            "                         std::array<T, $no$>& out) noexcept {\n",
            v);
  print_body(out, form, *form.body, {"in", "u"}, "out");
  out.print("}\n\n}  // namespace detail\n\n");
}

void CppEmitter::print_newton(Printer& out, const CompiledModelKernel& compiled, const Form& form,
                              const Printer::Vars& vars) const {
  const NewtonIteration& newton = *compiled.kernel.newton;
  Printer::Vars v = vars;
  v["unknowns"] = "";
  for (size_t i = 0; i < newton.unknowns.size(); ++i) v["unknowns"] += (i ? ", " : "") + newton.unknowns[i].get_name();
  v["max"] = std::to_string(newton.max_iterations);
  {
    // the tolerances are decimals of the model file: print them as such for both types
    const Literal td = make_literal(GiNaC::numeric(shortest_double(newton.tolerance).c_str()));
    const Literal tf = make_literal(GiNaC::numeric(shortest_double(newton.tolerance_float).c_str()));
    v["tol"] = "::mechgen::constant<T>(" + td.double_text + ", " + tf.float_text + ")";
  }
  print_newton_detail(out, compiled, form, v);
  if (compiled.programs.closed_form) {
    // The closed form is exact wherever the mechanism assembles on the model's branch: a start
    // would buy nothing. The overload with a start stays, so that a caller (and the C ABI's
    // _warm_ functions) need not know which models iterate.
    out.print("/// $summary$ In closed form: no iteration.\n"
              "/// in:  $inputs$\n"
              "/// out: $outputs$ (written only on Status::ok)\n"
              "template <typename T>\n"
              "inline Status $k$($p$const std::array<T, $ni$>& in, std::array<T, $no$>& out) noexcept {\n"
              "  std::array<T, $nu$> u{};\n"
              "  const Status solved = detail::$k$_initial_guess($pass_p$in, u);\n"
              "  if (solved != Status::ok) return solved;\n"
              "  return detail::$k$_finish($pass_p$in, u, out);\n"
              "}\n\n"
              "/// The same; the closed form needs no start, and warm_start ($unknowns$) is not read.\n"
              "template <typename T>\n"
              "inline Status $k$($p$const std::array<T, $ni$>& in, const std::array<T, $nu$>& warm_start,\n"
              "                  std::array<T, $no$>& out) noexcept {\n"
              "  (void)warm_start;\n"
              "  return $k$($pass_p$in, out);\n"
              "}\n",
              v);
    return;
  }
  {
    // detail::<k>_converge: Newton in place from `estimate`; the step Δ = Γ_dep⁻¹ Γ at the
    // estimate u, with what depends on the inputs alone computed once before the iterations.
    out.print("namespace detail {\n\n"
              "/// Newton's method on the closure from `estimate` (in place, the solution on ok).\n"
              "/// At most $max$ iterations; stops by mechgen::newton_iterate's rule (a step within the\n"
              "/// tolerance, or a next step predicted below rounding); `contracted`, when given, says\n"
              "/// whether every step was at most half the one before.\n"
              "template <typename T>\n"
              "inline Status $k$_converge($p$const std::array<T, $ni$>& in, std::array<T, $nu$>& estimate,\n"
              "                           bool* contracted = nullptr) noexcept {\n",
              v);
    {
      Printer::Scope scope(out);
      ProgramPrinter body(out, *form.step);
      if (form.prepared) body.declare_arrays({"in", "u", "prepared"}, false);
      else body.declare_arrays({"in", "u"}, has_parameters());
      Printer open;
      open.print("return ::mechgen::newton_solve(\n"
                 "    estimate, $max$, $tol$,\n"
                 "    [&](const std::array<T, $nu$>& u, std::array<T, $nu$>& delta) noexcept -> Status {\n",
                 v);
      body.print_split("delta", "u", open.text(), "    },\n    contracted);\n");
    }
    out.print("}\n\n}  // namespace detail\n\n");
  }
  out.print("/// $summary$\n/// in:  $inputs$; warm_start: $unknowns$ (e.g. the previous pose)\n"
            "/// out: $outputs$ (written only on Status::ok)\n"
            "/// At most $max$ iterations; converged when the largest step is within the tolerance, or\n"
            "/// when the next step is predicted below rounding (mechgen::newton_iterate).\n"
            "template <typename T>\n"
            "inline Status $k$($p$const std::array<T, $ni$>& in, const std::array<T, $nu$>& warm_start,\n"
            "                  std::array<T, $no$>& out) noexcept {\n"
            "  std::array<T, $nu$> estimate = warm_start;\n"
            "  const Status solved = detail::$k$_converge($pass_p$in, estimate);\n"
            "  if (solved != Status::ok) return solved;\n"
            "  return detail::$k$_finish($pass_p$in, estimate, out);\n"
            "}\n\n",
            v);
  print_cold_start(out, compiled.kernel, form, v);
}

/// The overload without a start: from the model's initial guess, and, when the model has a
/// singularity kernel, kept in the home pose's assembly mode (runtime/mechgen/newton.hpp,
/// solve_in_home_assembly: the sign of det Γ_dep at home, a retry by continuation from home,
/// Status::wrong_assembly). The actuated coordinates are the first inputs of every Newton kernel.
void CppEmitter::print_cold_start(Printer& out, const Kernel& kernel, const Form& form, const Printer::Vars& vars) const {
  const CompiledModelKernel* assembly = assembly_kernel();
  if (!assembly) {
    out.print("/// $summary$ Starts from the model's initial guess.\n"
              "template <typename T>\n"
              "inline Status $k$($p$const std::array<T, $ni$>& in, std::array<T, $no$>& out) noexcept {\n"
              "  std::array<T, $nu$> u{};\n"
              "  const Status guessed = detail::$k$_initial_guess($pass_p$in, u);\n"
              "  if (guessed != Status::ok) return guessed;\n"
              "  return $k$($pass_p$in, u, out);\n"
              "}\n",
              vars);
    return;
  }
  Printer::Vars v = vars;
  const size_t n_actuated = c_.model.actuated.size();
  v["nq"] = std::to_string(n_actuated);
  v["nall"] = std::to_string(assembly->kernel.inputs.size());
  v["s"] = assembly->kernel.name;
  std::string q, home_q;
  for (size_t i = 0; i < n_actuated; ++i) {
    q += (i ? ", " : "") + std::string("in[") + std::to_string(i) + "]";
    home_q += (i ? ", " : "") + spell_constant(make_literal(c_.model.actuated[i].home));
  }
  // the unknowns' declared home values, in the unknowns' order
  std::string home_u;
  const std::vector<GiNaC::symbol>& unknowns = kernel.newton->unknowns;
  for (size_t i = 0; i < unknowns.size(); ++i) {
    const Coordinate* found = nullptr;
    for (const Coordinate& c : c_.model.dependent)
      if (c.name == unknowns[i].get_name()) found = &c;
    if (!found) throw std::logic_error("print_cold_start: an unknown that is no dependent coordinate");
    home_u += (i ? ", " : "") + spell_constant(make_literal(found->home));
  }
  v["q"] = q;
  v["home_q"] = home_q;
  v["home_u"] = home_u;
  out.print("namespace detail {\n\n"
            "/// det Γ_dep alone ($s$'s first output): its sign is the assembly mode the cold start keeps.\n"
            "template <typename T>\n"
            "inline Status $k$_mode_determinant($p$const std::array<T, $nall$>& in, std::array<T, 1>& out) noexcept {\n",
            v);
  print_body(out, form, *form.mode_determinant, {"in"}, "out");
  out.print("}\n\n}  // namespace detail\n\n");
  out.print("/// $summary$ Without a start: the solution reached from the home pose by continuation\n"
            "/// in the actuated coordinates without crossing det Γ_dep = 0 (mechgen::solve_in_home_assembly).\n"
            "/// Newton from the model's initial guess is kept when every step was at most half the one\n"
            "/// before and det Γ_dep has home's sign; otherwise the actuated coordinates go from home to\n"
            "/// `in` in steps that halve on failure and double on success (each: Newton converging\n"
            "/// monotonically, det Γ_dep of home's sign). Status::not_converged or wrong_assembly where\n"
            "/// that fails, or where the two ways end at different solutions of home's sign.\n"
            "template <typename T>\n"
            "inline Status $k$($p$const std::array<T, $ni$>& in, std::array<T, $no$>& out) noexcept {\n"
            "  const std::array<T, $nq$> q = {$q$};\n"
            "  // the model's declared home pose: det Γ_dep's sign there is the mode kept\n"
            "  const std::array<T, $nq$> home_q = {$home_q$};\n"
            "  const std::array<T, $nu$> home_u = {$home_u$};\n"
            "  std::array<T, $nu$> u{};\n"
            "  Status status = detail::$k$_initial_guess($pass_p$in, u);\n"
            "  if (status != Status::ok) return status;\n"
            "  status = ::mechgen::solve_in_home_assembly(\n"
            "      q, home_q, home_u, u, $tol$,\n"
            "      [&](const std::array<T, $nq$>& at, std::array<T, $nu$>& estimate, bool& contracted) noexcept {\n"
            "        std::array<T, $ni$> in_at = in;\n"
            "        for (std::size_t i = 0; i < $nq$; ++i) in_at[i] = at[i];\n"
            "        return detail::$k$_converge($pass_p$in_at, estimate, &contracted);\n"
            "      },\n"
            "      [&](const std::array<T, $nq$>& at, const std::array<T, $nu$>& estimate, T& det) noexcept {\n"
            "        std::array<T, $nall$> coordinates{};\n"
            "        for (std::size_t i = 0; i < $nq$; ++i) coordinates[i] = at[i];\n"
            "        for (std::size_t i = 0; i < $nu$; ++i) coordinates[$nq$ + i] = estimate[i];\n"
            "        std::array<T, 1> measures{};\n"
            "        const Status measured = detail::$k$_mode_determinant($pass_p$coordinates, measures);\n"
            "        det = measures[0];\n"
            "        return measured;\n"
            "      },\n"
            "      [&](std::array<T, $nu$>& start) noexcept {  // the continuation's start: the guess at home\n"
            "        std::array<T, $ni$> home_in{};\n"
            "        for (std::size_t i = 0; i < $nq$; ++i) home_in[i] = home_q[i];\n"
            "        return detail::$k$_initial_guess($pass_p$home_in, start);\n"
            "      });\n"
            "  if (status != Status::ok) return status;\n"
            "  return detail::$k$_finish($pass_p$in, u, out);\n"
            "}\n",
            v);
}

/// The prepared form: <K>Prepared, prepare_<k> (the parameter-only values of every part of the
/// kernel, each part's by a detail function of its own), then every function of the kernel
/// again, reading those values instead of Params.
void CppEmitter::print_prepared(Printer& out, const CompiledModelKernel& compiled, const Printer::Vars& vars) const {
  const PreparedForm form = prepared_form(c_.compiled, compiled);
  Printer::Vars v = vars;
  v["P"] = prepared_type(compiled.kernel.name);
  v["np"] = std::to_string(form.size);
  out.print("\n/// $k$'s prepared form: the $np$ values of its arithmetic that depend on the parameters\n"
            "/// alone. prepare_$k$ computes them when the parameters change (as firmware does for a new\n"
            "/// geometry); the overloads of $k$ that take them instead of Params compute the same results,\n"
            "/// bit for bit, without that work on every call.\n"
            "template <typename T>\nstruct $P$ : std::array<T, $np$> {};\n\n",
            v);
  bool any = false;
  for (const PreparedForm::Part& part : form.parts) {
    if (part.split.prepare.outputs.empty()) continue;
    if (!any) out.print("namespace detail {\n\n");
    any = true;
    Printer::Vars w = v;
    w["part"] = part.function;
    w["n"] = std::to_string(part.split.prepare.outputs.size());
    w["first"] = std::to_string(part.first);
    out.print("/// $part$'s $n$ prepared values, from the parameters alone (prepared[$first$] on).\n"
              "template <typename T>\n"
              "inline Status $k$_prepare_$part$(const Params<T>& p, T* prepared) noexcept {\n",
              w);
    {
      Printer::Scope scope(out);
      ProgramPrinter body(out, part.split.prepare);
      body.declare_arrays({}, true);
      body.print("prepared");
    }
    out.print("}\n\n");
  }
  if (any) out.print("}  // namespace detail\n\n");
  out.print("/// Computes $k$'s prepared values from the parameters: Status::ok, or why no call of $k$\n"
            "/// with these parameters can succeed (then `prepared` is left untouched).\n"
            "template <typename T>\n"
            "inline Status prepare_$k$(const Params<T>& p, $P$<T>& prepared) noexcept {\n",
            v);
  {
    Printer::Scope scope(out);
    if (!any) {
      out.print("(void)p;\nprepared = {};\nreturn Status::ok;\n");
    } else {
      out.print("$P$<T> values{};\nStatus status = Status::ok;\n", v);
      for (const PreparedForm::Part& part : form.parts)
        if (!part.split.prepare.outputs.empty())
          out.print("if (status == Status::ok) status = detail::$k$_prepare_$part$(p, values.data() + $first$);\n",
                    {{"k", compiled.kernel.name}, {"part", part.function}, {"first", std::to_string(part.first)}});
      out.print("if (status == Status::ok) prepared = values;\nreturn status;\n");
    }
  }
  out.print("}\n\n// $k$ and its details again, reading prepare_$k$'s values instead of Params.\n\n", v);
  auto kernel_of = [&](const std::string& function) -> const Program* {
    for (const PreparedForm::Part& part : form.parts)
      if (part.function == function) return &part.split.kernel;
    return nullptr;
  };
  const Form prepared{kernel_of("initial_guess"), kernel_of("converge"),
                      kernel_of(compiled.kernel.newton ? "finish" : "body"), kernel_of("mode_determinant"), true};
  v["p"] = "const " + v["P"] + "<T>& prepared, ";
  v["pass_p"] = "prepared, ";
  if (compiled.kernel.newton) print_newton(out, compiled, prepared, v);
  else print_straight_line(out, prepared, v);
}

std::string CppEmitter::umbrella_header() const {
  Printer out;
  c_.file_header(out, c_.model.name + ": every kernel");
  out.print("#pragma once\n\n");
  for (const CompiledModelKernel& k : c_.compiled.kernels) out.print("#include \"$k$.hpp\"\n", {{"k", k.kernel.name}});
  return out.text();
}

}  // namespace

std::vector<GeneratedFile> emit_cpp(const CompiledModel& compiled, const EmitOptions& options) {
  return CppEmitter(EmitContext(compiled, options)).files();
}

std::vector<GeneratedFile> emit(const CompiledModel& compiled, const EmitOptions& options) {
  std::vector<GeneratedFile> files = emit_cpp(compiled, options);
  for (GeneratedFile& f : emit_c_abi(compiled, options)) files.push_back(std::move(f));
  return files;
}

}  // namespace mechgen
