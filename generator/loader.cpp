#include "loader.hpp"

#include "functions.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace mechgen {

using GiNaC::ex;
using GiNaC::numeric;

ModelError::ModelError(SourceLocation where, const std::string& message,
                       const std::string& offending_text)
    : std::runtime_error(message), where_(std::move(where)), offending_text_(offending_text) {}

std::string to_string(const SourceLocation& where) {
  return where.file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
}

std::string ModelError::formatted() const {
  std::ostringstream out;
  out << to_string(where_) << ": error: " << what();
  if (!offending_text_.empty()) out << ": '" << offending_text_ << "'";
  return out.str();
}

const Frame* Model::find_frame(const std::string& name) const {
  for (const Frame& f : frames)
    if (f.name == name) return &f;
  return nullptr;
}

size_t Model::closure_equations() const {
  size_t n = 0;
  for (const Constraint& c : constraints) n += c.kind == Constraint::Kind::coincident ? 3 : 1;
  return n;
}

std::vector<std::string> Model::groups() const {
  std::vector<std::string> result;
  for (const Body& b : bodies)
    if (!b.group.empty() && std::find(result.begin(), result.end(), b.group) == result.end())
      result.push_back(b.group);
  return result;
}

const Point* Model::find_point(const std::string& name) const {
  for (const Point& p : points)
    if (p.name == name) return &p;
  return nullptr;
}

bool parse_exact_number(const std::string& text, numeric& value) {
  static const std::regex decimal(R"(^\s*([+-]?)(\d*)(?:\.(\d*))?(?:[eE]([+-]?\d+))?\s*$)");
  static const std::regex fraction(R"(^\s*([+-]?\d+)\s*/\s*(\d+)\s*$)");
  std::smatch m;
  if (std::regex_match(text, m, fraction)) {
    numeric den(m[2].str().c_str());
    if (den.is_zero()) return false;
    value = numeric(m[1].str().c_str()) / den;
    return true;
  }
  if (!std::regex_match(text, m, decimal)) return false;
  const std::string integer = m[2].str(), fractional = m[3].str();
  if (integer.empty() && fractional.empty()) return false;
  const std::string digits = integer + fractional;
  numeric result(("0" + digits).c_str());
  result = result / GiNaC::pow(numeric(10), numeric(static_cast<long>(fractional.size())));
  if (m[4].matched) result = result * GiNaC::pow(numeric(10), numeric(std::stol(m[4].str())));
  value = m[1].str() == "-" ? -result : result;
  return true;
}

namespace {

const std::set<std::string>& reserved_names() {
  static const std::set<std::string> names = {
      "T", "p", "in", "out", "status", "pi", "auto", "bool", "break", "case", "char", "const",
      "continue", "default", "do", "double", "else", "enum", "extern", "float", "for", "goto",
      "if", "inline", "int", "long", "namespace", "new", "delete", "register", "return", "short",
      "signed", "sizeof", "static", "struct", "switch", "template", "this", "typedef", "union",
      "unsigned", "using", "void", "volatile", "while", "class", "private", "public", "std"};
  return names;
}

/// Turns YAML nodes into model pieces, remembering the file for every location.
class Reader {
 public:
  Reader(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {}

  Model read();

 private:
  SourceLocation at(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    return {path_, mark.line + 1, mark.column + 1};
  }
  /// Where the text of a scalar starts: after the quote of a quoted scalar.
  SourceLocation text_at(const YAML::Node& node) const {
    SourceLocation where = at(node);
    if (node.IsScalar() && node.Tag() == "!") ++where.column;
    return where;
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message,
                         const std::string& text = "") const {
    throw ModelError(at(node), message, text);
  }
  std::string scalar(const YAML::Node& node, const std::string& what) const {
    if (!node.IsDefined() || node.IsNull()) fail(node, "missing " + what);
    if (!node.IsScalar()) fail(node, what + " must be a single value");
    return node.Scalar();
  }
  const YAML::Node required(const YAML::Node& map, const std::string& key,
                            const std::string& context) const {
    const YAML::Node node = map[key];
    if (!node.IsDefined() || node.IsNull()) fail(map, context + " has no '" + key + "'");
    return node;
  }
  void check_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                  const std::string& context) const;
  void declare(const YAML::Node& node, const std::string& name, const ex& value);
  ex expression(const YAML::Node& node, const std::string& what) const;

