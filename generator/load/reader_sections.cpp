// The Reader's model pieces: parameters, coordinates, definitions, frames and rotations,
// points, constraints, bodies, references, and the check that the closure equations depend
// on every coordinate.
#include "load/internal.hpp"
#include "load/reader.hpp"
#include "model/kernel_id.hpp"

namespace mechgen::load_detail {

using GiNaC::numeric;

/// The fields a parameter and a coordinate share: a name, an exact number under `number_key`
/// ("value" or "home"), a unit and a doc; `what` names the kind in messages.
Reader::NamedNumber Reader::read_named_number(const YAML::Node& item, const std::string& what,
                                              const std::string& number_key) const {
  check_keys(item, {"name", number_key, "unit", "doc"}, "a " + what);
  NamedNumber n;
  n.name = scalar(required(item, "name", "a " + what), what + " name");
  n.where = at(item["name"]);
  if (!item[number_key].IsDefined() || item[number_key].IsNull())
    fail(item, what + " has no " + (number_key == "value" ? "default value" : "home value"), n.name);
  n.text = scalar(item[number_key], what == "parameter" ? "parameter value" : "home value");
  std::string why;
  if (!parse_exact_number(n.text, n.value, &why))
    fail(item[number_key],
         why == "not a number" ? (what == "parameter" ? "a parameter's value must be a number" : "a home value must be a number")
                               : why,
         n.text);
  if (item["unit"]) n.unit = scalar(item["unit"], "unit");
  if (item["doc"]) n.doc = scalar(item["doc"], "doc");
  return n;
}

namespace {

/// A Parameter or a Coordinate with the shared fields filled and its own symbol.
template <typename Named>
Named named(const Reader::NamedNumber& n) {
  Named x;
  x.name = n.name;
  x.where = n.where;
  x.unit = n.unit;
  x.doc = n.doc;
  x.symbol = GiNaC::symbol(n.name);
  return x;
}

}  // namespace

void Reader::read_parameters(const YAML::Node& list, Model& model) {
  if (!list.IsSequence()) fail(list, "'parameters' must be a list");
  check_count(list, limits::parameters, "parameters");
  for (const YAML::Node& item : list) {
    const NamedNumber n = read_named_number(item, "parameter", "value");
    Parameter parameter = named<Parameter>(n);
    parameter.value = n.value;
    parameter.value_text = n.text;
    declare(item["name"], parameter.name, parameter.symbol);
    model.parameters.push_back(parameter);
  }
}

void Reader::read_coordinates(const YAML::Node& list, std::vector<Coordinate>& out) {
  if (!list.IsSequence()) fail(list, "a coordinate list must be a list");
  for (const YAML::Node& item : list) {
    const NamedNumber n = read_named_number(item, "coordinate", "home");
    Coordinate coordinate = named<Coordinate>(n);
    coordinate.home = n.value;
    declare(item["name"], coordinate.name, coordinate.symbol);
    out.push_back(coordinate);
  }
}

void Reader::read_definitions(const YAML::Node& map) {
  if (!map.IsMap()) fail(map, "'definitions' must be a mapping of name: expression");
  check_count(map, limits::definitions, "definitions");
  for (const auto& entry : map) {
    const std::string name = entry.first.Scalar();
    if (!reserved_name_reason(name).empty()) declare(entry.first, name, 0);  // fails
    const Built value = measured(entry.second, "definition of " + name);
    // later expressions see a placeholder, which rebuild() replaces with the value (and its size)
    const GiNaC::symbol placeholder("mechgen_definition_" + name);
    declare(entry.first, name, placeholder);
    definitions_[placeholder] = value;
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
  check_count(map, limits::frames, "frames");
  for (const auto& entry : map) {
    Frame frame;
    frame.name = plain_name(entry.first, "frame name");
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
  check_count(map, limits::points, "points");
  for (const auto& entry : map) {
    Point point;
    point.name = plain_name(entry.first, "point name");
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

/// The two points a constraint joins, each one the model declares.
void Reader::read_point_pair(const YAML::Node& pair, const std::string& usage, const Model& model,
                             Constraint& constraint) const {
  if (!pair.IsSequence() || pair.size() != 2) fail(pair, usage);
  for (int k = 0; k < 2; ++k) {
    const std::string name = scalar(pair[k], "point name");
    if (!model.find_point(name)) fail(pair[k], "unknown point", name);
    (k == 0 ? constraint.point_a : constraint.point_b) = name;
  }
}

void Reader::read_constraints(const YAML::Node& list, Model& model) {
  if (!list.IsSequence()) fail(list, "'constraints' must be a list");
  check_count(list, limits::constraints, "constraints");
  for (const YAML::Node& item : list) {
    check_keys(item, {"distance", "length", "coincident", "equation", "doc"}, "a constraint");
    Constraint constraint;
    constraint.where = at(item);
    if (item["distance"]) {
      read_point_pair(item["distance"], "a distance constraint names exactly two points: distance: [A, B]", model,
                      constraint);
      constraint.kind = Constraint::Kind::distance;
      constraint.length = expression(required(item, "length", "a distance constraint"), "length");
    } else if (item["coincident"]) {
      read_point_pair(item["coincident"], "a coincidence names exactly two points: coincident: [A, B]", model,
                      constraint);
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
  check_count(list, limits::bodies, "bodies");
  for (const YAML::Node& item : list) {
    check_keys(item, {"name", "point_mass", "link", "model", "rigid", "centre", "inertia", "mass", "group", "doc"},
               "a body");
    Body body;
    body.where = at(item);
    body.name = plain_name(required(item, "name", "a body"), "body name");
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
    if (item["group"]) body.group = plain_name(item["group"], "group");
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

/// `sensitivities: {kernel: [parameter, ...], ...}`: which kernels get a <kernel>_sensitivity
/// twin, by which parameters. Whether the model has the kernel is for the derivation to say.
void Reader::read_sensitivities(const YAML::Node& map, Model& model) const {
  if (!map.IsMap()) fail(map, "'sensitivities' is a mapping: {kernel: [parameter, ...], ...}");
  for (const auto& entry : map) {
    const std::string name = entry.first.Scalar();
    const std::optional<KernelId> id = kernel_id(name);
    if (!id) fail(entry.first, "sensitivities names an unknown kernel", name);
    Sensitivity sensitivity{*id, {}, at(entry.first), name};
    const YAML::Node& list = entry.second;
    if (!list.IsSequence() || list.size() == 0)
      fail(list, "the sensitivities of " + name + " are a non-empty list of parameters: [p1, p2, ...]");
    for (const YAML::Node& item : list) {
      const std::string parameter = scalar(item, "parameter name");
      size_t index = 0;
      while (index < model.parameters.size() && model.parameters[index].name != parameter) ++index;
      if (index == model.parameters.size()) fail(item, "sensitivities of " + name + " name an unknown parameter", parameter);
      for (size_t earlier : sensitivity.parameters)
        if (earlier == index) fail(item, "sensitivities of " + name + " list a parameter twice", parameter);
      sensitivity.parameters.push_back(index);
    }
    model.sensitivities.push_back(sensitivity);
  }
}

/// The closure equations as derivation.cpp forms them must depend on every actuated and every
/// dependent coordinate (otherwise the kernels would divide by a Jacobian that is zero).
void Reader::check_closure_depends(const Model& model) const {
  std::vector<ex> closure;
  for (const Constraint& c : model.constraints) {
    if (c.kind == Constraint::Kind::equation) {
      closure.push_back(c.expression);
      continue;
    }
    const Point* a = model.find_point(c.point_a);
    const Point* b = model.find_point(c.point_b);
    const ex dx = b->x - a->x, dy = b->y - a->y, dz = b->z - a->z;
    if (c.kind == Constraint::Kind::distance) closure.push_back(dx * dx + dy * dy + dz * dz - c.length * c.length);
    else closure.insert(closure.end(), {dx, dy, dz});
  }
  for (const std::vector<Coordinate>* list : {&model.actuated, &model.dependent})
    for (const Coordinate& c : *list) {
      bool depends = false;
      for (const ex& e : closure) depends = depends || !e.diff(c.symbol).is_zero();
      if (!depends) throw ModelError(c.where, "the closure equations do not depend on this coordinate", c.name);
    }
}

}  // namespace mechgen::load_detail
