// The Reader's document and top-level sections: one YAML document within the limits, its
// structure (keys, node count), the names it declares, and read(), which reads the sections
// in order (symbols, geometry, options, kinematics settings) into a Model.
#include "load/internal.hpp"
#include "load/reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <sstream>

namespace mechgen::load_detail {

namespace {

bool names_one_of(const std::vector<Coordinate>& coordinates, const std::string& name) {
  for (const Coordinate& c : coordinates)
    if (c.name == name) return true;
  return false;
}

}  // namespace

using GiNaC::numeric;

void Reader::check_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                        const std::string& context) const {
  if (!map.IsMap()) fail(map, context + " must be a mapping");
  for (const auto& entry : map) {
    const std::string key = entry.first.Scalar();
    if (!allowed.count(key)) fail(entry.first, "unknown key in " + context, key);
  }
}

void Reader::check_count(const YAML::Node& collection, size_t limit, const std::string& what) const {
  if (collection.size() > limit)
    fail(collection, "too many " + what + " (" + std::to_string(collection.size()) + "; at most " +
                         std::to_string(limit) + ")");
}

/// Every mapping's keys are plain scalars, none twice; the whole document has at most
/// limits::yaml_nodes nodes (an alias counts as often as it is used). No recursion.
void Reader::check_structure(const YAML::Node& root) const {
  std::vector<YAML::Node> stack{root};
  size_t count = 0;
  while (!stack.empty()) {
    const YAML::Node node = stack.back();
    stack.pop_back();
    if (++count > limits::yaml_nodes)
      fail(node, "a model file has at most " + std::to_string(limits::yaml_nodes) +
                     " YAML nodes (an alias counts each time it is used)");
    if (node.IsSequence()) {
      for (const YAML::Node& item : node) stack.push_back(item);
    } else if (node.IsMap()) {
      std::set<std::string> keys;
      for (const auto& entry : node) {
        if (!entry.first.IsScalar() || entry.first.Scalar().empty())
          fail(entry.first, "a key must be a non-empty plain name");
        if (!keys.insert(entry.first.Scalar()).second)
          fail(entry.first, "duplicate key", entry.first.Scalar());
        stack.push_back(entry.second);
      }
    }
  }
}

/// The name of a frame, point, body, group or Jacobian: a C identifier of bounded length.
std::string Reader::plain_name(const YAML::Node& node, const std::string& what) const {
  const std::string name = scalar(node, what);
  if (name.size() > limits::name_chars)
    fail(node, "a name has at most " + std::to_string(limits::name_chars) + " characters", name);
  if (!is_identifier(name)) fail(node, "a name must be a C identifier (a letter, then letters, digits, _)", name);
  return name;
}

void Reader::declare(const YAML::Node& node, const std::string& name, const ex& value) {
  const std::string reason = reserved_name_reason(name);
  if (!reason.empty()) fail(node, reason, name);
  if (!names_.insert(name).second) fail(node, "duplicate name", name);
  symbols_[name] = value;
  declared_at_[name] = at(node);
}