  void read_parameters(const YAML::Node& list, Model& model);
  void read_coordinates(const YAML::Node& list, std::vector<Coordinate>& out);
  void read_definitions(const YAML::Node& map);
  std::vector<ex> vector3(const YAML::Node& value, const std::string& what,
                          const std::string& offending = "") const;
  GiNaC::matrix matrix3(const YAML::Node& value, const std::string& what) const;
  GiNaC::matrix rotation(const YAML::Node& value, const std::string& what) const;
  void read_frames(const YAML::Node& map, Model& model);
  void read_points(const YAML::Node& map, Model& model);
  void read_constraints(const YAML::Node& list, Model& model);
  void read_bodies(const YAML::Node& list, Model& model);
  void read_references(const YAML::Node& map, Model& model);

  std::string path_, text_;
  GiNaC::symtab symbols_;
  std::set<std::string> names_;
  std::string link_model_ = "lumped";  ///< the default for links without their own model
};

void Reader::check_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                        const std::string& context) const {
  if (!map.IsMap()) fail(map, context + " must be a mapping");
  for (const auto& entry : map) {
    const std::string key = entry.first.Scalar();
    if (!allowed.count(key)) fail(entry.first, "unknown key in " + context, key);
  }
}

void Reader::declare(const YAML::Node& node, const std::string& name, const ex& value) {
  static const std::regex identifier(R"(^[A-Za-z][A-Za-z0-9_]*$)");
  static const std::regex temporary(R"(^[tk][0-9]+$)");
  if (!std::regex_match(name, identifier))
    fail(node, "a name must be a C identifier (a letter, then letters, digits, _)", name);
  if (reserved_names().count(name) || find_function(name) || std::regex_match(name, temporary))
    fail(node, "this name is reserved in generated code", name);
  if (!names_.insert(name).second) fail(node, "duplicate name", name);
  symbols_[name] = value;
}

ex Reader::expression(const YAML::Node& node, const std::string& what) const {
  const std::string text = scalar(node, what);
  GiNaC::parser parse(symbols_, /*strict=*/true);
  try {
    return parse(text);
  } catch (const std::exception& error) {
    SourceLocation where = text_at(node);
    const std::string message = error.what();
    static const std::regex unknown("symbol \"([^\"]+)\" not found");
    std::smatch m;
    if (std::regex_search(message, m, unknown)) {
      const std::string name = m[1].str();
      const std::regex word("\\b" + name + "\\b");
      std::smatch position;
      if (std::regex_search(text, position, word)) {
        where.column += static_cast<int>(position.position(0));
      }
      throw ModelError(where, "unknown symbol '" + name + "' in " + what, text);
    }
    if (message.find("parse error") != std::string::npos) {
      std::string detail = message.substr(0, message.find('\n'));
      const auto colon = detail.find("column 0: ");
      if (colon != std::string::npos) detail = detail.substr(colon + 10);
      throw ModelError(where, "cannot parse " + what + " (" + detail + ")", text);
    }
    throw ModelError(where, "cannot parse " + what + " (" + message + ")", text);
  }
}

void Reader::read_parameters(const YAML::Node& list, Model& model) {
  if (!list.IsSequence()) fail(list, "'parameters' must be a list");
  for (const YAML::Node& item : list) {
    check_keys(item, {"name", "value", "unit", "doc"}, "a parameter");
    Parameter parameter;
    parameter.name = scalar(required(item, "name", "a parameter"), "parameter name");
    parameter.where = at(item["name"]);
    if (!item["value"].IsDefined() || item["value"].IsNull())
      fail(item, "parameter has no default value", parameter.name);
    parameter.value_text = scalar(item["value"], "parameter value");
    if (!parse_exact_number(parameter.value_text, parameter.value))
      fail(item["value"], "a parameter's value must be a number", parameter.value_text);
    if (item["unit"]) parameter.unit = scalar(item["unit"], "unit");
    if (item["doc"]) parameter.doc = scalar(item["doc"], "doc");
    parameter.symbol = GiNaC::symbol(parameter.name);
    declare(item["name"], parameter.name, parameter.symbol);
    model.parameters.push_back(parameter);
  }
}

