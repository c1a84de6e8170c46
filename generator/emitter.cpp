#include "emitter.hpp"

#include "functions.hpp"
#include "literals.hpp"
#include "printer.hpp"

#include <cstdio>
#include <set>
#include <sstream>

namespace mechgen {

using GiNaC::ex;
using GiNaC::symbol;

const char* generator_version() { return "0.1.0"; }

std::string content_hash(const std::string& bytes) {
  unsigned long long hash = 1469598103934665603ULL;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ULL;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", hash);
  return buffer;
}

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string count_text(const OpCount& c) {
  std::ostringstream out;
  out << c.add << " add, " << c.mul << " mul, " << c.div << " div, " << c.sqrt << " sqrt, "
      << c.trig << " trig";
  if (c.other) out << ", " << c.other << " other";
  return out.str();
}

/// Parameters replaced by their default values, for --bake.
Kernel baked(const Kernel& k, const Model& model) {
  GiNaC::exmap values;
  for (const Parameter& p : model.parameters) values[p.symbol] = p.value;
  Kernel r = k;
  for (Binding& b : r.bindings) {
    b.value = b.value.subs(values);
    if (b.system) {  // shared with the unbaked kernel: substitute into a copy
      auto system = std::make_shared<LinearSystem>(*b.system);
      for (unsigned i = 0; i < system->A.rows(); ++i) {
        for (unsigned j = 0; j < system->A.cols(); ++j) system->A(i, j) = system->A(i, j).subs(values);
        system->b[i] = system->b[i].subs(values);
      }
      b.system = system;
    }
  }
  for (Variable& v : r.outputs) v.value = v.value.subs(values);
  if (r.newton) {
    for (ex& g : r.newton->initial_guess) g = g.subs(values);
    for (Binding& b : r.newton->guess_bindings) b.value = b.value.subs(values);
  }
  for (Kernel& s : r.step) s = baked(s, model);
  return r;
}

/// Prints one straight-line program as the statements of a function body that returns
/// Status: reads of the leaves it uses, pooled constants, guarded operations, outputs.
class BodyPrinter {
 public:
  BodyPrinter(Printer& printer, const Program& program) : out_(printer), program_(program) {}

  /// Writes the results into `target[i]`.
  void print(const std::string& target) {
    const std::vector<int> order = program_.schedule();
    read_leaves(order, declared_arrays_);
    print_constants(order);
    print_operations(order);
    print_outputs(target);
  }

  /// The same around a loop: what does not depend on the leaves read from `inner_array` is
  /// printed first, once; then `open`, everything else inside it up to the outputs and
  /// `return Status::ok;`, then `close`. (The Newton step: what the inputs alone decide, such
  /// as the sines of the actuated joints, is not repeated every iteration.)
  void print_split(const std::string& target, const std::string& inner_array, const std::string& open,
                   const std::string& close) {
    const std::vector<int> order = program_.schedule();
    const std::vector<char> varies = program_.depends_on(inner_array);
    std::vector<int> outer, inner;
    for (int id : order) (varies[id] ? inner : outer).push_back(id);
    std::vector<std::string> outer_arrays;
    for (const std::string& a : declared_arrays_)
      if (a != inner_array) outer_arrays.push_back(a);
    read_leaves(outer, outer_arrays);
    print_constants(order);
    print_operations(outer);
    out_.print(open);
    {
      Printer::Scope scope(out_);  // the body of a lambda passed as an argument: 6 more
      Printer::Scope more(out_);
      Printer::Scope lambda(out_);
      read_leaves(inner, {inner_array}, false);
      print_operations(inner);
      print_outputs(target);
      out_.print("return Status::ok;\n");
    }
    out_.print(close);
  }

  void declare_arrays(std::vector<std::string> arrays, bool has_parameters) {
    declared_arrays_ = std::move(arrays);
    has_parameters_ = has_parameters;
  }

 private:
  /// `const T x = in[0];` for every leaf among `ids`; `(void)` for the arrays of `arrays`
  /// (and the parameters, when `mention_unused`) that none of them reads.
  void read_leaves(const std::vector<int>& ids, const std::vector<std::string>& arrays, bool mention_unused = true) {
    bool uses_parameters = false;
    std::set<std::string> arrays_used;
    for (int id : ids) {
      const Node& n = program_.nodes[id];
      if (n.op != Node::Op::input) continue;
      const Leaf& source = program_.leaves[n.input_slot];
      names_[id] = n.name;
      if (source.array.empty()) {
        uses_parameters = true;
        continue;
      }
      arrays_used.insert(source.array);
      out_.print("const T $name$ = $array$[$i$];\n",
                 {{"name", n.name}, {"array", source.array}, {"i", std::to_string(source.index)}});
    }
    if (!mention_unused) return;
    for (const std::string& array : arrays)
      if (!arrays_used.count(array)) out_.print("(void)$a$;\n", {{"a", array}});
    if (!uses_parameters && has_parameters_) out_.print("(void)p;\n");
  }

