// check_: the prismatic delta's parameter-sensitivity kernels (models/prismatic_delta.yaml,
// `sensitivities`) on 200 seeded consistent states: each derivative d<o>_d<p>, found by its
// name, against central differences of the emitted base kernel and against the independent
// reference (tests/reference/prismatic_delta_reference.hpp) differentiated by Richardson
// extrapolation of central differences.
#include <prismatic_delta/prismatic_delta.hpp>

#include "prismatic_delta_reference.hpp"
#include "richardson.hpp"
#include "../support/sensitivity_check.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

namespace delta = mechgen::prismatic_delta;
namespace ref = reference::prismatic_delta;
using mechgen::Status;
using sensitivity_check::derivatives;
using sensitivity_check::relative_error;
using Vec3 = Eigen::Vector3d;

struct Parameter {
  std::string name;
  double delta::Params<double>::*emitted;
  double ref::Params::*reference;
};

const std::vector<Parameter> geometry = {
    {"s_B", &delta::Params<double>::s_B, &ref::Params::s_B},
    {"s_P", &delta::Params<double>::s_P, &ref::Params::s_P},
    {"l", &delta::Params<double>::l, &ref::Params::l}};
const std::vector<Parameter> masses = {
    {"m_cart", &delta::Params<double>::m_cart, &ref::Params::m_cart},
    {"m_link", &delta::Params<double>::m_link, &ref::Params::m_link},
    {"m_plat", &delta::Params<double>::m_plat, &ref::Params::m_plat}};

std::vector<std::string> names(const std::vector<Parameter>& list) {
  std::vector<std::string> r;
  for (const Parameter& p : list) r.push_back(p.name);
  return r;
}

/// Seeded consistent states in the print volume: |(x, y)| ≤ 85 mm, z ∈ [30, 130] mm.
std::vector<ref::State> states(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1), height(0.03, 0.13);
  const ref::Params p;
  std::vector<ref::State> result;
  while (static_cast<int>(result.size()) < count) {
    const double r = 0.085 * std::sqrt(0.5 * (unit(rng) + 1)), phi = M_PI * unit(rng);
    const Vec3 x(r * std::cos(phi), r * std::sin(phi), height(rng));
    ref::State s;
    if (ref::state_from_task(p, x, {0.5 * unit(rng), 0.5 * unit(rng), 0.5 * unit(rng)},
                             {10 * unit(rng), 10 * unit(rng), 10 * unit(rng)}, s))
      result.push_back(s);
  }
  return result;
}

/// Central differences of an emitted base kernel: column j is (f(p + h e_j) − f(p − h e_j))/2h,
/// h = 1e-5 of the parameter: truncation ~(1e-5)²/6 and rounding ~1e-16/1e-5 of the derivative,
/// both ~1e-11 (the rows' scale floor, 1e-3 of the largest, makes that ~1e-8 at worst).
template <typename Kernel>
Eigen::MatrixXd emitted_differences(const std::vector<Parameter>& list, int outputs, Kernel&& kernel) {
  Eigen::MatrixXd D(outputs, static_cast<int>(list.size()));
  for (size_t j = 0; j < list.size(); ++j) {
    delta::Params<double> plus, minus;
    const double h = 1e-5 * plus.*list[j].emitted;
    plus.*list[j].emitted += h;
    minus.*list[j].emitted -= h;
    Eigen::VectorXd f_plus, f_minus;
    EXPECT_TRUE(kernel(plus, f_plus) && kernel(minus, f_minus));
    D.col(static_cast<int>(j)) = (f_plus - f_minus) / (2 * h);
  }
  return D;
}

/// The reference differentiated by Richardson extrapolation, h = 1e-3 of the parameter.
template <typename Function>
Eigen::MatrixXd reference_derivatives(const std::vector<Parameter>& list, int outputs, Function&& f) {
  Eigen::MatrixXd D(outputs, static_cast<int>(list.size()));
  for (size_t j = 0; j < list.size(); ++j) {
    const ref::Params base;
    Eigen::VectorXd column;
    EXPECT_TRUE(reference::richardson_derivative(
        [&](double value, Eigen::VectorXd& out) {
          ref::Params p = base;
          p.*list[j].reference = value;
          return f(p, out);
        },
        base.*list[j].reference, 1e-3 * base.*list[j].reference, column));
    D.col(static_cast<int>(j)) = column;
  }
  return D;
}

Eigen::VectorXd vector(const Vec3& v) { return Eigen::VectorXd(v); }

