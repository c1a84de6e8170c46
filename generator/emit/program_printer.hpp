// Prints one optimised Program as the statements of a function body, for a target described
// by a PrintingPolicy: how the scalar type, the math functions, a status condition and the
// decision at the end are spelled. The C++ templates use the default policy; another target (a batch kernel with
// masks, another language) supplies its own.
#pragma once

#include "model/functions.hpp"
#include "compile/optimiser.hpp"
#include "emit/printer.hpp"

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace mechgen {

/// How a kernel decides its status (docs/architecture.md, "How a kernel decides its status"):
/// the checks do not branch; each one sets a condition, `outside` (an argument outside its
/// function's domain) or `singular` (a divisor zero or ill-conditioned), and the kernel
/// decides once, at the end, with the finiteness of its results.
struct PrintingPolicy {
  std::string scalar = "T";             ///< the scalar type of every temporary
  std::string math_prefix;              ///< before every <cmath> function's name
  /// The namespace of a `using ns::f;` for each <cmath> function the program calls (none when
  /// empty): the calls are then unqualified, and a SIMD scalar type's overloads are found by
  /// argument-dependent lookup (runtime/mechgen/simd.hpp).
  std::string math_using = "std";
  /// The same for sqrt: mechgen's, which never sets errno (mechgen/scalar.hpp).
  std::string sqrt_using = "::mechgen";
  /// The type of a condition (a bool per state; a mask for a SIMD scalar).
  std::string condition = "::mechgen::condition<T>";
  /// The decision at the end, a Printer template with $finite$ (a condition: the results are
  /// finite); it leaves the outputs untouched unless every condition is clear.
  std::string decide =
      "if (const Status status = ::mechgen::decide(outside, singular, $finite$); status != Status::ok) return status;";
  /// The same for a program without domain or divisor checks.
  std::string decide_finite = "if (!$finite$) return ::mechgen::Status::non_finite;";
};

class ProgramPrinter {
 public:
  ProgramPrinter(Printer& printer, const Program& program, PrintingPolicy policy = {});

  /// The arrays the leaves are read from ("in", "u"), and whether a Params `p` is in scope.
  void declare_arrays(std::vector<std::string> arrays, bool has_parameters);

  /// Writes the results into `target[i]` and returns the status (the whole end of a body).
  void print(const std::string& target);

  /// The same around a loop: what does not depend on the leaves read from `inner_array` is
  /// printed first, once; then `open`, everything else inside it up to the outputs and
  /// `return Status::ok;`, then `close`. (The Newton step: what the inputs alone decide, such
  /// as the sines of the actuated joints, is not repeated every iteration.)
  void print_split(const std::string& target, const std::string& inner_array, const std::string& open,
                   const std::string& close);

 private:
  void read_leaves(const std::vector<int>& ids, const std::vector<std::string>& arrays, bool mention_unused = true);
  void print_math_declarations(const std::vector<int>& order);
  void print_constants(const std::vector<int>& order);
  void print_operations(const std::vector<int>& ids);
  std::vector<int> pair_square_roots(const std::vector<int>& ids);
  void print_root_pair(int first, int second);
  void print_outputs(const std::string& target);
  void print_ending(const std::string& target);
  void flush_conditions();
  std::string results() const;
  void print_writes(const std::string& statement, const std::string& target);
  void find_deferrable_checks(const std::vector<int>& order);
  void print_solve(const Node& n, int id, int index);
  void print_general_solve(const Node& n, std::size_t size, const Printer::Vars& v, bool declare);
  void guard(const Node& n, int id);
  bool needs_conditions(const std::vector<int>& ids) const;
  std::set<int> divisors_feeding(int node) const;
  void find_masking_divisors(const std::vector<int>& order);
  bool guardable_divisor(int den) const;
  void declare_conditions();
  void print_ready_conditions(bool flush = false);
  void set_condition(const std::string& flag, const std::string& condition);
  void decide(const std::string& finite);
  std::string entries(const Node& n, std::size_t from, std::size_t count) const;
  std::string expression(const Node& n) const;

  Printer& out_;
  const Program& program_;
  PrintingPolicy policy_;
  std::map<int, std::string> names_;
  std::set<int> guarded_;                            ///< divisors checked already
  std::set<std::pair<int, Domain>> domain_guarded_;  ///< arguments checked already
  std::set<int> printed_;                            ///< nodes with a name in scope
  std::vector<char> condition_printed_;              ///< per Program::conditions entry
  std::vector<char> bounded_;                        ///< Program::bounded_away_from_zero()
  bool conditions_declared_ = false;  ///< `outside` and `singular` exist in this scope
  /// Divisors whose failure a later domain check depends on (through a division by them):
  /// their condition gets a name, singular_<divisor>, that masks that domain check.
  std::set<int> masking_divisors_;
  std::set<int> divided_by_;  ///< the guarded divisors of the program's divisions
  std::map<int, std::string> divisor_condition_;  ///< divisor → the name of its condition, once printed
  /// Roots and arcs whose NaN outside their domain reaches a result (find_deferrable_checks):
  /// their domain checks go to the cold path, in this order.
  std::set<int> nan_reaches_results_;
  std::vector<std::string> deferred_domain_checks_;
  bool singular_on_hot_path_ = false;  ///< a `singular` condition is set before the end
  std::vector<std::string> declared_arrays_;
  bool has_parameters_ = false;
  /// Square roots printed as one pair (pair_square_roots): the second root of each pair → the
  /// first, which is printed with it.
  std::map<int, int> root_partner_;
  int constants_ = 0, temporaries_ = 0, systems_ = 0, checks_ = 0, pairs_ = 0;  ///< for k0, t0, roots0, ...
};

}  // namespace mechgen