void Reader::read_coordinates(const YAML::Node& list, std::vector<Coordinate>& out) {
  if (!list.IsSequence()) fail(list, "a coordinate list must be a list");
  for (const YAML::Node& item : list) {
    check_keys(item, {"name", "home", "unit", "doc"}, "a coordinate");
    Coordinate coordinate;
    coordinate.name = scalar(required(item, "name", "a coordinate"), "coordinate name");
    coordinate.where = at(item["name"]);
    if (!item["home"].IsDefined() || item["home"].IsNull())
      fail(item, "coordinate has no home value", coordinate.name);
    const std::string home = scalar(item["home"], "home value");
    if (!parse_exact_number(home, coordinate.home))
      fail(item["home"], "a home value must be a number", home);
    if (item["unit"]) coordinate.unit = scalar(item["unit"], "unit");
    if (item["doc"]) coordinate.doc = scalar(item["doc"], "doc");
    coordinate.symbol = GiNaC::symbol(coordinate.name);
    declare(item["name"], coordinate.name, coordinate.symbol);
    out.push_back(coordinate);
  }
}

void Reader::read_definitions(const YAML::Node& map) {
  if (!map.IsMap()) fail(map, "'definitions' must be a mapping of name: expression");
  for (const auto& entry : map) {
    const std::string name = entry.first.Scalar();
    const ex value = expression(entry.second, "definition of " + name);
    declare(entry.first, name, value);
  }
}

std::vector<ex> Reader::vector3(const YAML::Node& value, const std::string& what,
                                const std::string& offending) const {
  if (!value.IsSequence() || value.size() != 3)
    fail(value, "a point needs exactly 3 coordinates [x, y, z], got " +
                    std::to_string(value.IsSequence() ? value.size() : 1),
         offending.empty() ? what : offending);
  return {expression(value[0], "x of " + what), expression(value[1], "y of " + what),
          expression(value[2], "z of " + what)};
}

GiNaC::matrix Reader::matrix3(const YAML::Node& value, const std::string& what) const {
  if (!value.IsSequence() || value.size() != 3)
    fail(value, what + " is a 3×3 matrix [[..], [..], [..]] or a diagonal [a, b, c]");
  GiNaC::matrix m(3, 3);
  if (value[0].IsScalar()) {
    for (unsigned i = 0; i < 3; ++i) m(i, i) = expression(value[i], what);
    return m;
  }
  for (unsigned i = 0; i < 3; ++i) {
    if (!value[i].IsSequence() || value[i].size() != 3) fail(value[i], what + ": a row needs 3 entries");
    for (unsigned j = 0; j < 3; ++j) m(i, j) = expression(value[i][j], what);
  }
  return m;
}

/// A rotation: {zyx: [yaw, pitch, roll]} (R = Rz Ry Rx), {axis: [a, b, c], angle: θ}
/// (Rodrigues, unit axis), or an explicit 3×3 matrix.
GiNaC::matrix Reader::rotation(const YAML::Node& value, const std::string& what) const {
  if (value.IsSequence()) return matrix3(value, what);
  check_keys(value, {"zyx", "axis", "angle"}, what);
  if (value["zyx"]) {
    const std::vector<ex> a = vector3(value["zyx"], what);
    auto Rz = [](const ex& t) {
      return GiNaC::matrix(3, 3, GiNaC::lst{cos(t), -sin(t), 0, sin(t), cos(t), 0, 0, 0, 1});
    };
    auto Ry = [](const ex& t) {
      return GiNaC::matrix(3, 3, GiNaC::lst{cos(t), 0, sin(t), 0, 1, 0, -sin(t), 0, cos(t)});
    };
    auto Rx = [](const ex& t) {
      return GiNaC::matrix(3, 3, GiNaC::lst{1, 0, 0, 0, cos(t), -sin(t), 0, sin(t), cos(t)});
    };
    return Rz(a[0]).mul(Ry(a[1])).mul(Rx(a[2]));
  }
  const std::vector<ex> k = vector3(required(value, "axis", what), what + " axis");
  const ex angle = expression(required(value, "angle", what), what + " angle");
  ex norm2 = GiNaC::normal(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
  if (!(norm2 - 1).is_zero()) fail(value["axis"], "a rotation axis must be a unit vector");
  // R = I + sin θ K + (1 − cos θ) K², K the cross-product matrix of the axis
  GiNaC::matrix K(3, 3, GiNaC::lst{0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0});
  GiNaC::matrix R = GiNaC::ex_to<GiNaC::matrix>(GiNaC::unit_matrix(3));
  R = R.add(K.mul_scalar(sin(angle))).add(K.mul(K).mul_scalar(1 - cos(angle)));
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) R(i, j) = GiNaC::expand(R(i, j));
  return R;
}

