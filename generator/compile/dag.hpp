// The optimiser's hash-consed node store: identical operations on identical arguments are one
// node, and sums and products are built in canonical forms (signs lifted, monic, common
// factors pulled out) so that equal subexpressions meet.
//
// Input: the leaves of a kernel, then operations asked for by the lowering (lowering.hpp)
// and the sharing passes (sharing.hpp). Output: the Program (program.hpp) of the nodes made.
#pragma once

#include "compile/program.hpp"

#include <ginac/ginac.h>

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace mechgen {

/// A canonical spelling of an expression, independent of GiNaC's term order. GiNaC orders
/// sums and products by hash values that depend on memory addresses (ASLR), so traversing
/// its operands as stored would make the generated files differ from run to run.
class CanonicalOrder {
 public:
  const std::string& key(const GiNaC::ex& e);
  /// The operands of a sum or a product in canonical order.
  std::vector<GiNaC::ex> operands(const GiNaC::ex& e);

 private:
  std::map<GiNaC::ex, std::string, GiNaC::ex_is_less> keys_;
};

/// A node times an exact, symbol-free scale: the value is scale · node (node −1 means 1).
/// Keeping numeric factors out of the nodes makes the DAG independent of the form GiNaC
/// happened to choose (¼(2x + a)² and (x + a/2)² are one node), and lets them cancel.
struct Ref {
  int node = -1;
  GiNaC::ex scale = 1;
};

class Dag {
 public:
  /// One input node per leaf, in slot order.
  explicit Dag(const std::vector<Leaf>& leaves);

  /// The node for an operation, reusing an identical one when it exists.
  int intern(Node n);
  int constant(const GiNaC::ex& value);
  int unary(Node::Op op, int arg);
  /// A node computing scale · node.
  int materialise(Ref r);
  /// An n-ary sum of scaled terms, made monic: its first term (by node) has scale 1.
  Ref make_sum(const std::vector<Ref>& terms);
  /// An n-ary product of nodes (−1 entries, the unit, are dropped); −1 when empty.
  int make_product(std::vector<int> factors);
  /// base^exponent for a positive integer exponent, by squaring (x³ = x²·x, x⁴ = (x²)²).
  int power(int base, long exponent);

  const Node& node(int id) const { return program_.nodes[id]; }
  std::uint64_t shape(int id) const { return id < 0 ? 0 : program_.nodes[id].shape; }
  /// Whether a node depends on parameters and constants only.
  bool invariant(int id) const { return invariant_.count(id) > 0; }
  CanonicalOrder& order() { return order_; }
  /// The program being built (the sharing passes rewrite its nodes in place).
  Program& program() { return program_; }
  Program release() { return std::move(program_); }

  static bool is_negative(const GiNaC::ex& c);
  static bool is_one(const GiNaC::ex& c);
  /// A constant as it is, or 0 when it is a sum that cancels (dag.cpp: the zeros GiNaC misses).
  static GiNaC::ex zero_if_cancelled(const GiNaC::ex& c);

 private:
  /// Hash-consing key: the operation, its arguments and signs, and its data as hashed.
  using Key = std::tuple<int, std::vector<int>, std::vector<bool>, std::string>;

  int add_node(Node n);
  std::uint64_t shape_of(const Node& n) const;
  int flipped(int id);
  std::map<int, GiNaC::ex> open_cancelling_sums(std::map<int, GiNaC::ex> merged) const;
  Ref unscaled(int id) const;
  std::vector<int> factors_of(int id) const;
  std::vector<std::pair<int, bool>> factor_common(std::vector<std::pair<int, bool>> terms);

  Program program_;
  CanonicalOrder order_;
  std::map<Key, int> interned_;
  std::set<int> invariant_;
};

/// The text a node's data contributes to its shape and its hash-consing key: an input's
/// spelling, a function's name, a constant's exact text, a solve's size (with " static
/// pivots" when planned), a solution's index; empty for the other operations.
std::string data_text(const Node& n, const std::vector<Leaf>& leaves);

}  // namespace mechgen