  /// The program's constants, pooled: `const T k0 = ...;` for those that are not a plain T(v).
  void print_constants(const std::vector<int>& order) {
    for (int id : order) {
      const Node& n = program_.nodes[id];
      if (n.op != Node::Op::constant) continue;
      const std::string spelling = spell_constant(make_literal(n.value));
      if (spelling.rfind("T(", 0) == 0) {
        names_[id] = spelling;
        continue;
      }
      names_[id] = "k" + std::to_string(constants_++);
      out_.print("const T $k$ = $v$;  // $exact$\n", {{"k", names_[id]}, {"v", spelling}, {"exact", n.name}});
    }
  }

  /// One statement per operation among `ids`, each after the status check it needs.
  void print_operations(const std::vector<int>& ids) {
    for (int id : ids) {
      const Node& n = program_.nodes[id];
      if (n.op == Node::Op::input || n.op == Node::Op::constant) continue;
      if (n.op == Node::Op::solve) {
        print_solve(n, id, systems_++);
        continue;
      }
      if (n.op == Node::Op::check) {
        names_[id] = "pivot" + std::to_string(checks_++) + "_ok";
        std::string args;
        for (size_t k = 0; k < n.args.size(); ++k) args += (k ? ", " : "") + names_.at(n.args[k]);
        out_.print("const bool $c$ = ::mechgen::pivot_acceptable($a$);\n", {{"c", names_[id]}, {"a", args}});
        continue;
      }
      if (n.op == Node::Op::solution) {
        names_[id] = names_.at(n.args[0]) + "[" + n.name + "]";
        continue;
      }
      guard(n);
      names_[id] = "t" + std::to_string(temporaries_++);
      out_.print("const T $t$ = $e$;\n", {{"t", names_[id]}, {"e", expression(n)}});
    }
  }

  /// The finiteness check of every output, then `target[i] = ...;`.
  void print_outputs(const std::string& target) {
    std::string results;
    for (size_t i = 0; i < program_.outputs.size(); ++i)
      results += (i ? ", " : "") + names_.at(program_.outputs[i]);
    if (!program_.outputs.empty())
      out_.print("if (!::mechgen::finite($r$)) return ::mechgen::Status::non_finite;\n",
                 {{"r", results}});
    for (size_t i = 0; i < program_.outputs.size(); ++i)
      out_.print("$target$[$i$] = $v$;\n", {{"target", target},
                                           {"i", std::to_string(i)},
                                           {"v", names_.at(program_.outputs[i])}});
  }

  /// A linear system solved in place by Gaussian elimination (runtime/mechgen/linear_solve.hpp);
  /// a planned one (sparse_elimination.hpp) takes the solution of its planned elimination and
  /// falls back to that solve only when a pivot fails its check.
  void print_solve(const Node& n, int id, int index) {
    const SolveArgs layout(n);
    const size_t size = layout.n;
    const std::string a = "system" + std::to_string(index), b = "solution" + std::to_string(index);
    auto entries = [&](size_t from, size_t count) {
      std::string text;
      for (size_t k = 0; k < count; ++k) text += (k ? ", " : "") + names_.at(n.args[from + k]);
      return text;
    };
    const Printer::Vars v = {{"n", std::to_string(size)},
                             {"nn", std::to_string(size * size)},
                             {"a", a},
                             {"b", b},
                             {"rhs", entries(layout.rhs, size)}};
    auto general_solve = [&](bool declare) {
      out_.print("std::array<T, $nn$> $a$ = {\n", v);
      {
        Printer::Scope scope(out_);
        Printer::Scope more(out_);
        for (size_t row = 0; row < size; ++row)
          out_.print("$entries$$end$\n", {{"entries", entries(row * size, size)}, {"end", row + 1 < size ? "," : "};"}});
      }
      out_.print(declare ? "std::array<T, $n$> $b$ = {$rhs$};\n" : "$b$ = {$rhs$};\n", v);
      out_.print("if (const Status solved = ::mechgen::solve_linear<T, $n$>($a$, $b$); solved != Status::ok)\n"
                 "  return solved;\n",
                 v);
    };
    names_[id] = b;
    if (!layout.planned()) {
      general_solve(true);
      return;
    }
    out_.print("std::array<T, $n$> $b$ = {$x$};  // by the planned elimination\n",
               {{"n", v.at("n")}, {"b", b}, {"x", entries(layout.planned_x, size)}});
    std::string checks;
    for (size_t k = layout.checks; k < layout.end; ++k)
      checks += (checks.empty() ? "" : " && ") + names_.at(n.args[k]);
    // MECHGEN_GENERAL_SOLVE (runtime/mechgen/linear_solve.hpp, 0 unless defined) forces the
    // general solve: for the test of this path, or for firmware that wants it always.
    out_.print(checks.empty() ? "if (MECHGEN_GENERAL_SOLVE) {\n" : "if (MECHGEN_GENERAL_SOLVE || !($checks$)) {\n",
               {{"checks", checks}});
    {
      Printer::Scope scope(out_);
      out_.print("// a planned pivot is below a tenth of its column here: the general solve\n");
      general_solve(false);
    }
    out_.print("}\n");
  }