void Reader::read_frames(const YAML::Node& map, Model& model) {
  if (!map.IsMap()) fail(map, "'frames' must be a mapping of name: {origin: .., rotation: ..}");
  for (const auto& entry : map) {
    Frame frame;
    frame.name = entry.first.Scalar();
    frame.where = at(entry.first);
    check_keys(entry.second, {"origin", "rotation"}, "a frame");
    frame.origin = vector3(required(entry.second, "origin", "a frame"), "origin of frame " + frame.name);
    frame.rotation = rotation(required(entry.second, "rotation", "a frame"), "rotation of frame " + frame.name);
    if (names_.count(frame.name)) fail(entry.first, "duplicate name", frame.name);
    names_.insert(frame.name);
    model.frames.push_back(frame);
  }
}

void Reader::read_points(const YAML::Node& map, Model& model) {
  if (!map.IsMap()) fail(map, "'points' must be a mapping of name: [x, y, z]");
  for (const auto& entry : map) {
    Point point;
    point.name = entry.first.Scalar();
    point.where = at(entry.first);
    const YAML::Node& value = entry.second;
    if (value.IsMap()) {  // {frame: F, at: [a, b, c]}: origin + R (a, b, c)
      check_keys(value, {"frame", "at"}, "a point in a frame");
      const std::string frame_name = scalar(required(value, "frame", "a point in a frame"), "frame name");
      const Frame* frame = model.find_frame(frame_name);
      if (!frame) fail(value["frame"], "unknown frame", frame_name);
      const std::vector<ex> local = vector3(required(value, "at", "a point in a frame"), "point " + point.name);
      std::vector<ex> p(3);
      for (unsigned i = 0; i < 3; ++i) {
        p[i] = frame->origin[i];
        for (unsigned j = 0; j < 3; ++j) p[i] += frame->rotation(i, j) * local[j];
      }
      point.x = p[0], point.y = p[1], point.z = p[2];
    } else {
      const std::vector<ex> p = vector3(value, "point " + point.name, point.name);
      point.x = p[0], point.y = p[1], point.z = p[2];
    }
    if (model.find_point(point.name) || names_.count(point.name))
      fail(entry.first, "duplicate name", point.name);
    names_.insert(point.name);
    model.points.push_back(point);
  }
}

void Reader::read_constraints(const YAML::Node& list, Model& model) {
  if (!list.IsSequence()) fail(list, "'constraints' must be a list");
  for (const YAML::Node& item : list) {
    check_keys(item, {"distance", "length", "coincident", "equation", "doc"}, "a constraint");
    Constraint constraint;
    constraint.where = at(item);
    if (item["distance"]) {
      const YAML::Node pair = item["distance"];
      if (!pair.IsSequence() || pair.size() != 2)
        fail(pair, "a distance constraint names exactly two points: distance: [A, B]");
      for (int k = 0; k < 2; ++k) {
        const std::string name = scalar(pair[k], "point name");
        if (!model.find_point(name)) fail(pair[k], "unknown point", name);
        (k == 0 ? constraint.point_a : constraint.point_b) = name;
      }
      constraint.kind = Constraint::Kind::distance;
      constraint.length = expression(required(item, "length", "a distance constraint"), "length");
    } else if (item["coincident"]) {
      const YAML::Node pair = item["coincident"];
      if (!pair.IsSequence() || pair.size() != 2)
        fail(pair, "a coincidence names exactly two points: coincident: [A, B]");
      for (int k = 0; k < 2; ++k) {
        const std::string name = scalar(pair[k], "point name");
        if (!model.find_point(name)) fail(pair[k], "unknown point", name);
        (k == 0 ? constraint.point_a : constraint.point_b) = name;
      }
      constraint.kind = Constraint::Kind::coincident;
    } else if (item["equation"]) {
      constraint.kind = Constraint::Kind::equation;
      constraint.expression = expression(item["equation"], "constraint equation");
    } else {
      fail(item, "a constraint is 'distance: [A, B]' with 'length', 'coincident: [A, B]', or 'equation: expr'");
    }
    model.constraints.push_back(constraint);
  }
}

