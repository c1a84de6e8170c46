// The in-memory model: what a model file says, with where it says it.
//
// A Model is fixed data (Pinocchio's Model): names, default values, expressions and
// source locations. It knows nothing about derivation or code; generator/derive/derivation.hpp
// turns it into kernels. Expressions are GiNaC expressions over the model's symbols.
#pragma once

#include "model/kernel_id.hpp"

#include <ginac/ginac.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mechgen {

/// A place in a model file (1-based line and column), for error messages.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// "file:line:column", the form compilers use, so that editors jump to it.
std::string to_string(const SourceLocation& where);

/// A scalar parameter of the mechanism (a length, a mass, g, ...), with its default value.
struct Parameter {
  std::string name;
  GiNaC::symbol symbol;
  GiNaC::numeric value;  ///< exact: the decimal of the model file as a rational
  std::string value_text;  ///< the default as written in the model file
  std::string unit;
  std::string doc;
  SourceLocation where;
};

/// A generalized coordinate, actuated (independent) or dependent.
struct Coordinate {
  std::string name;
  GiNaC::symbol symbol;
  GiNaC::numeric home;  ///< the declared home pose: the default Newton start
  std::string unit;
  std::string doc;
  SourceLocation where;
};

/// A named frame: an origin and a rotation matrix (columns: the frame's axes in the base).
struct Frame {
  std::string name;
  std::vector<GiNaC::ex> origin;  ///< 3 expressions
  GiNaC::matrix rotation;         ///< 3×3, orthonormal for every value of the coordinates
  SourceLocation where;
};

/// A named point of the mechanism: three expressions of coordinates and parameters.
struct Point {
  std::string name;
  GiNaC::ex x, y, z;
  SourceLocation where;
};

/// A geometric constraint; the derivation turns each into one closure equation Γ_i = 0.
struct Constraint {
  enum class Kind {
    distance,    ///< |b − a|² − length² = 0 (the squared form)
    coincident,  ///< b − a = 0: three equations (a spherical joint)
    equation,    ///< a raw scalar expression = 0 (the escape hatch)
  };
  Kind kind = Kind::distance;
  std::string point_a, point_b;  ///< for distance
  GiNaC::ex length;              ///< for distance
  GiNaC::ex expression;          ///< for equation
  SourceLocation where;
};

/// A mass-carrying body. Point masses sit at a point; links join two points.
struct Body {
  enum class Kind {
    point_mass,     ///< mass m at point_a
    lumped_link,    ///< half the mass at each end
    uniform_link,   ///< slender uniform rod: T = m/6 (v_a² + v_a·v_b + v_b²)
    rigid,          ///< a rigid body attached to a frame: ½ m v_G² + ½ ω_bᵀ I ω_b
  };
  std::string name;
  Kind kind = Kind::point_mass;
  GiNaC::ex mass;
  std::string point_a, point_b;
  std::string frame;                     ///< rigid: the frame the body moves with
  std::vector<GiNaC::ex> centre{0, 0, 0};  ///< rigid: centre of mass in the frame's axes
  GiNaC::matrix inertia{3, 3};           ///< rigid: inertia tensor about the centre, frame axes
  std::string group;                     ///< for the split of the actuator forces (may be empty)
  SourceLocation where;
};

/// Names and scales of the two closure Jacobians (e.g. a paper's J_x = ½Γ_dep, J_q = −½Γ_ind).
struct JacobianNaming {
  std::string dependent_name = "Gamma_dep";
  GiNaC::ex dependent_scale = 1;
  std::string actuated_name = "Gamma_ind";
  GiNaC::ex actuated_scale = 1;
};

/// How the direct kinematics iterates (Newton on the closure).
struct ForwardKinematicsSettings {
  int max_iterations = 20;
  double tolerance = 1e-10;        ///< on the Newton step, in the coordinates' units (double)
  double tolerance_float = 1e-5;   ///< the same for float kernels
  std::map<std::string, GiNaC::ex> initial_guess;  ///< dependent name → expr of actuated coords
  /// Closed form (when the closure equations differ by affine terms only, as spheres do): the
  /// dependent coordinate left free by the linear differences, and the root of the quadratic.
  std::string closed_form_free;
  int closed_form_branch = 0;  ///< +1 the larger root, −1 the smaller; 0: no closed form
  SourceLocation closed_form_where;
};

/// Where a model comes from (the model file's `references`), printed in the generated files:
/// the source as a whole, and per kernel where its equations are in that source.
struct References {
  std::string source;
  std::map<KernelId, std::string> kernels;
};

/// One entry of the model's `sensitivities`: a kernel whose exact derivatives with respect to
/// some parameters are emitted as the kernel <kernel>_sensitivity (derive/sensitivity.cpp).
struct Sensitivity {
  KernelId kernel = KernelId::closure;
  std::vector<size_t> parameters;  ///< indices into Model::parameters, in the file's order
  SourceLocation where;            ///< the kernel's key, for errors the derivation finds
  std::string text;                ///< the kernel's name as written there
};

/// A mechanism as the model file describes it.
struct Model {
  std::string name;
  std::string description;
  std::string file;          ///< the path it was loaded from
  std::string file_content;  ///< the exact bytes, for the content hash
  std::vector<Parameter> parameters;
  std::vector<Coordinate> actuated;
  std::vector<Coordinate> dependent;
  std::vector<Frame> frames;
  std::vector<Point> points;
  std::vector<Constraint> constraints;
  std::vector<Body> bodies;
  std::optional<std::vector<GiNaC::ex>> gravity;  ///< a vector of parameter expressions
  JacobianNaming jacobians;
  References references;
  ForwardKinematicsSettings forward_kinematics;
  /// Inverse-kinematics branch per actuated coordinate: +1 the larger root, −1 the smaller.
  std::map<std::string, int> inverse_kinematics_branch;
  std::vector<Sensitivity> sensitivities;  ///< in the file's order

  const Point* find_point(const std::string& name) const;
  const Frame* find_frame(const std::string& name) const;
  /// The number of scalar closure equations the constraints give (coincidences count 3).
  size_t closure_equations() const;
  /// The body groups in first-appearance order (empty when no body names one).
  std::vector<std::string> groups() const;
};

}  // namespace mechgen
