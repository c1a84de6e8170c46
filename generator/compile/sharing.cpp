// The sharing passes over a lowered DAG (sharing.hpp): pairs of arguments common to several
// sums or products, and one reciprocal per divisor used more than once.
#include "compile/sharing.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace mechgen {

namespace {

/// A pair of arguments: (first, second by shape, whether a sum holds them with opposite signs).
using Pair = std::tuple<int, int, bool>;

/// The scheduled nodes of `op` holding each pair, in schedule order, and what they cost:
/// the operations share_pairs can still save, Σ (arguments − 1).
struct Holders {
  std::map<Pair, std::vector<int>> of;
  long cost = 0;
};

Holders collect_holders(const Dag& dag, const Program& program, Node::Op op) {
  Holders h;
  for (int id : program.schedule()) {
    const Node& n = program.nodes[id];
    if (n.op != op) continue;
    h.cost += static_cast<long>(n.args.size()) - 1;
    for (size_t i = 0; i < n.args.size(); ++i)
      for (size_t j = i + 1; j < n.args.size(); ++j) {
        if (n.args[i] == n.args[j]) continue;
        const bool opposite = op == Node::Op::add && n.negated[i] != n.negated[j];
        const bool ordered = dag.shape(n.args[i]) < dag.shape(n.args[j]);
        const Pair key = ordered ? Pair(n.args[i], n.args[j], opposite) : Pair(n.args[j], n.args[i], opposite);
        std::vector<int>& list = h.of[key];
        if (list.empty() || list.back() != id) list.push_back(id);
      }
  }
  return h;
}

/// The pair that saves most, and the node that already is exactly that pair (−1: none).
/// Each holder of three or more arguments saves one operation; a holder that is exactly the
/// pair serves as the shared node, otherwise making it costs one.
struct Choice {
  int saving = 0;
  Pair pair{};
  int existing = -1;
};

Choice choose_pair(const Dag& dag, const Program& program, const Holders& holders) {
  Choice best;
  // ties go to the pair of smallest shapes: the same choice in every run
  const auto rank = [&](const Pair& k) {
    return std::make_tuple(dag.shape(std::get<0>(k)), dag.shape(std::get<1>(k)), std::get<2>(k));
  };
  for (const auto& [key, list] : holders.of) {
    int larger = 0, existing = -1;
    for (int id : list) {
      if (program.nodes[id].args.size() > 2) ++larger;
      else existing = id;
    }
    const int saving = larger - (existing < 0 ? 1 : 0);
    if (saving > best.saving || (saving == best.saving && saving > 0 && rank(key) < rank(best.pair)))
      best = {saving, key, existing};
  }
  return best;
}

/// Whether `arg` is subtracted in node `id` (never, in a product).
bool subtracted_in(const Program& program, Node::Op op, int id, int arg) {
  const Node& n = program.nodes[id];
  return op == Node::Op::add && n.negated[std::find(n.args.begin(), n.args.end(), arg) - n.args.begin()];
}

/// The node of the chosen pair: the existing one, or a new one oriented as the first larger
/// holder has it (a − b stays a − b; −a − b becomes −(a + b)), so that no holder is left with
/// only subtracted terms.
int shared_node(Dag& dag, Node::Op op, const Choice& choice, const std::vector<int>& holding) {
  if (choice.existing >= 0) return choice.existing;
  const Program& program = dag.program();
  const auto [a, b, opposite] = choice.pair;
  (void)opposite;
  int first = -1;
  for (int id : holding)
    if (program.nodes[id].args.size() > 2 && first < 0) first = id;
  const bool na = subtracted_in(program, op, first, a), nb = subtracted_in(program, op, first, b);
  Node pair;
  pair.op = op;
  pair.args.push_back(a);  // (push_back: GCC 12 warns falsely on assigning a list here)
  pair.args.push_back(b);
  if (op == Node::Op::add) {
    pair.negated.push_back(na && nb ? false : na);
    pair.negated.push_back(na && nb ? false : nb);
  }
  return dag.intern(pair);
}

/// Every larger holder of the pair (a, b) gets `shared` in their place, with the sign that
/// keeps its value.
void rewrite_holders(Program& program, Node::Op op, int a, int b, int shared, const std::vector<int>& holding) {
  const bool shared_a = subtracted_in(program, op, shared, a);  // +shared where a has this sign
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

}  // namespace

/// Argument-set intersection (as SymPy's opt_cse does, pair by pair): a pair of arguments
/// that several sums (or products) share is computed once. GiNaC's own hash-consing only
/// finds identical subtrees; a + b + c and a + b + d share a + b only after this pass.
/// Greedy: the pair in most nodes first; for sums the relative sign of the pair matters
/// (a + b vs a − b), and a sum may hold it negated.
///
/// It terminates by construction: a round runs only when its pair saves at least one
/// operation, so the cost of the scheduled nodes (Holders::cost, never negative) falls every
/// round; the rounds are at most the cost of the lowered program. (Each round schedules again:
/// the order of the holders decides the orientation of a new pair and the node reused, and
/// only a fresh schedule gives the order the committed kernels were generated with.)
void share_pairs(Dag& dag, Node::Op op) {
  Program& program = dag.program();
  for (long previous_cost = -1;;) {
    const Holders holders = collect_holders(dag, program, op);
    if (previous_cost >= 0 && holders.cost >= previous_cost)
      throw std::logic_error("share_pairs: a round saved nothing");  // the argument above broke
    previous_cost = holders.cost;
    const Choice choice = choose_pair(dag, program, holders);
    if (choice.saving <= 0) return;
    const std::vector<int>& holding = holders.of.at(choice.pair);
    const int shared = shared_node(dag, op, choice, holding);
    rewrite_holders(program, op, std::get<0>(choice.pair), std::get<1>(choice.pair), shared, holding);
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