void Reader::read_bodies(const YAML::Node& list, Model& model) {
  if (!list.IsSequence()) fail(list, "'bodies' must be a list");
  for (const YAML::Node& item : list) {
    check_keys(item, {"name", "point_mass", "link", "model", "rigid", "centre", "inertia", "mass", "group", "doc"},
               "a body");
    Body body;
    body.where = at(item);
    body.name = scalar(required(item, "name", "a body"), "body name");
    body.mass = expression(required(item, "mass", "a body"), "mass of " + body.name);
    auto point_name = [&](const YAML::Node& node) {
      const std::string name = scalar(node, "point name");
      if (!model.find_point(name)) fail(node, "unknown point", name);
      return name;
    };
    if (item["point_mass"]) {
      body.kind = Body::Kind::point_mass;
      body.point_a = point_name(item["point_mass"]);
    } else if (item["link"]) {
      const YAML::Node pair = item["link"];
      if (!pair.IsSequence() || pair.size() != 2)
        fail(pair, "a link joins exactly two points: link: [A, B]");
      body.point_a = point_name(pair[0]);
      body.point_b = point_name(pair[1]);
      const std::string kind = item["model"] ? scalar(item["model"], "link model") : link_model_;
      if (kind == "lumped") body.kind = Body::Kind::lumped_link;
      else if (kind == "uniform") body.kind = Body::Kind::uniform_link;
      else fail(item["model"], "a link's model is 'lumped' or 'uniform'", kind);
    } else if (item["rigid"]) {
      body.kind = Body::Kind::rigid;
      body.frame = scalar(item["rigid"], "frame name");
      if (!model.find_frame(body.frame)) fail(item["rigid"], "unknown frame", body.frame);
      if (item["centre"]) body.centre = vector3(item["centre"], "centre of " + body.name);
      body.inertia = matrix3(required(item, "inertia", "a rigid body"), "inertia of " + body.name);
    } else {
      fail(item, "a body is 'point_mass: P', 'link: [A, B]' or 'rigid: FRAME'", body.name);
    }
    if (item["group"]) body.group = scalar(item["group"], "group");
    model.bodies.push_back(body);
  }
}

void Reader::read_references(const YAML::Node& map, Model& model) {
  check_keys(map, {"source", "kernels"}, "'references'");
  if (map["source"]) model.references.source = scalar(map["source"], "references source");
  if (const YAML::Node kernels = map["kernels"]) {
    if (!kernels.IsMap()) fail(kernels, "references kernels is a mapping: {kernel: citation, ...}");
    for (const auto& entry : kernels) {
      const std::string name = entry.first.Scalar();
      const std::optional<KernelId> id = kernel_id(name);
      if (!id) fail(entry.first, "references names an unknown kernel", name);
      model.references.kernels[*id] = scalar(entry.second, "citation of " + name);
    }
  }
}

