#include "emit/program_printer.hpp"

#include "emit/literals.hpp"

#include <cctype>
#include <stdexcept>

namespace mechgen {

ProgramPrinter::ProgramPrinter(Printer& printer, const Program& program, PrintingPolicy policy)
    : out_(printer),
      program_(program),
      policy_(std::move(policy)),
      condition_printed_(program.conditions.size(), 0),
      bounded_(program.bounded_away_from_zero()) {}

void ProgramPrinter::declare_arrays(std::vector<std::string> arrays, bool has_parameters) {
  declared_arrays_ = std::move(arrays);
  has_parameters_ = has_parameters;
}

void ProgramPrinter::print(const std::string& target) {
  const std::vector<int> order = program_.schedule();
  read_leaves(order, declared_arrays_);
  print_math_declarations(order);
  print_constants(order);
  find_masking_divisors(order);
  find_deferrable_checks(order);
  if (needs_conditions(order)) declare_conditions();
  print_operations(order);
  print_ending(target);
}

void ProgramPrinter::print_split(const std::string& target, const std::string& inner_array,
                                 const std::string& open, const std::string& close) {
  const std::vector<int> order = program_.schedule();
  const std::vector<char> varies = program_.depends_on(inner_array);
  std::vector<int> outer, inner;
  for (int id : order) (varies[id] ? inner : outer).push_back(id);
  std::vector<std::string> outer_arrays;
  for (const std::string& a : declared_arrays_)
    if (a != inner_array) outer_arrays.push_back(a);
  read_leaves(outer, outer_arrays);
  print_math_declarations(order);
  print_constants(order);
  find_masking_divisors(order);
  if (needs_conditions(outer)) {
    // decided before the iterations: what the inputs alone decide fails the same in each
    declare_conditions();
    print_operations(outer);
    decide("true");
  } else {
    print_operations(outer);
  }
  out_.print(open);
  {
    Printer::Scope scope(out_);  // the body of a lambda passed as an argument: 6 more
    Printer::Scope more(out_);
    Printer::Scope lambda(out_);
    conditions_declared_ = false;  // the lambda's own conditions, per step
    read_leaves(inner, {inner_array}, false);
    if (needs_conditions(inner)) declare_conditions();
    print_operations(inner);
    print_outputs(target);
    out_.print("return Status::ok;\n");
  }
  out_.print(close);
}

/// `const T x = in[0];` for every leaf among `ids`; `(void)` for the arrays of `arrays`
/// (and the parameters, when `mention_unused`) that none of them reads.
void ProgramPrinter::read_leaves(const std::vector<int>& ids, const std::vector<std::string>& arrays,
                                 bool mention_unused) {
  bool uses_parameters = false;
  std::set<std::string> arrays_used;
  for (int id : ids) {
    const Node& n = program_.nodes[id];
    if (n.op != Node::Op::input) continue;
    const Leaf& source = program_.leaves[n.input_slot()];
    names_[id] = source.spelling;
    if (source.array.empty()) {
      uses_parameters = true;
      continue;
    }
    arrays_used.insert(source.array);
    out_.print("const $T$ $name$ = $array$[$i$];\n", {{"T", policy_.scalar},
                                                       {"name", source.spelling},
                                                       {"array", source.array},
                                                       {"i", std::to_string(source.index)}});
  }
  if (!mention_unused) return;
  for (const std::string& array : arrays)
    if (!arrays_used.count(array)) out_.print("(void)$a$;\n", {{"a", array}});
  if (!uses_parameters && has_parameters_) out_.print("(void)p;\n");
}

/// `using std::sqrt;` ... for the <cmath> functions the program calls, which it then calls
/// unqualified: for float and double these are std::'s; for a SIMD scalar type
/// (runtime/mechgen/simd.hpp) argument-dependent lookup finds its own overloads.
void ProgramPrinter::print_math_declarations(const std::vector<int>& order) {
  if (policy_.math_using.empty()) return;
  std::set<std::string> functions;
  for (int id : order) {
    const Node& n = program_.nodes[id];
    if (n.op == Node::Op::sqrt) functions.insert("sqrt");
    if (n.op == Node::Op::function) functions.insert(std::string(n.function().c_name));
  }
  for (const std::string& f : functions)
    out_.print("using $ns$::$f$;\n", {{"ns", f == "sqrt" ? policy_.sqrt_using : policy_.math_using}, {"f", f}});
}

/// The program's constants, pooled: `const T k0 = ...;` for those that are not a plain T(v).
void ProgramPrinter::print_constants(const std::vector<int>& order) {
  for (int id : order) {
    const Node& n = program_.nodes[id];
    if (n.op != Node::Op::constant) continue;
    const std::string spelling = spell_constant(make_literal(n.constant().exact));
    if (spelling.rfind("T(", 0) == 0) {
      names_[id] = spelling;
      continue;
    }
    names_[id] = "k" + std::to_string(constants_++);
    out_.print("const $T$ $k$ = $v$;  // $exact$\n",
               {{"T", policy_.scalar}, {"k", names_[id]}, {"v", spelling}, {"exact", n.constant().text}});
  }
}

/// One statement per operation among `ids`, each after the status check it needs.
/// `ids` reordered so that square roots go in pairs of two that neither depends on the other
/// (mechgen::sqrt_pair: one instruction for both on x86-64): the first root of a pair, and what
/// depends on it before the second, move to just after the second. A dependency order still;
/// the roots and everything else are the same operations on the same operands.
std::vector<int> ProgramPrinter::pair_square_roots(const std::vector<int>& ids) {
  std::vector<int> order = ids;
  std::set<int> paired;
  for (size_t i = 0; i < order.size(); ++i) {
    const int first = order[i];
    if (program_.nodes[first].op != Node::Op::sqrt || paired.count(first)) continue;
    std::set<int> after_first = {first};  // the first root and what depends on it, up to the second
    size_t j = i + 1;
    for (; j < order.size(); ++j) {
      const Node& n = program_.nodes[order[j]];
      bool depends = false;
      for (int a : n.args) depends = depends || after_first.count(a) > 0;
      if (depends) after_first.insert(order[j]);
      else if (n.op == Node::Op::sqrt && !paired.count(order[j])) break;
    }
    if (j == order.size()) continue;
    const int second = order[j];
    std::vector<int> reordered(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(i)), moved;
    for (size_t k = i; k < j; ++k) (after_first.count(order[k]) ? moved : reordered).push_back(order[k]);
    reordered.push_back(second);
    reordered.insert(reordered.end(), moved.begin(), moved.end());
    reordered.insert(reordered.end(), order.begin() + static_cast<std::ptrdiff_t>(j) + 1, order.end());
    order = std::move(reordered);
    paired.insert(first);
    paired.insert(second);
    root_partner_[second] = first;
  }
  return order;
}

/// `const ::mechgen::root_pair<T> roots0 = ::mechgen::sqrt_pair(ta, tb);` and the two roots.
void ProgramPrinter::print_root_pair(int first, int second) {
  const Node& a = program_.nodes[first];
  const Node& b = program_.nodes[second];
  guard(a, first);
  guard(b, second);
  const std::string pair = "roots" + std::to_string(pairs_++);
  names_[first] = "t" + std::to_string(temporaries_++);
  names_[second] = "t" + std::to_string(temporaries_++);
  out_.print("const ::mechgen::root_pair<$T$> $pair$ = ::mechgen::sqrt_pair($a$, $b$);\n"
             "const $T$ $ta$ = $pair$.first;\n"
             "const $T$ $tb$ = $pair$.second;\n",
             {{"T", policy_.scalar}, {"pair", pair}, {"a", names_.at(a.args[0])}, {"b", names_.at(b.args[0])},
              {"ta", names_[first]}, {"tb", names_[second]}});
  printed_.insert(first);
  print_ready_conditions();
}

void ProgramPrinter::print_operations(const std::vector<int>& given) {
  const std::vector<int> ids = pair_square_roots(given);
  for (int id : ids) {
    const Node& n = program_.nodes[id];
    if (printed_.count(id) && n.op == Node::Op::sqrt) continue;  // the first root of a pair, printed with the second
    printed_.insert(id);
    if (n.op == Node::Op::input || n.op == Node::Op::constant) continue;
    if (const auto partner = root_partner_.find(id); partner != root_partner_.end()) {
      print_root_pair(partner->second, id);
      continue;
    }
    if (n.op == Node::Op::solve) {
      print_solve(n, id, systems_++);
      continue;
    }
    if (n.op == Node::Op::check) {
      names_[id] = "pivot" + std::to_string(checks_++) + "_ok";
      out_.print("const bool $c$ = ::mechgen::pivot_acceptable($a$);\n",
                 {{"c", names_[id]}, {"a", entries(n, 0, n.args.size())}});
      continue;
    }
    if (n.op == Node::Op::solution) {
      names_[id] = names_.at(n.args[0]) + "[" + std::to_string(n.solution_index()) + "]";
      continue;
    }
    guard(n, id);
    names_[id] = "t" + std::to_string(temporaries_++);
    out_.print("const $T$ $t$ = $e$;\n", {{"T", policy_.scalar}, {"t", names_[id]}, {"e", expression(n)}});
    print_ready_conditions();
  }
}

/// Whether the operations among `ids` check anything besides the finiteness of the results: a
/// divisor, a function's domain, a linear solve or a conditioning check.
bool ProgramPrinter::needs_conditions(const std::vector<int>& ids) const {
  for (int id : ids) {
    const Node& n = program_.nodes[id];
    if (n.op == Node::Op::div || n.op == Node::Op::recip || n.op == Node::Op::sqrt || n.op == Node::Op::solve)
      return true;
    if (n.op == Node::Op::function && n.function().domain != Domain::all) return true;
    for (const ConditionCheck& c : program_.conditions)
      if (c.value == id || c.scale == id) return true;
  }
  return false;
}

void ProgramPrinter::declare_conditions() {
  out_.print("// Status: the checks below set these without branching; the end decides once.\n"
             "$C$ outside = false;   // an argument outside its function's domain: no assembly\n"
             "$C$ singular = false;  // a divisor zero, or a Jacobian below the conditioning threshold\n",
             {{"C", policy_.condition}});
  conditions_declared_ = true;
}

/// The conditioning checks not printed yet whose value and scale are now both in scope (those
/// of the divisors come at the divisor's guard; these are the planned eliminations').
void ProgramPrinter::print_ready_conditions(bool flush) {
  for (size_t k = 0; k < program_.conditions.size(); ++k) {
    const ConditionCheck& c = program_.conditions[k];
    if (condition_printed_[k] || !printed_.count(c.value) || !printed_.count(c.scale)) continue;
    if (divided_by_.count(c.value) && !flush) continue;  // printed at the division's guard
    condition_printed_[k] = 1;
    set_condition("singular", "::mechgen::ill_conditioned(" + names_.at(c.value) + ", " + names_.at(c.scale) + ")");
    singular_on_hot_path_ = true;
  }
}

/// `flag = either(flag, condition);`.
void ProgramPrinter::set_condition(const std::string& flag, const std::string& condition) {
  out_.print("$f$ = ::mechgen::either($f$, $c$);\n", {{"f", flag}, {"c", condition}});
}

/// Whether a division by `den` gets a status check: not by a constant, not by a planned pivot
/// (its check chooses the general solve instead), and not by a value that cannot be zero (1 +
/// Σ squares: Program::bounded_away_from_zero) unless a conditioning check asks for more.
bool ProgramPrinter::guardable_divisor(int den) const {
  if (program_.nodes[den].op == Node::Op::constant || program_.unguarded_divisors.count(den)) return false;
  if (!bounded_[den]) return true;
  for (const ConditionCheck& c : program_.conditions)
    if (c.value == den) return true;
  return false;
}

/// The guarded divisors that `node` is computed from through a division by them.
std::set<int> ProgramPrinter::divisors_feeding(int node) const {
  std::set<int> found;
  std::set<int> seen;
  std::vector<int> todo{node};
  while (!todo.empty()) {
    const int id = todo.back();
    todo.pop_back();
    if (!seen.insert(id).second) continue;
    const Node& n = program_.nodes[id];
    if ((n.op == Node::Op::div || n.op == Node::Op::recip) && guardable_divisor(n.args.back()))
      found.insert(n.args.back());
    for (int a : n.args) todo.push_back(a);
  }
  return found;
}

/// A domain check whose argument comes from a division by a divisor that may fail is masked by
/// that divisor's condition: its argument may be the division's inf or NaN, and the status is
/// then `singular`, not `outside_workspace` (as the first failing check gave it with early
/// returns). Every other domain check counts, so that outside_workspace comes first.
void ProgramPrinter::find_masking_divisors(const std::vector<int>& order) {
  for (int id : order) {
    const Node& n = program_.nodes[id];
    if ((n.op == Node::Op::div || n.op == Node::Op::recip) && guardable_divisor(n.args.back()))
      divided_by_.insert(n.args.back());
    const bool domain = n.op == Node::Op::sqrt || (n.op == Node::Op::function && n.function().domain != Domain::all);
    if (!domain) continue;
    for (int d : divisors_feeding(n.args[0])) masking_divisors_.insert(d);
  }
}

void ProgramPrinter::decide(const std::string& finite) {
  Printer statement;
  statement.print(conditions_declared_ ? policy_.decide : policy_.decide_finite, {{"finite", finite}});
  out_.print("$s$\n", {{"s", statement.text()}});
}

/// The decision (the conditions and the finiteness of every output), then `target[i] = ...;`.
void ProgramPrinter::print_outputs(const std::string& target) {
  flush_conditions();
  if (!program_.outputs.empty() || conditions_declared_)
    decide(program_.outputs.empty() ? "true" : "::mechgen::finite(" + results() + ")");
  print_writes("$target$[$i$] = $v$;\n", target);
}

/// The conditioning checks still due, before a decision (each must have been printed).
void ProgramPrinter::flush_conditions() {
  print_ready_conditions(true);
  for (size_t k = 0; k < program_.conditions.size(); ++k)
    if (!condition_printed_[k]) throw std::logic_error("a conditioning check was not printed");
}

/// "t11, t17, t25": the outputs' names.
std::string ProgramPrinter::results() const {
  std::string text;
  for (size_t i = 0; i < program_.outputs.size(); ++i) text += (i ? ", " : "") + names_.at(program_.outputs[i]);
  return text;
}

/// One statement per output, `statement` a Printer template over $target$, $i$ and $v$.
void ProgramPrinter::print_writes(const std::string& statement, const std::string& target) {
  for (size_t i = 0; i < program_.outputs.size(); ++i)
    out_.print(statement, {{"target", target}, {"i", std::to_string(i)}, {"v", names_.at(program_.outputs[i])}});
}

std::string ProgramPrinter::entries(const Node& n, std::size_t from, std::size_t count) const {
  std::string text;
  for (size_t k = 0; k < count; ++k) text += (k ? ", " : "") + names_.at(n.args[from + k]);
  return text;
}

/// Gaussian elimination with partial pivoting in place (runtime/mechgen/linear_solve.hpp).
void ProgramPrinter::print_general_solve(const Node& n, std::size_t size, const Printer::Vars& v, bool declare) {
  out_.print("std::array<$T$, $nn$> $a$ = {\n", v);
  {
    Printer::Scope scope(out_);
    Printer::Scope more(out_);
    for (size_t row = 0; row < size; ++row)
      out_.print("$entries$$end$\n", {{"entries", entries(n, row * size, size)}, {"end", row + 1 < size ? "," : "};"}});
  }
  out_.print(declare ? "std::array<$T$, $n$> $b$ = {$rhs$};\n" : "$b$ = {$rhs$};\n", v);
  // a structural branch: the solve stops at a singular pivot; the status keeps the priority of
  // the conditions so far (outside_workspace before singular before non_finite)
  out_.print("if (const Status solved = ::mechgen::solve_linear<$T$, $n$>($a$, $b$); solved != Status::ok)\n"
             "  return ::mechgen::decide(outside, ::mechgen::either(singular, solved == Status::singular), false);\n",
             v);
}

/// A linear system solved by Gaussian elimination; a planned one (sparse_elimination.hpp)
/// takes the solution of its planned elimination and falls back to that solve only when a
/// pivot fails its check.
void ProgramPrinter::print_solve(const Node& n, int id, int index) {
  const SolveArgs layout(n);
  const size_t size = layout.n;
  const std::string a = "system" + std::to_string(index), b = "solution" + std::to_string(index);
  const Printer::Vars v = {{"T", policy_.scalar},
                           {"n", std::to_string(size)},
                           {"nn", std::to_string(size * size)},
                           {"a", a},
                           {"b", b},
                           {"rhs", entries(n, layout.rhs, size)}};
  names_[id] = b;
  if (!layout.planned()) {
    print_general_solve(n, size, v, true);
    return;
  }
  out_.print("std::array<$T$, $n$> $b$ = {$x$};  // by the planned elimination\n",
             {{"T", policy_.scalar}, {"n", v.at("n")}, {"b", b}, {"x", entries(n, layout.planned_x, size)}});
  std::string checks;
  for (size_t k = layout.checks; k < layout.end; ++k) checks += (checks.empty() ? "" : " && ") + names_.at(n.args[k]);
  // MECHGEN_GENERAL_SOLVE (runtime/mechgen/linear_solve.hpp, 0 unless defined) forces the
  // general solve: for the test of this path, or for firmware that wants it always.
  out_.print(checks.empty() ? "if (MECHGEN_GENERAL_SOLVE) {\n" : "if (MECHGEN_GENERAL_SOLVE || !($checks$)) {\n",
             {{"checks", checks}});
  {
    Printer::Scope scope(out_);
    out_.print("// a planned pivot is below a tenth of its column here: the general solve\n");
    print_general_solve(n, size, v, false);
  }
  out_.print("}\n");
}

/// A status check before an operation that could produce inf or NaN: a divisor that is not a
/// constant (and not a planned pivot, which its own check covers) is zero, or below the
/// conditioning threshold when the program has a check for it (Program::conditions); the
/// argument of a root or of a function of the table whose domain is not all reals (acos,
/// log, ...) is outside it. The operation itself runs regardless (IEEE arithmetic: a NaN or an
/// inf, no trap), and the decision at the end sees the condition.
void ProgramPrinter::guard(const Node& n, int id) {
  if (n.op == Node::Op::div || n.op == Node::Op::recip) {
    const int den = n.args.back();
    if (guardable_divisor(den) && guarded_.insert(den).second) {
      std::string condition;
      for (size_t k = 0; k < program_.conditions.size(); ++k) {
        const ConditionCheck& c = program_.conditions[k];
        if (c.value != den || !printed_.count(c.scale)) continue;
        const std::string check = "::mechgen::ill_conditioned(" + names_.at(den) + ", " + names_.at(c.scale) + ")";
        condition = condition.empty() ? check : "::mechgen::either(" + condition + ", " + check + ")";
        condition_printed_[k] = 1;
      }
      if (condition.empty()) condition = names_.at(den) + " == " + policy_.scalar + "(0)";
      const bool masking = masking_divisors_.count(den) > 0;
      if (masking) {
        // named: a domain check below depends on this division. The divisor may be a parameter
        // (`p.r_p`): its spelling with every character that cannot be in a C++ name made '_'.
        std::string name = "singular_" + names_.at(den);
        for (char& c : name)
          if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) c = '_';
        out_.print("const $C$ $n$ = $c$;\n", {{"C", policy_.condition}, {"n", name}, {"c", condition}});
        divisor_condition_[den] = name;
        condition = name;
      }
      set_condition("singular", condition);
      singular_on_hot_path_ = true;
    }
  }
  Domain domain = Domain::all;
  if (n.op == Node::Op::sqrt) domain = Domain::non_negative;
  if (n.op == Node::Op::function) domain = n.function().domain;
  if (domain == Domain::all || !domain_guarded_.insert({n.args[0], domain}).second) return;
  Printer condition;
  condition.print(std::string(domain_condition(domain)), {{"x", names_.at(n.args[0])}});
  std::string masked = "!(" + condition.text() + ")", by;
  for (int d : divisors_feeding(n.args[0])) {
    const auto named = divisor_condition_.find(d);
    if (named == divisor_condition_.end()) continue;
    by = by.empty() ? named->second : "::mechgen::either(" + by + ", " + named->second + ")";
  }
  if (!by.empty()) masked = "::mechgen::but_not(" + masked + ", " + by + ")";
  if (nan_reaches_results_.count(id)) {
    deferred_domain_checks_.push_back(masked);  // printed on the cold path (print_ending)
    return;
  }
  set_condition("outside", masked);
}