  /// A status check before an operation that could produce inf or NaN.
  void guard(const Node& n) {
    if (n.op == Node::Op::div || n.op == Node::Op::recip) {
      const int den = n.args.back();
      if (program_.nodes[den].op != Node::Op::constant && !program_.unguarded_divisors.count(den) &&
          guarded_.insert(den).second)
        out_.print("if ($d$ == T(0)) return ::mechgen::Status::singular;\n", {{"d", names_.at(den)}});
    }
    // a root, and every function of the table whose domain is not all reals (acos, log, ...)
    Domain domain = Domain::all;
    if (n.op == Node::Op::sqrt) domain = Domain::non_negative;
    if (n.op == Node::Op::function) domain = find_function(n.name)->domain;
    if (domain != Domain::all) {
      const int arg = n.args[0];
      Printer condition;
      condition.print(std::string(domain_condition(domain)), {{"x", names_.at(arg)}});
      if (domain_guarded_.insert({arg, domain}).second)
        out_.print("if (!($c$)) return ::mechgen::Status::outside_workspace;\n", {{"c", condition.text()}});
    }
  }

  std::string expression(const Node& n) const {
    auto arg = [&](size_t k) { return names_.at(n.args[k]); };
    switch (n.op) {
      case Node::Op::add: {
        // a positive term first, so that a sum needs no leading negation when it has one
        size_t first = 0;
        while (first < n.args.size() && n.negated[first]) ++first;
        if (first == n.args.size()) first = 0;
        std::string s = (n.negated[first] ? "-" : "") + arg(first);
        for (size_t k = 0; k < n.args.size(); ++k)
          if (k != first) s += (n.negated[k] ? " - " : " + ") + arg(k);
        return s;
      }
      case Node::Op::mul: {
        std::string s = arg(0);
        for (size_t k = 1; k < n.args.size(); ++k) s += " * " + arg(k);
        return s;
      }
      case Node::Op::div: return arg(0) + " / " + arg(1);
      case Node::Op::recip: return "T(1) / " + arg(0);
      case Node::Op::neg: return "-" + arg(0);
      case Node::Op::sqrt: return "std::sqrt(" + arg(0) + ")";
      case Node::Op::function: {
        std::string s = "std::" + std::string(find_function(n.name)->c_name) + "(";
        for (size_t k = 0; k < n.args.size(); ++k) s += (k ? ", " : "") + arg(k);
        return s + ")";
      }
      case Node::Op::input:
      case Node::Op::constant:
      case Node::Op::solve:
      case Node::Op::solution:
      case Node::Op::check: break;
    }
    return "";
  }

  Printer& out_;
  const Program& program_;
  std::map<int, std::string> names_;
  std::set<int> guarded_;                        ///< divisors checked already
  std::set<std::pair<int, Domain>> domain_guarded_;  ///< arguments checked already
  std::vector<std::string> declared_arrays_;
  bool has_parameters_ = false;
  int constants_ = 0, temporaries_ = 0, systems_ = 0, checks_ = 0;  ///< for the names k0, t0, ...
};

/// Everything the emitter knows about one model: it owns the file header and each file.
class ModelEmitter {
 public:
  ModelEmitter(const Derivation& d, const EmitOptions& options)
      : d_(d), model_(*d.model), options_(options) {
    ns_ = options.cpp_namespace.empty() ? "mechgen::" + model_.name : options.cpp_namespace;
    c_name_ = options.c_prefix + "_" + model_.name;
    for (const Kernel& k : d.kernels) kernels_.push_back(options.bake_parameters ? baked(k, model_) : k);
  }