Model Reader::read() {
  YAML::Node root;
  try {
    root = YAML::Load(text_);
  } catch (const YAML::ParserException& error) {
    throw ModelError({path_, error.mark.line + 1, error.mark.column + 1},
                     "YAML syntax: " + error.msg, "");
  }
  if (!root.IsMap()) throw ModelError({path_, 1, 1}, "a model file is a YAML mapping", "");
  check_keys(root,
             {"name", "description", "parameters", "coordinates", "definitions", "frames", "points",
              "constraints", "link_model", "bodies", "gravity", "jacobians", "inverse_kinematics",
              "forward_kinematics", "references"},
             "the model");
  symbols_["pi"] = GiNaC::Pi;

  Model model;
  model.file = path_;
  model.file_content = text_;
  model.name = scalar(required(root, "name", "the model"), "model name");
  static const std::regex identifier(R"(^[a-z][a-z0-9_]*$)");
  if (!std::regex_match(model.name, identifier))
    fail(root["name"], "a model name is lower-case letters, digits and _", model.name);
  if (root["description"]) model.description = scalar(root["description"], "description");
  if (root["references"]) read_references(root["references"], model);

  read_parameters(required(root, "parameters", "the model"), model);
  const YAML::Node coordinates = required(root, "coordinates", "the model");
  check_keys(coordinates, {"actuated", "dependent"}, "'coordinates'");
  read_coordinates(required(coordinates, "actuated", "'coordinates'"), model.actuated);
  read_coordinates(required(coordinates, "dependent", "'coordinates'"), model.dependent);
  if (root["definitions"]) read_definitions(root["definitions"]);
  if (root["frames"]) read_frames(root["frames"], model);
  read_points(required(root, "points", "the model"), model);
  const YAML::Node constraints = required(root, "constraints", "the model");
  read_constraints(constraints, model);
  if (model.closure_equations() != model.dependent.size())
    fail(constraints, "the number of closure equations (" + std::to_string(model.closure_equations()) +
                          ") must equal the number of dependent coordinates (" +
                          std::to_string(model.dependent.size()) + ")");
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
      name = scalar(required(node, "name", "a Jacobian naming"), "Jacobian name");
      if (node["scale"]) scale = expression(node["scale"], "Jacobian scale");
    };
    if (j["dependent"])
      naming(j["dependent"], model.jacobians.dependent_name, model.jacobians.dependent_scale);
    if (j["actuated"])
      naming(j["actuated"], model.jacobians.actuated_name, model.jacobians.actuated_scale);
  }
  if (const YAML::Node ik = root["inverse_kinematics"]) {
    check_keys(ik, {"branch"}, "'inverse_kinematics'");
    const YAML::Node branch = required(ik, "branch", "'inverse_kinematics'");
    if (!branch.IsMap()) fail(branch, "branch is a mapping: {q1: +, q2: -, ...}");
    for (const auto& entry : branch) {
      const std::string name = entry.first.Scalar();
      bool actuated = false;
      for (const Coordinate& c : model.actuated) actuated = actuated || c.name == name;
      if (!actuated) fail(entry.first, "branch names an unknown actuated coordinate", name);
      const std::string sign = scalar(entry.second, "branch sign");
      if (sign != "+" && sign != "-") fail(entry.second, "a branch is '+' or '-'", sign);
      model.inverse_kinematics_branch[name] = sign == "+" ? 1 : -1;
    }
  }
  if (const YAML::Node fk = root["forward_kinematics"]) {
    check_keys(fk, {"max_iterations", "tolerance", "tolerance_float", "initial_guess", "closed_form"},
               "'forward_kinematics'");
    auto number = [&](const YAML::Node& node, const std::string& what) {
      numeric value;
      const std::string text = scalar(node, what);
      if (!parse_exact_number(text, value) || !(value > 0)) fail(node, what + " must be a positive number", text);
      return value.to_double();
    };
    ForwardKinematicsSettings& settings = model.forward_kinematics;
    if (fk["max_iterations"])
      settings.max_iterations = static_cast<int>(number(fk["max_iterations"], "max_iterations"));
    if (fk["tolerance"]) settings.tolerance = number(fk["tolerance"], "tolerance");
    if (fk["tolerance_float"])
      settings.tolerance_float = number(fk["tolerance_float"], "tolerance_float");
    if (const YAML::Node closed = fk["closed_form"]) {
      check_keys(closed, {"free", "branch"}, "'closed_form'");
      settings.closed_form_free = scalar(required(closed, "free", "'closed_form'"), "free coordinate");
      bool dependent = false;
      for (const Coordinate& c : model.dependent) dependent = dependent || c.name == settings.closed_form_free;
      if (!dependent) fail(closed["free"], "closed_form names an unknown dependent coordinate", settings.closed_form_free);
      const std::string sign = scalar(required(closed, "branch", "'closed_form'"), "branch");
      if (sign != "+" && sign != "-") fail(closed["branch"], "a branch is '+' or '-'", sign);
      settings.closed_form_branch = sign == "+" ? 1 : -1;
      settings.closed_form_where = at(closed);
    }
    if (const YAML::Node guess = fk["initial_guess"]) {
      if (!guess.IsMap()) fail(guess, "initial_guess is a mapping: {x: expr, ...}");
      for (const auto& entry : guess) {
        const std::string name = entry.first.Scalar();
        bool dependent = false;
        for (const Coordinate& c : model.dependent) dependent = dependent || c.name == name;
        if (!dependent) fail(entry.first, "initial_guess names an unknown dependent coordinate", name);
        const ex value = expression(entry.second, "initial guess of " + name);
        for (const Coordinate& c : model.dependent)
          if (value.has(c.symbol))
            fail(entry.second, "an initial guess may use actuated coordinates and parameters only",
                 entry.second.Scalar());
        settings.initial_guess[name] = value;
      }
    }
  }
  return model;
}

}  // namespace

Model parse_model(const std::string& text, const std::string& path) {
  return Reader(path, text).read();
}

Model load_model(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": error: cannot open the model file");
  std::ostringstream content;
  content << file.rdbuf();
  return parse_model(content.str(), path);
}

}  // namespace mechgen