/// Whether a NaN argument makes this operation's result NaN: every arithmetic operation and
/// table function but pow (pow(NaN, 0) is 1).
static bool propagates_nan(const Node& n) {
  switch (n.op) {
    case Node::Op::add:
    case Node::Op::mul:
    case Node::Op::div:
    case Node::Op::recip:
    case Node::Op::neg:
    case Node::Op::sqrt: return true;
    case Node::Op::function: return n.function().name != "pow";
    default: return false;
  }
}

/// The domain checks the hot path can leave out (compute, then decide): a root of a negative
/// number and an arcsine or arccosine outside [−1, 1] are NaN, and a NaN that reaches a result
/// through operations that keep it makes that result non-finite, which the one branch at the
/// end sees; the cold path then tests these arguments to tell outside_workspace from the
/// rest. Only in a program without linear solves: a solve's early return (a singular pivot)
/// must know `outside` already. Other domains stay on the hot path: log(0) is −inf and pow of
/// a negative base can be finite.
void ProgramPrinter::find_deferrable_checks(const std::vector<int>& order) {
  for (int id : order)
    if (program_.nodes[id].op == Node::Op::solve) return;
  std::vector<char> reaches(program_.nodes.size(), 0);
  for (int out : program_.outputs) reaches[out] = 1;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const Node& n = program_.nodes[*it];
    if (!reaches[*it] || !propagates_nan(n)) continue;
    for (int a : n.args) reaches[a] = 1;
  }
  for (int id : order) {
    const Node& n = program_.nodes[id];
    const bool nan_outside = n.op == Node::Op::sqrt ||
                             (n.op == Node::Op::function && n.function().domain == Domain::unit_interval);
    if (nan_outside && reaches[id]) nan_reaches_results_.insert(id);
  }
}