  std::vector<GeneratedFile> files(std::vector<KernelReport>* reports) {
    std::vector<GeneratedFile> result;
    result.push_back({"params.hpp", params_header()});
    for (const Kernel& k : kernels_) {
      KernelReport report;
      result.push_back({k.name + ".hpp", kernel_header(k, report)});
      if (reports) reports->push_back(report);
    }
    result.push_back({model_.name + ".hpp", umbrella_header()});
    result.push_back({c_name_ + ".h", c_header()});
    result.push_back({c_name_ + ".cpp", c_source()});
    return result;
  }

 private:
  std::string options_text() const {
    std::string s = options_.bake_parameters ? "--bake (parameters are literals)"
                                             : "parameters at run time (Params<T>)";
    if (options_.c_prefix != "mechgen") s += ", --c-prefix " + options_.c_prefix;
    if (!options_.cpp_namespace.empty()) s += ", --namespace " + options_.cpp_namespace;
    return s;
  }

  void file_header(Printer& out, const std::string& what) const {
    const std::string file = model_.file.substr(model_.file.find_last_of('/') + 1);
    out.print(
        "// $what$\n"
        "//\n"
        "// Generated by mechgen $version$ (GiNaC $ginac$) from $file$ (FNV-1a $hash$).\n"
        "// Options: $options$.\n"
        "// Do not edit: regenerate with `mechgen generate` from the model file.\n",
        {{"what", what},
         {"version", generator_version()},
         {"ginac", std::to_string(GiNaC::version_major) + "." + std::to_string(GiNaC::version_minor) +
                       "." + std::to_string(GiNaC::version_micro)},
         {"file", file},
         {"hash", content_hash(model_.file_content)},
         {"options", options_text()}});
  }

  std::string params_header() const {
    Printer out;
    file_header(out, model_.name + ": parameters (" + model_.description + ")");
    out.print("#pragma once\n\n#include <mechgen/linear_solve.hpp>\n#include <mechgen/scalar.hpp>\n"
              "#include <mechgen/status.hpp>\n\n#include <array>\n#include <cmath>\n\nnamespace $ns$ {\n\n",
              {{"ns", ns_}});
    out.print("using ::mechgen::Status;\n\n");
    out.print("/// Number of parameters; Params<T>::from_array reads them in this (declaration) order.\n"
              "inline constexpr int parameter_count = $n$;\n"
              "inline constexpr const char* parameter_names[] = {$names$};\n\n",
              {{"n", std::to_string(model_.parameters.size())}, {"names", quoted_parameter_names()}});
    out.print("/// The mechanism's geometry and inertia, defaults from $file$. Changing a value\n"
              "/// needs no regeneration$baked$.\n"
              "template <typename T>\nstruct Params {\n",
              {{"file", model_.file.substr(model_.file.find_last_of('/') + 1)},
               {"baked", options_.bake_parameters ? " (but these kernels were baked with the defaults "
                                                    "and ignore it)"
                                                  : ""}});
    {
      Printer::Scope scope(out);
      for (const Parameter& p : model_.parameters) {
        out.print("T $name$ = $value$;  ///< $doc$$unit$\n",
                  {{"name", p.name},
                   {"value", spell_constant(make_literal(p.value))},
                   {"doc", p.doc.empty() ? p.name : p.doc},
                   {"unit", p.unit.empty() ? "" : " [" + p.unit + "]"}});
      }
      out.print("\n/// Reads parameter_count values in declaration order.\n"
                "static Params from_array(const T* values) noexcept {\n"
                "  Params p;\n");
      for (size_t i = 0; i < model_.parameters.size(); ++i)
        out.print("  p.$name$ = values[$i$];\n", {{"name", model_.parameters[i].name}, {"i", std::to_string(i)}});
      out.print("  return p;\n}\n");
    }
    out.print("};\n\n}  // namespace $ns$\n", {{"ns", ns_}});
    return out.text();
  }

