// The sharing passes over a lowered DAG (sharing.hpp): pairs of arguments common to several
// sums or products, and one reciprocal per divisor used more than once.
#include "sharing.hpp"

#include <algorithm>
#include <map>
#include <tuple>

namespace mechgen {

/// Argument-set intersection (as SymPy's opt_cse does, pair by pair): a pair of arguments
/// that several sums (or products) share is computed once. GiNaC's own hash-consing only
/// finds identical subtrees; a + b + c and a + b + d share a + b only after this pass.
/// Greedy: the pair in most nodes first; for sums the relative sign of the pair matters
/// (a + b vs a − b), and a sum may hold it negated.
void share_pairs(Dag& dag, Node::Op op) {
  Program& program = dag.program();
  const auto shape = [&](int id) { return dag.shape(id); };
  for (int round = 0; round < 100000; ++round) {
    // (first, second, opposite signs) → the nodes holding that pair
    std::map<std::tuple<int, int, bool>, std::vector<int>> holders;
    const std::vector<int> order = program.schedule();
    for (int id : order) {
      const Node& n = program.nodes[id];
      if (n.op != op) continue;
      for (size_t i = 0; i < n.args.size(); ++i)
        for (size_t j = i + 1; j < n.args.size(); ++j) {
          if (n.args[i] == n.args[j]) continue;
          const bool opposite = op == Node::Op::add && n.negated[i] != n.negated[j];
          const bool ordered = shape(n.args[i]) < shape(n.args[j]);
          const auto key = ordered ? std::make_tuple(n.args[i], n.args[j], opposite)
                                   : std::make_tuple(n.args[j], n.args[i], opposite);
          std::vector<int>& list = holders[key];
          if (list.empty() || list.back() != id) list.push_back(id);
        }
    }
    // the pair that saves most: each holder of three or more arguments saves one operation;
    // a holder that is exactly the pair serves as the shared node
    int best_saving = 0;
    std::tuple<int, int, bool> best{};
    int best_existing = -1;
    for (const auto& [key, list] : holders) {
      int larger = 0, existing = -1;
      for (int id : list) {
        if (program.nodes[id].args.size() > 2) ++larger;
        else existing = id;
      }
      const int saving = larger - (existing < 0 ? 1 : 0);
      // ties go to the pair of smallest shapes: the same choice in every run
      const auto rank = [&](const std::tuple<int, int, bool>& k) {
        return std::make_tuple(shape(std::get<0>(k)), shape(std::get<1>(k)), std::get<2>(k));
      };
      if (saving > best_saving || (saving == best_saving && saving > 0 && rank(key) < rank(best)))
        best_saving = saving, best = key, best_existing = existing;
    }
    if (best_saving <= 0) return;
    const auto [a, b, opposite] = best;
    (void)opposite;
    const std::vector<int> holding = holders[best];
    auto sign_in = [&](int id, int arg) {
      const Node& n = program.nodes[id];
      return op == Node::Op::add && n.negated[std::find(n.args.begin(), n.args.end(), arg) - n.args.begin()];
    };
    int shared = best_existing;
    if (shared < 0) {
      // oriented as the first holder has it (a − b stays a − b; −a − b becomes −(a + b)),
      // so that no holder is left with only subtracted terms
      int first = -1;
      for (int id : holding)
        if (program.nodes[id].args.size() > 2 && first < 0) first = id;
      const bool na = sign_in(first, a), nb = sign_in(first, b);
      Node pair;
      pair.op = op;
      pair.args.push_back(a);  // (push_back: GCC 12 warns falsely on assigning a list here)
      pair.args.push_back(b);
      if (op == Node::Op::add) {
        pair.negated.push_back(na && nb ? false : na);
        pair.negated.push_back(na && nb ? false : nb);
      }
      shared = dag.intern(pair);
    }
    const bool shared_a = sign_in(shared, a);  // the holder has +shared when its a has this sign
    for (int id : holding) {
      if (id == shared) continue;
      Node& n = program.nodes[id];
      if (n.args.size() <= 2) continue;
      const size_t ia = std::find(n.args.begin(), n.args.end(), a) - n.args.begin();
      const size_t ib = std::find(n.args.begin(), n.args.end(), b) - n.args.begin();
      const bool subtract = op == Node::Op::add && n.negated[ia] != shared_a;
      std::vector<int> args;
      std::vector<bool> negated;
      for (size_t k = 0; k < n.args.size(); ++k) {
        if (k == ia || k == ib) continue;
        args.push_back(n.args[k]);
        if (op == Node::Op::add) negated.push_back(n.negated[k]);
      }
      args.push_back(shared);
      if (op == Node::Op::add) negated.push_back(subtract);
      n.args = args;
      if (op == Node::Op::add) n.negated.swap(negated);
    }
  }
}

/// Replaces divisions by a divisor used more than once with one reciprocal and products.
void share_reciprocals(Dag& dag) {
  Program& program = dag.program();
  std::map<int, int> uses;
  for (int id : program.schedule()) {
    const Node& n = program.nodes[id];
    if (n.op == Node::Op::div) ++uses[n.args[1]];
    if (n.op == Node::Op::recip) ++uses[n.args[0]];
  }
  std::map<int, int> reciprocal;
  for (const auto& [den, count] : uses) {
    if (count < 2) continue;
    Node r;
    r.op = Node::Op::recip;
    r.args = {den};
    reciprocal[den] = dag.intern(r);
  }
  for (Node& n : program.nodes) {
    if (n.op != Node::Op::div || !reciprocal.count(n.args[1])) continue;
    n.op = Node::Op::mul;
    n.args = {n.args[0], reciprocal.at(n.args[1])};
  }
}

}  // namespace mechgen