/// The end of a kernel (compute, then decide): one branch on the hot path, taken when every
/// condition kept so far is clear and the results are finite; it writes the results. The cold
/// path tests the deferred domain checks and works out the status in priority order
/// (outside_workspace, singular, non_finite); a result is written only where the status is ok
/// (for a SIMD scalar, the lanes that are).
void ProgramPrinter::print_ending(const std::string& target) {
  flush_conditions();
  const Printer::Vars t = {{"T", policy_.scalar}};
  if (program_.outputs.empty()) {
    if (conditions_declared_) decide("true");
    out_.print("return ::mechgen::status_ok<$T$>();\n", t);
    return;
  }
  const std::string finite = "::mechgen::finite(" + results() + ")";
  std::string hot = finite;
  if (singular_on_hot_path_) hot = "::mechgen::but_not(" + hot + ", singular)";
  out_.print("if (MECHGEN_LIKELY(::mechgen::all($hot$))) {\n", {{"hot", hot}});
  {
    Printer::Scope scope(out_);
    print_writes("$target$[$i$] = $v$;\n", target);
    out_.print("return ::mechgen::status_ok<$T$>();\n", t);
  }
  out_.print("}\n");
  if (!deferred_domain_checks_.empty())
    out_.print("// not ok: the domain checks left off the hot path (their NaN reached the results)\n");
  for (const std::string& check : deferred_domain_checks_) set_condition("outside", check);
  out_.print(conditions_declared_
                 ? "const ::mechgen::status_of<$T$> status = ::mechgen::decide(outside, singular, $finite$);\n"
                 : "const ::mechgen::status_of<$T$> status = ::mechgen::decide($finite$);\n",
             {{"T", policy_.scalar}, {"finite", finite}});
  print_writes("::mechgen::store_if_ok(status, $target$[$i$], $v$);\n", target);
  out_.print("return status;\n");
}

std::string ProgramPrinter::expression(const Node& n) const {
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
    case Node::Op::recip: return policy_.scalar + "(1) / " + arg(0);
    case Node::Op::neg: return "-" + arg(0);
    case Node::Op::sqrt: return policy_.math_prefix + "sqrt(" + arg(0) + ")";
    case Node::Op::function: {
      std::string s = policy_.math_prefix + std::string(n.function().c_name) + "(";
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

}  // namespace mechgen