namespace {

/// Notes where a document starts, and nothing else (read_document() looks for a second one).
struct FirstMark : YAML::EventHandler {
  YAML::Mark mark;
  bool seen = false;
  void OnDocumentStart(const YAML::Mark& m) override { mark = m, seen = true; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

/// The file's one YAML document, within limits::file_bytes.
YAML::Node Reader::read_document() const {
  if (text_.size() > limits::file_bytes)
    throw ModelError({path_, 1, 1}, "a model file has at most " + std::to_string(limits::file_bytes) + " bytes", "");
  // One document. Not YAML::LoadAll: yaml-cpp 0.7's loop over documents never ends on some
  // malformed input (tests/models/hostile/fuzz_loadall_loop.yaml); a parser that looks at
  // most at a second document does.
  YAML::Node root;
  try {
    root = YAML::Load(text_);
    std::istringstream stream(text_);
    YAML::Parser parser(stream);
    FirstMark first, second;
    if (parser.HandleNextDocument(first) && parser.HandleNextDocument(second)) {
      SourceLocation where{path_, second.mark.line + 1, second.mark.column + 1};
      if (where.line < 1) where = {path_, 1, 1};
      throw ModelError(where, "a model file holds one YAML document, not more", "");
    }
  } catch (const YAML::Exception& error) {
    throw ModelError({path_, std::max(error.mark.line, 0) + 1, std::max(error.mark.column, 0) + 1},
                     "YAML syntax: " + error.msg, "");
  }
  return root;
}

Model Reader::read() {
  YAML::Node root = read_document();
  if (!root.IsMap()) throw ModelError({path_, 1, 1}, "a model file is a YAML mapping", "");
  check_structure(root);
  check_keys(root,
             {"name", "description", "parameters", "coordinates", "definitions", "frames", "points",
              "constraints", "link_model", "bodies", "gravity", "jacobians", "inverse_kinematics",
              "forward_kinematics", "references", "sensitivities"},
             "the model");
  symbols_["pi"] = GiNaC::Pi;

  Model model;
  model.file = path_;
  model.file_content = text_;
  model.name = scalar(required(root, "name", "the model"), "model name");
  if (const std::string reason = model_name_reason(model.name); !reason.empty())
    fail(root["name"], reason, model.name);
  if (root["description"]) model.description = scalar(root["description"], "description");
  if (root["references"]) read_references(root["references"], model);

  read_symbols(root, model);
  read_geometry(root, model);
  read_options(root, model);
  read_kinematics_settings(root, model);
  if (root["sensitivities"]) read_sensitivities(root["sensitivities"], model);
  return model;
}

/// Parameters, coordinates and definitions: the names expressions may use.
void Reader::read_symbols(YAML::Node& root, Model& model) {
  read_parameters(required(root, "parameters", "the model"), model);
  const YAML::Node coordinates = required(root, "coordinates", "the model");
  check_keys(coordinates, {"actuated", "dependent"}, "'coordinates'");
  const YAML::Node actuated = required(coordinates, "actuated", "'coordinates'");
  if (actuated.IsSequence()) check_count(actuated, limits::actuated, "actuated coordinates");
  read_coordinates(actuated, model.actuated);
  // a structure without an actuated coordinate does not move: nothing to drive, no kernel means anything
  if (model.actuated.empty()) fail(actuated, "a mechanism needs at least one actuated coordinate");
  const YAML::Node dependent = required(coordinates, "dependent", "'coordinates'");
  if (dependent.IsSequence()) check_count(dependent, limits::dependent, "dependent coordinates");
  read_coordinates(dependent, model.dependent);
  if (root["definitions"]) read_definitions(root["definitions"]);
  // the kernels name a coordinate's rates <name>_d and <name>_dd
  for (const std::vector<Coordinate>* list : {&model.actuated, &model.dependent})
    for (const Coordinate& c : *list)
      for (const char* suffix : {"_d", "_dd"})
        if (const auto it = declared_at_.find(c.name + suffix); it != declared_at_.end())
          throw ModelError(it->second, "this name is the rate of coordinate '" + c.name + "' in the kernels",
                           it->first);
}

/// Frames, points and constraints: the closure equations, one per dependent coordinate.
void Reader::read_geometry(YAML::Node& root, Model& model) {
  if (root["frames"]) read_frames(root["frames"], model);
  read_points(required(root, "points", "the model"), model);
  const YAML::Node constraints = required(root, "constraints", "the model");
  read_constraints(constraints, model);
  if (model.closure_equations() != model.dependent.size())
    fail(constraints, "the number of closure equations (" + std::to_string(model.closure_equations()) +
                          ") must equal the number of dependent coordinates (" +
                          std::to_string(model.dependent.size()) + ")");
  check_closure_depends(model);
}

/// The link model, the bodies, gravity and the Jacobians' names.
void Reader::read_options(YAML::Node& root, Model& model) {
  if (root["link_model"]) {
    link_model_ = scalar(root["link_model"], "link_model");
    if (link_model_ != "lumped" && link_model_ != "uniform")
      fail(root["link_model"], "link_model is 'lumped' or 'uniform'", link_model_);
  }
  if (root["bodies"]) {
    read_bodies(root["bodies"], model);
    // a split of the actuator forces by groups must account for every body
    const bool grouped = !model.groups().empty();
    for (size_t i = 0; i < model.bodies.size(); ++i)
      if (grouped && model.bodies[i].group.empty())
        fail(root["bodies"][i], "every body needs a group once one body has one", model.bodies[i].name);
  }
  if (root["gravity"]) {
    const YAML::Node g = root["gravity"];
    if (!g.IsSequence() || g.size() != 3) fail(g, "gravity is a vector [gx, gy, gz]");
    model.gravity = std::vector<ex>{expression(g[0], "gravity x"), expression(g[1], "gravity y"),
                                    expression(g[2], "gravity z")};
  }
  if (const YAML::Node j = root["jacobians"]) {
    check_keys(j, {"dependent", "actuated"}, "'jacobians'");
    auto naming = [&](const YAML::Node& node, std::string& name, ex& scale) {
      check_keys(node, {"name", "scale"}, "a Jacobian naming");
      name = plain_name(required(node, "name", "a Jacobian naming"), "Jacobian name");
      if (node["scale"]) scale = expression(node["scale"], "Jacobian scale");
    };
    if (j["dependent"])
      naming(j["dependent"], model.jacobians.dependent_name, model.jacobians.dependent_scale);
    if (j["actuated"])
      naming(j["actuated"], model.jacobians.actuated_name, model.jacobians.actuated_scale);
  }
}

/// The branch of the inverse kinematics and the settings of the forward kinematics.
void Reader::read_kinematics_settings(YAML::Node& root, Model& model) {
  if (const YAML::Node ik = root["inverse_kinematics"]) {
    check_keys(ik, {"branch"}, "'inverse_kinematics'");
    const YAML::Node branch = required(ik, "branch", "'inverse_kinematics'");
    if (!branch.IsMap()) fail(branch, "branch is a mapping: {q1: +, q2: -, ...}");
    for (const auto& entry : branch) {
      const std::string name = entry.first.Scalar();
      if (!names_one_of(model.actuated, name)) fail(entry.first, "branch names an unknown actuated coordinate", name);
      const std::string sign = scalar(entry.second, "branch sign");
      if (sign != "+" && sign != "-") fail(entry.second, "a branch is '+' or '-'", sign);
      model.inverse_kinematics_branch[name] = sign == "+" ? 1 : -1;
    }
  }
  if (const YAML::Node fk = root["forward_kinematics"]) read_forward_kinematics(fk, model);
}

void Reader::read_forward_kinematics(const YAML::Node& fk, Model& model) const {
  check_keys(fk, {"max_iterations", "tolerance", "tolerance_float", "initial_guess", "closed_form"},
             "'forward_kinematics'");
  auto number = [&](const YAML::Node& node, const std::string& what) {
    numeric value;
    const std::string text = scalar(node, what);
    if (!parse_exact_number(text, value) || !(value > 0) || value > 1)
      fail(node, what + " must be a positive number at most 1", text);
    return value.to_double();
  };
  ForwardKinematicsSettings& settings = model.forward_kinematics;
  if (const YAML::Node node = fk["max_iterations"]) {
    const std::string text = trimmed(scalar(node, "max_iterations"));
    long n = 0;
    bool integer = !text.empty() && text.size() <= 6;
    for (char c : text) integer = integer && is_digit(c);
    if (integer) n = std::stol(text);
    if (!integer || n < 1 || n > limits::max_iterations)
      fail(node, "max_iterations must be an integer from 1 to " + std::to_string(limits::max_iterations), text);
    settings.max_iterations = static_cast<int>(n);
  }
  if (fk["tolerance"]) settings.tolerance = number(fk["tolerance"], "tolerance");
  if (fk["tolerance_float"])
    settings.tolerance_float = number(fk["tolerance_float"], "tolerance_float");
  if (const YAML::Node closed = fk["closed_form"]) {
    check_keys(closed, {"free", "branch"}, "'closed_form'");
    settings.closed_form_free = scalar(required(closed, "free", "'closed_form'"), "free coordinate");
    if (!names_one_of(model.dependent, settings.closed_form_free)) fail(closed["free"], "closed_form names an unknown dependent coordinate", settings.closed_form_free);
    const std::string sign = scalar(required(closed, "branch", "'closed_form'"), "branch");
    if (sign != "+" && sign != "-") fail(closed["branch"], "a branch is '+' or '-'", sign);
    settings.closed_form_branch = sign == "+" ? 1 : -1;
    settings.closed_form_where = at(closed);
  }
  if (const YAML::Node guess = fk["initial_guess"]) {
    if (!guess.IsMap()) fail(guess, "initial_guess is a mapping: {x: expr, ...}");
    for (const auto& entry : guess) {
      const std::string name = entry.first.Scalar();
      if (!names_one_of(model.dependent, name)) fail(entry.first, "initial_guess names an unknown dependent coordinate", name);
      const ex value = expression(entry.second, "initial guess of " + name);
      for (const Coordinate& c : model.dependent)
        if (value.has(c.symbol))
          fail(entry.second, "an initial guess may use actuated coordinates and parameters only",
               entry.second.Scalar());
      settings.initial_guess[name] = value;
    }
  }
}

}  // namespace mechgen::load_detail