TEST(PrismaticDeltaSensitivity, ForwardKinematicsByTheGeometry) {
  double worst_emitted = 0, worst_reference = 0;
  for (const ref::State& s : states(200, 1)) {
    const std::array<double, 3> q{s.q[0], s.q[1], s.q[2]};
    std::array<double, 12> out{};
    ASSERT_EQ(delta::forward_kinematics_sensitivity(delta::Params<double>{}, q, out), Status::ok);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(out[i], s.x[i], 1e-12);
    std::array<double, 12> warm{};  // the warm-start overload (Newton from a nearby start)
    ASSERT_EQ(delta::forward_kinematics_sensitivity(delta::Params<double>{}, q, {s.x[0] + 1e-3, s.x[1], s.x[2]}, warm),
              Status::ok);
    const Eigen::MatrixXd got = derivatives(delta::forward_kinematics_sensitivity_output_names, out, 3, names(geometry));
    EXPECT_LE(relative_error(derivatives(delta::forward_kinematics_sensitivity_output_names, warm, 3, names(geometry)), got),
              1e-9);
    worst_emitted = std::max(worst_emitted, relative_error(got, emitted_differences(geometry, 3, [&](const delta::Params<double>& p, Eigen::VectorXd& f) {
      std::array<double, 3> x{};
      if (delta::forward_kinematics(p, q, x) != Status::ok) return false;
      f = Eigen::Map<const Eigen::Vector3d>(x.data());
      return true;
    })));
    worst_reference = std::max(worst_reference, relative_error(got, reference_derivatives(geometry, 3, [&](const ref::Params& p, Eigen::VectorXd& f) {
      Vec3 x;
      if (!ref::forward_kinematics(p, s.q, x)) return false;
      f = vector(x);
      return true;
    })));
  }
  EXPECT_LE(worst_emitted, 1e-7);
  EXPECT_LE(worst_reference, 1e-8);
  std::printf("forward_kinematics_sensitivity: vs central differences %.2e, vs the reference (Richardson) %.2e\n",
              worst_emitted, worst_reference);
}

TEST(PrismaticDeltaSensitivity, InverseKinematicsByTheGeometry) {
  double worst_emitted = 0, worst_reference = 0;
  for (const ref::State& s : states(200, 2)) {
    const std::array<double, 3> x{s.x[0], s.x[1], s.x[2]};
    std::array<double, 12> out{};
    ASSERT_EQ(delta::inverse_kinematics_sensitivity(delta::Params<double>{}, x, out), Status::ok);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(out[i], s.q[i], 1e-12);
    const Eigen::MatrixXd got = derivatives(delta::inverse_kinematics_sensitivity_output_names, out, 3, names(geometry));
    worst_emitted = std::max(worst_emitted, relative_error(got, emitted_differences(geometry, 3, [&](const delta::Params<double>& p, Eigen::VectorXd& f) {
      std::array<double, 3> q{};
      if (delta::inverse_kinematics(p, x, q) != Status::ok) return false;
      f = Eigen::Map<const Eigen::Vector3d>(q.data());
      return true;
    })));
    worst_reference = std::max(worst_reference, relative_error(got, reference_derivatives(geometry, 3, [&](const ref::Params& p, Eigen::VectorXd& f) {
      Vec3 q;
      if (!ref::inverse_kinematics(p, s.x, q)) return false;
      f = vector(q);
      return true;
    })));
  }
  EXPECT_LE(worst_emitted, 1e-7);
  EXPECT_LE(worst_reference, 1e-8);
  std::printf("inverse_kinematics_sensitivity: vs central differences %.2e, vs the reference (Richardson) %.2e\n",
              worst_emitted, worst_reference);
}

TEST(PrismaticDeltaSensitivity, JointInverseDynamicsByTheMasses) {
  double worst_emitted = 0, worst_reference = 0;
  for (const ref::State& s : states(200, 3)) {
    std::array<double, 9> in{};
    for (int i = 0; i < 3; ++i) {
      in[i] = s.q[i];
      in[3 + i] = s.qd[i];
      in[6 + i] = s.qdd[i];
    }
    std::array<double, 24> out{};
    ASSERT_EQ(delta::inverse_dynamics_joint_sensitivity(delta::Params<double>{}, in, out), Status::ok);
    const Eigen::MatrixXd got = derivatives(delta::inverse_dynamics_joint_sensitivity_output_names, out, 6, names(masses));
    worst_emitted = std::max(worst_emitted, relative_error(got, emitted_differences(masses, 6, [&](const delta::Params<double>& p, Eigen::VectorXd& f) {
      std::array<double, 6> Q{};
      if (delta::inverse_dynamics_joint(p, in, Q) != Status::ok) return false;
      f = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(Q.data());
      return true;
    })));
    // the reference's virtual-power formulation, its state by trilateration (the masses move no pose)
    worst_reference = std::max(worst_reference, relative_error(got, reference_derivatives(masses, 6, [&](const ref::Params& p, Eigen::VectorXd& f) {
      ref::State state;
      if (!ref::state_from_joints(p, s.q, s.qd, s.qdd, state)) return false;
      const ref::Forces forces = ref::inverse_dynamics_virtual_power(p, state, ref::RodModel::lumped);
      f.resize(6);
      f << forces.Q, forces.lambda;
      return true;
    })));
  }
  EXPECT_LE(worst_emitted, 1e-7);
  EXPECT_LE(worst_reference, 1e-8);
  std::printf("inverse_dynamics_joint_sensitivity: vs central differences %.2e, vs the reference (Richardson) %.2e\n",
              worst_emitted, worst_reference);
}

}  // namespace