  std::string quoted_parameter_names() const {
    std::string s;
    for (size_t i = 0; i < model_.parameters.size(); ++i)
      s += (i ? ", \"" : "\"") + model_.parameters[i].name + "\"";
    return s;
  }

  static std::string quoted(const std::vector<Variable>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", \"" : "\"") + v[i].name + "\"";
    return s;
  }

  static std::string described(const std::vector<Variable>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i)
      s += (i ? ", " : "") + v[i].name + (v[i].unit.empty() ? "" : " [" + v[i].unit + "]");
    return s;
  }

  std::string signature_parameters() const {
    return options_.bake_parameters ? "" : "const Params<T>& p, ";
  }

  std::string kernel_header(const Kernel& k, KernelReport& report) {
    const CompiledKernel compiled = compile_kernel(model_, k, !options_.bake_parameters);
    const Program& step = compiled.step;
    const Program& post = compiled.body;
    const OpCount before = count_unoptimised_call(k);
    const OpCount total = compiled.count();
    report = {k.name, static_cast<int>(k.inputs.size()), static_cast<int>(k.outputs.size()), before, total};
    const bool iterates = compiled.newton && !compiled.closed_form;

    Printer out;
    file_header(out, model_.name + ": " + k.name + " — " + k.summary);
    out.print("//\n// Implements: $eq$$how$.\n// Operations$per$: $ops$ (status checks not counted).\n",
              {{"eq", k.equation},
               {"how", compiled.closed_form ? ", the direct kinematics in closed form (the model's closed_form)" : ""},
               {"per", iterates ? " per Newton iteration" : ""},
               {"ops", count_text(iterates ? step.count_depending_on("u") : total)}});
    if (iterates) {
      OpCount once = step.count();
      once -= step.count_depending_on("u");
      if (once.total() > 0)
        out.print("// Before the iterations, once: $ops$.\n",
                  {{"ops", count_text(once)}});
    }
    const OpCount invariant = iterates ? step.parameter_only_count() : compiled.parameter_only_count();
    if (invariant.total() > 0)
      out.print("// Of these, $ops$ on parameters only (what --bake folds into constants).\n",
                {{"ops", count_text(invariant)}});
    if (iterates && post.count().total() > 0)
      out.print("// Then, once: $ops$.\n", {{"ops", count_text(post.count())}});
    out.print("#pragma once\n\n#include \"params.hpp\"\n");
    if (iterates) out.print("\n#include <mechgen/newton.hpp>\n");
    out.print("\nnamespace $ns$ {\n\n", {{"ns", ns_}});
    const std::string n_in = std::to_string(k.inputs.size()), n_out = std::to_string(k.outputs.size());
    out.print("inline constexpr int $k$_input_count = $ni$;\n"
              "inline constexpr int $k$_output_count = $no$;\n"
              "inline constexpr const char* $k$_input_names[] = {$in$};\n"
              "inline constexpr const char* $k$_output_names[] = {$on$};\n\n",
              {{"k", k.name}, {"ni", n_in}, {"no", n_out}, {"in", quoted(k.inputs)}, {"on", quoted(k.outputs)}});
    const Printer::Vars vars = {{"k", k.name},
                                {"summary", k.summary},
                                {"ni", n_in},
                                {"no", n_out},
                                {"nu", k.newton ? std::to_string(k.newton->unknowns.size()) : "0"},
                                {"inputs", described(k.inputs)},
                                {"outputs", described(k.outputs)},
                                {"p", signature_parameters()},
                                {"pass_p", options_.bake_parameters ? "" : "p, "}};
    if (k.newton) {
      print_newton(out, k, vars, compiled);
    } else {
      out.print("/// $summary$\n/// in:  $inputs$\n/// out: $outputs$ (written only on Status::ok)\n"
                "template <typename T>\n"
                "inline Status $k$($p$const std::array<T, $ni$>& in, std::array<T, $no$>& out) noexcept {\n",
                vars);
      {
        Printer::Scope scope(out);
        BodyPrinter body(out, post);
        body.declare_arrays({"in"}, !options_.bake_parameters);
        body.print("out");
        out.print("return Status::ok;\n");
      }
      out.print("}\n");
    }
    out.print("\n}  // namespace $ns$\n", {{"ns", ns_}});
    return out.text();
  }

  void print_newton(Printer& out, const Kernel& k, const Printer::Vars& vars,
                    const CompiledKernel& compiled) {
    const NewtonIteration& newton = *k.newton;
    Printer::Vars v = vars;
    v["unknowns"] = "";
    for (size_t i = 0; i < newton.unknowns.size(); ++i)
      v["unknowns"] += (i ? ", " : "") + newton.unknowns[i].get_name();
    v["max"] = std::to_string(newton.max_iterations);
    {
      // the tolerances are decimals of the model file: print them as such for both types
      const Literal td = make_literal(GiNaC::numeric(shortest_double(newton.tolerance).c_str()));
      const Literal tf = make_literal(GiNaC::numeric(shortest_double(newton.tolerance_float).c_str()));
      v["tol"] = "::mechgen::constant<T>(" + td.double_text + ", " + tf.float_text + ")";
    }
    out.print("namespace detail {\n\n");
    out.print(compiled.closed_form ? "/// The exact solution for $unknowns$ in closed form (the model's closed_form).\n"
                                   : "/// The model's initial guess of $unknowns$ (fast, exact at the home pose).\n",
              v);
    out.print("template <typename T>\n"
              "inline Status $k$_initial_guess($p$const std::array<T, $ni$>& in,\n"
              "                                std::array<T, $nu$>& u) noexcept {\n",
              v);
    {
      Printer::Scope scope(out);
      BodyPrinter body(out, compiled.guess);
      body.declare_arrays({"in"}, !options_.bake_parameters);
      body.print("u");
      out.print("return Status::ok;\n");
    }
    out.print("}\n\n/// What $k$ computes once $unknowns$ are known.\n"
              "template <typename T>\n"
              "inline Status $k$_finish($p$const std::array<T, $ni$>& in, const std::array<T, $nu$>& u,\n"
              "                         std::array<T, $no$>& out) noexcept {\n",
              v);
    {
      Printer::Scope scope(out);
      BodyPrinter body(out, compiled.body);
      body.declare_arrays({"in", "u"}, !options_.bake_parameters);
      body.print("out");
      out.print("return Status::ok;\n");
    }
    out.print("}\n\n}  // namespace detail\n\n");
    if (compiled.closed_form) {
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
    out.print("/// $summary$\n/// in:  $inputs$; warm_start: $unknowns$ (e.g. the previous pose)\n"
              "/// out: $outputs$ (written only on Status::ok)\n"
              "/// At most $max$ iterations; converged when the largest step is within the tolerance.\n"
              "template <typename T>\n"
              "inline Status $k$($p$const std::array<T, $ni$>& in, const std::array<T, $nu$>& warm_start,\n"
              "                  std::array<T, $no$>& out) noexcept {\n",
              v);
    {
      // The step Δ = Γ_dep⁻¹ Γ at the estimate u, with what depends on the inputs alone
      // computed once before the iterations.
      Printer::Scope scope(out);
      BodyPrinter body(out, compiled.step);
      body.declare_arrays({"in", "u"}, !options_.bake_parameters);
      Printer open;
      open.print("std::array<T, $nu$> estimate = warm_start;\n"
                 "const Status solved = ::mechgen::newton_solve(\n"
                 "    estimate, $max$, $tol$,\n"
                 "    [&](const std::array<T, $nu$>& u, std::array<T, $nu$>& delta) noexcept -> Status {\n",
                 v);
      body.print_split("delta", "u", open.text(), "    });\n");
      out.print("if (solved != Status::ok) return solved;\n"
                "return detail::$k$_finish($pass_p$in, estimate, out);\n",
                v);
    }
    out.print("}\n\n/// $summary$ Starts from the model's initial guess.\n"
              "template <typename T>\n"
              "inline Status $k$($p$const std::array<T, $ni$>& in, std::array<T, $no$>& out) noexcept {\n"
              "  std::array<T, $nu$> u{};\n"
              "  const Status guessed = detail::$k$_initial_guess($pass_p$in, u);\n"
              "  if (guessed != Status::ok) return guessed;\n"
              "  return $k$($pass_p$in, u, out);\n"
              "}\n",
              v);
  }

  std::string umbrella_header() const {
    Printer out;
    file_header(out, model_.name + ": every kernel");
    out.print("#pragma once\n\n");
    for (const Kernel& k : kernels_) out.print("#include \"$k$.hpp\"\n", {{"k", k.name}});
    return out.text();
  }

  std::string c_header() const {
    Printer out;
    const std::string guard = upper(c_name_) + "_H";
    const std::string file = model_.file.substr(model_.file.find_last_of('/') + 1);
    out.print("/* $m$: the flat C ABI of every kernel.\n"
              " *\n"
              " * Generated by mechgen $version$ from $file$ (FNV-1a $hash$). Options: $options$.\n"
              " * Do not edit: regenerate with `mechgen generate` from the model file.\n"
              " *\n"
              " * int $c$_<kernel>_d(const double* param, const double* in, double* out);\n"
              " * param: $np$ values in declaration order (NULL: the model's defaults$baked$);\n"
              " * in/out: the kernel's inputs and outputs in the order of its *_INPUTS / *_OUTPUTS.\n"
              " * Returns MECHGEN_OK (0) or a status of <mechgen/status.h>; out is written only on\n"
              " * MECHGEN_OK. The _f variants take float. */\n"
              "#ifndef $guard$\n#define $guard$\n\n#include <mechgen/status.h>\n#include <mechgen/c_api.h>\n\n"
              "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n",
              {{"m", model_.name},
               {"version", generator_version()},
               {"file", file},
               {"hash", content_hash(model_.file_content)},
               {"options", options_text()},
               {"c", c_name_},
               {"np", std::to_string(model_.parameters.size())},
               {"baked", options_.bake_parameters ? "; ignored: these kernels are baked" : ""},
               {"guard", guard}});
    const std::string C = upper(c_name_);
    out.print("#define $C$_N_PARAMS $n$\n", {{"C", C}, {"n", std::to_string(model_.parameters.size())}});
    out.print("#define $C$_PARAMS \"$names$\"\n", {{"C", C}, {"names", space_separated_parameters()}});
    out.print("extern const double $c$_param_defaults[$C$_N_PARAMS];\n\n", {{"c", c_name_}, {"C", C}});
    std::string xmacro;
    for (const Kernel& k : kernels_) {
      const Printer::Vars v = {{"c", c_name_}, {"C", C}, {"k", k.name}, {"K", upper(k.name)},
                               {"ni", std::to_string(k.inputs.size())},
                               {"no", std::to_string(k.outputs.size())},
                               {"in", space_separated(k.inputs)}, {"on", space_separated(k.outputs)},
                               {"summary", k.summary}};
      out.print("/* $k$: $summary$ */\n"
                "#define $C$_$K$_N_IN $ni$\n#define $C$_$K$_N_OUT $no$\n"
                "#define $C$_$K$_INPUTS \"$in$\"\n#define $C$_$K$_OUTPUTS \"$on$\"\n"
                "int $c$_$k$_d(const double* param, const double* in, double* out);\n"
                "int $c$_$k$_f(const float* param, const float* in, float* out);\n",
                v);
      if (k.newton)
        out.print("/* $k$ from a warm start (e.g. the previous pose): warm_start holds $C$_$K$_N_OUT values. */\n"
                  "int $c$_$k$_warm_d(const double* param, const double* in, const double* warm_start, double* out);\n"
                  "int $c$_$k$_warm_f(const float* param, const float* in, const float* warm_start, float* out);\n",
                  v);
      out.print("\n");
      xmacro += " \\\n  X(" + k.name + ", " + upper(k.name) + ")";
    }
    out.print("/* Every kernel as X(name, NAME), for generic harnesses. */\n#define $C$_KERNELS(X)$x$\n\n",
              {{"C", C}, {"x", xmacro}});
    out.print("/* The whole model as data: names, counts, defaults and function pointers. */\n"
              "extern const mechgen_model_info $c$_model;\n\n"
              "#ifdef __cplusplus\n}\n#endif\n\n#endif /* $guard$ */\n",
              {{"c", c_name_}, {"guard", guard}});
    return out.text();
  }

  std::string space_separated_parameters() const {
    std::string s;
    for (size_t i = 0; i < model_.parameters.size(); ++i) s += (i ? " " : "") + model_.parameters[i].name;
    return s;
  }
  static std::string space_separated(const std::vector<Variable>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? " " : "") + v[i].name;
    return s;
  }

  std::string c_source() const {
    Printer out;
    file_header(out, model_.name + ": the flat C ABI (extern \"C\") over the C++ kernels");
    out.print("#include \"$c$.h\"\n\n#include \"$m$.hpp\"\n\n#include <array>\n\n",
              {{"c", c_name_}, {"m", model_.name}});
    std::string defaults;
    for (size_t i = 0; i < model_.parameters.size(); ++i)
      defaults += (i ? ", " : "") + make_literal(model_.parameters[i].value).double_text;
    out.print("extern \"C\" const double $c$_param_defaults[$C$_N_PARAMS] = {$d$};\n\n",
              {{"c", c_name_}, {"C", upper(c_name_)}, {"d", defaults}});
    out.print("namespace {\n\n"
              "template <typename T>\n"
              "$ns$::Params<T> params_or_defaults(const T* param) noexcept {\n"
              "  return param ? $ns$::Params<T>::from_array(param) : $ns$::Params<T>{};\n"
              "}\n\n"
              "template <typename T, std::size_t N>\n"
              "std::array<T, N> load(const T* values) noexcept {\n"
              "  std::array<T, N> a{};\n"
              "  for (std::size_t i = 0; i < N; ++i) a[i] = values[i];\n"
              "  return a;\n"
              "}\n\n"
              "template <typename T, std::size_t N>\n"
              "int store(int status, const std::array<T, N>& a, T* values) noexcept {\n"
              "  if (status == 0)\n"
              "    for (std::size_t i = 0; i < N; ++i) values[i] = a[i];\n"
              "  return status;\n"
              "}\n\n}  // namespace\n\n",
              {{"ns", ns_}});
    for (const Kernel& k : kernels_) {
      for (const std::string& t : {std::string("double"), std::string("float")}) {
        Printer::Vars v = {{"c", c_name_}, {"k", k.name}, {"T", t}, {"s", t == "double" ? "d" : "f"},
                           {"ns", ns_}, {"ni", std::to_string(k.inputs.size())},
                           {"no", std::to_string(k.outputs.size())},
                           {"nu", k.newton ? std::to_string(k.newton->unknowns.size()) : "0"},
                           {"pp", options_.bake_parameters ? "" : "params_or_defaults(param), "},
                           {"unused", options_.bake_parameters ? "  (void)param;\n" : ""}};
        out.print("extern \"C\" int $c$_$k$_$s$(const $T$* param, const $T$* in, $T$* out) {\n"
                  "$unused$"
                  "  std::array<$T$, $no$> result{};\n"
                  "  const int status = static_cast<int>($ns$::$k$($pp$load<$T$, $ni$>(in), result));\n"
                  "  return store(status, result, out);\n"
                  "}\n\n",
                  v);
        if (k.newton)
          out.print("extern \"C\" int $c$_$k$_warm_$s$(const $T$* param, const $T$* in, const $T$* warm_start,\n"
                    "                                   $T$* out) {\n"
                    "$unused$"
                    "  std::array<$T$, $no$> result{};\n"
                    "  const int status = static_cast<int>(\n"
                    "      $ns$::$k$($pp$load<$T$, $ni$>(in), load<$T$, $nu$>(warm_start), result));\n"
                    "  return store(status, result, out);\n"
                    "}\n\n",
                    v);
      }
    }
    out.print("namespace {\n\n");
    for (const Kernel& k : kernels_)
      out.print("const char* const $k$_inputs[] = {$in$};\nconst char* const $k$_outputs[] = {$on$};\n",
                {{"k", k.name}, {"in", quoted(k.inputs)}, {"on", quoted(k.outputs)}});
    out.print("const char* const parameter_names[] = {$p$};\n\nconst mechgen_kernel_info kernels[] = {\n",
              {{"p", quoted_parameter_names()}});
    for (const Kernel& k : kernels_)
      out.print("    {\"$k$\", $ni$, $no$, $k$_inputs, $k$_outputs, $c$_$k$_d, $c$_$k$_f},\n",
                {{"k", k.name}, {"c", c_name_}, {"ni", std::to_string(k.inputs.size())},
                 {"no", std::to_string(k.outputs.size())}});
    out.print("};\n\n}  // namespace\n\n"
              "extern \"C\" const mechgen_model_info $c$_model = {\n"
              "    \"$m$\", \"$hash$\", $np$, parameter_names, $c$_param_defaults, $nk$, kernels};\n",
              {{"c", c_name_}, {"m", model_.name}, {"hash", content_hash(model_.file_content)},
               {"np", std::to_string(model_.parameters.size())}, {"nk", std::to_string(kernels_.size())}});
    return out.text();
  }

  const Derivation& d_;
  const Model& model_;
  const EmitOptions& options_;
  std::string ns_, c_name_;
  std::vector<Kernel> kernels_;
};

}  // namespace

std::vector<GeneratedFile> emit(const Derivation& d, const EmitOptions& options,
                                std::vector<KernelReport>* reports) {
  return ModelEmitter(d, options).files(reports);
}

}  // namespace mechgen
