// split_at_parameters (parameter_split.hpp).
#include "compile/parameter_split.hpp"

#include <map>

namespace mechgen {

namespace {

/// The nodes of `from` marked in `keep`, in `order` (arguments first), with their arguments
/// renumbered; the nodes in `as_leaf` (a subset of `keep`) become input nodes of the given slots.
Program copy_nodes(const Program& from, const std::vector<int>& order, const std::vector<char>& keep,
                   const std::map<int, int>& as_leaf, std::vector<int>& new_id) {
  Program to;
  new_id.assign(from.nodes.size(), -1);
  for (int id : order) {
    if (!keep[id]) continue;
    const Node& original = from.nodes[id];
    Node node;
    if (const auto leaf = as_leaf.find(id); leaf != as_leaf.end()) {
      node.op = Node::Op::input;
      node.data = InputRef{leaf->second};
    } else {
      node = original;
      for (int& a : node.args) a = new_id[a];
    }
    node.shape = original.shape;
    new_id[id] = static_cast<int>(to.nodes.size());
    to.nodes.push_back(std::move(node));
  }
  return to;
}

/// Marks what `roots` need, walking from each marked node to its arguments unless `stop` says
/// the node is reached but not entered.
std::vector<char> needed_from(const Program& program, const std::vector<int>& roots, const std::vector<char>& stop) {
  std::vector<char> needed(program.nodes.size(), 0);
  std::vector<int> pending = roots;
  while (!pending.empty()) {
    const int id = pending.back();
    pending.pop_back();
    if (id < 0 || needed[id]) continue;
    needed[id] = 1;
    if (stop[id]) continue;
    for (int a : program.nodes[id].args) pending.push_back(a);
  }
  return needed;
}

}  // namespace

ParameterSplit split_at_parameters(const Program& program, const std::string& array, int first) {
  const size_t n = program.nodes.size();
  const std::vector<int> order = program.schedule();  // arguments before their users
  // the divisions by a planned pivot (unguarded: their check sends the kernel to the general solve)
  std::vector<char> by_pivot(n, 0);
  for (size_t id = 0; id < n; ++id) {
    const Node& node = program.nodes[id];
    if ((node.op == Node::Op::div || node.op == Node::Op::recip) && program.unguarded_divisors.count(node.args.back()))
      by_pivot[id] = 1;
  }
  std::vector<char> hoisted(n, 0), constant(n, 0);
  for (int id : order) {
    const Node& node = program.nodes[id];
    switch (node.op) {
      case Node::Op::constant: constant[id] = 1; break;
      case Node::Op::input: hoisted[id] = program.leaves[node.input_slot()].invariant; break;
      case Node::Op::solve:
      case Node::Op::solution:
      case Node::Op::check: break;
      default: {
        bool parameters_only = !by_pivot[id], any_parameter = false, constants_only = true;
        for (int a : node.args) {
          parameters_only = parameters_only && (hoisted[a] || constant[a]);
          any_parameter = any_parameter || hoisted[a];
          constants_only = constants_only && constant[a];
        }
        hoisted[id] = parameters_only && any_parameter;
        constant[id] = constants_only && !by_pivot[id];
      }
    }
  }
  // the conditions on hoisted values alone are the preparation's; the others stay
  std::vector<ConditionCheck> prepare_conditions, kernel_conditions;
  for (const ConditionCheck& c : program.conditions)
    (hoisted[c.value] && hoisted[c.scale] ? prepare_conditions : kernel_conditions).push_back(c);

  // what the kernel still computes, stopping at hoisted nodes: those it reaches are prepared
  std::vector<int> kernel_roots = program.outputs;
  for (const ConditionCheck& c : kernel_conditions) kernel_roots.push_back(c.value), kernel_roots.push_back(c.scale);
  const std::vector<char> in_kernel = needed_from(program, kernel_roots, hoisted);
  std::vector<int> prepared;
  for (int id : order)
    if (in_kernel[id] && hoisted[id]) prepared.push_back(id);

  ParameterSplit split;
  std::vector<int> new_id;
  {
    std::vector<int> roots = prepared;
    for (const ConditionCheck& c : prepare_conditions) roots.push_back(c.value), roots.push_back(c.scale);
    const std::vector<char> keep = needed_from(program, roots, std::vector<char>(n, 0));
    split.prepare = copy_nodes(program, order, keep, {}, new_id);
    split.prepare.leaves = program.leaves;
    for (int id : prepared) split.prepare.outputs.push_back(new_id[id]);
    for (const ConditionCheck& c : prepare_conditions)
      split.prepare.conditions.push_back({new_id[c.value], new_id[c.scale]});
  }
  {
    const std::vector<KnownSign> signs = program.signs();
    split.kernel.leaves = program.leaves;
    std::map<int, int> as_leaf;
    for (size_t i = 0; i < prepared.size(); ++i) {
      const int index = first + static_cast<int>(i);
      Leaf leaf;
      leaf.spelling = "prepared" + std::to_string(index);
      leaf.symbol = GiNaC::symbol(leaf.spelling);
      leaf.invariant = true;
      leaf.array = array;
      leaf.index = index;
      leaf.sign = signs[prepared[i]];
      as_leaf[prepared[i]] = static_cast<int>(split.kernel.leaves.size());
      split.kernel.leaves.push_back(leaf);
    }
    Program kernel = copy_nodes(program, order, in_kernel, as_leaf, new_id);
    kernel.leaves = std::move(split.kernel.leaves);
    for (int out : program.outputs) kernel.outputs.push_back(new_id[out]);
    for (const ConditionCheck& c : kernel_conditions) kernel.conditions.push_back({new_id[c.value], new_id[c.scale]});
    for (int d : program.unguarded_divisors)
      if (new_id[d] >= 0) kernel.unguarded_divisors.insert(new_id[d]);
    split.kernel = std::move(kernel);
  }
  return split;
}

}  // namespace mechgen
