// check_: CaPaMan's parameter-sensitivity kernels (models/capaman.yaml, `sensitivities`) on 200
// seeded asymmetric states: the derivatives d<o>_d<p>, found by name, against central differences
// of the emitted base kernel and against the independent reference (tests/reference/
// capaman_reference.hpp: its own closure and Newton, Newton–Euler and virtual work)
// differentiated by Richardson extrapolation of central differences. Both kernels iterate
// (Newton on the 9 closure equations): the derivatives of the pose come from the implicit
// function theorem at the converged solution.
#include <capaman/capaman.hpp>

#include "capaman_reference.hpp"
#include "richardson.hpp"
#include "../support/sensitivity_check.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

namespace cm = mechgen::capaman;
namespace ref = reference::capaman;
using mechgen::Status;
using sensitivity_check::derivatives;
using sensitivity_check::relative_error;
using Vec3 = Eigen::Vector3d;
constexpr double degree = M_PI / 180;

struct Parameter {
  std::string name;
  double cm::Params<double>::*emitted;
  double ref::Params::*reference;
};

const std::vector<Parameter> geometry = {{"b", &cm::Params<double>::b, &ref::Params::b},
                                         {"h", &cm::Params<double>::h, &ref::Params::h},
                                         {"r_p", &cm::Params<double>::r_p, &ref::Params::r_p}};
const std::vector<Parameter> masses = {{"m", &cm::Params<double>::m, &ref::Params::m},
                                       {"m_b", &cm::Params<double>::m_b, &ref::Params::m_b},
                                       {"m_d", &cm::Params<double>::m_d, &ref::Params::m_d},
                                       {"m_c", &cm::Params<double>::m_c, &ref::Params::m_c}};

std::vector<std::string> names(const std::vector<Parameter>& list) {
  std::vector<std::string> r;
  for (const Parameter& p : list) r.push_back(p.name);
  return r;
}

/// The reference's parameters with one changed; the platform's inertia follows its mass and
/// radius (a thin disc, as models/capaman.yaml writes it).
ref::Params with(const Parameter& parameter, double value) {
  ref::Params p;
  p.*parameter.reference = value;
  p.I_pxx = p.I_pyy = p.m * p.r_p * p.r_p / 4;
  p.I_pzz = p.m * p.r_p * p.r_p / 2;
  return p;
}

struct Draw {
  Vec3 alpha, alpha_d, alpha_dd;
};

std::vector<Draw> asymmetric_states(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(50 * degree, 130 * degree), rate(-3, 3), acc(-30, 30);
  std::vector<Draw> d;
  for (int i = 0; i < count; ++i)
    d.push_back({{angle(rng), angle(rng), angle(rng)}, {rate(rng), rate(rng), rate(rng)}, {acc(rng), acc(rng), acc(rng)}});
  return d;
}

/// Central differences of an emitted base kernel, h = 1e-5 of the parameter: truncation
/// ~(1e-5)²/6 and rounding ~1e-16/1e-5 of the derivative, both ~1e-11 (the rows' scale floor,
/// 1e-3 of the largest, makes that ~1e-8 at worst).
template <typename Kernel>
Eigen::MatrixXd emitted_differences(const std::vector<Parameter>& list, int outputs, Kernel&& kernel) {
  Eigen::MatrixXd D(outputs, static_cast<int>(list.size()));
  for (size_t j = 0; j < list.size(); ++j) {
    cm::Params<double> plus, minus;
    const double h = 1e-5 * plus.*list[j].emitted;
    plus.*list[j].emitted += h;
    minus.*list[j].emitted -= h;
    Eigen::VectorXd f_plus, f_minus;
    EXPECT_TRUE(kernel(plus, f_plus) && kernel(minus, f_minus));
    D.col(static_cast<int>(j)) = (f_plus - f_minus) / (2 * h);
  }
  return D;
}

/// The reference differentiated by Richardson extrapolation, h = 2e-3 of the parameter (its
/// Newton stops at |Γ| ≤ 1e-13: a larger step than the emitted side's keeps that below 1e-10).
template <typename Function>
Eigen::MatrixXd reference_derivatives(const std::vector<Parameter>& list, int outputs, Function&& f) {
  Eigen::MatrixXd D(outputs, static_cast<int>(list.size()));
  for (size_t j = 0; j < list.size(); ++j) {
    const double p0 = ref::Params{}.*list[j].reference;
    Eigen::VectorXd column;
    EXPECT_TRUE(reference::richardson_derivative([&](double value, Eigen::VectorXd& out) { return f(with(list[j], value), out); },
                                                 p0, 2e-3 * p0, column));
    D.col(static_cast<int>(j)) = column;
  }
  return D;
}

TEST(CapamanSensitivity, ForwardKinematicsByTheGeometry) {
  double worst_emitted = 0, worst_reference = 0;
  for (const Draw& s : asymmetric_states(200, 11)) {
    const std::array<double, 3> alpha{s.alpha[0], s.alpha[1], s.alpha[2]};
    std::array<double, 36> out{};
    ASSERT_EQ(cm::forward_kinematics_sensitivity(cm::Params<double>{}, alpha, out), Status::ok);
    std::array<double, 9> pose{};
    ASSERT_EQ(cm::forward_kinematics(cm::Params<double>{}, alpha, pose), Status::ok);
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(out[i], pose[i], 1e-12);
    std::array<double, 36> warm{};  // the warm-start overload, from the solution itself
    ASSERT_EQ(cm::forward_kinematics_sensitivity(cm::Params<double>{}, alpha, pose, warm), Status::ok);
    const Eigen::MatrixXd got = derivatives(cm::forward_kinematics_sensitivity_output_names, out, 9, names(geometry));
    EXPECT_LE(relative_error(derivatives(cm::forward_kinematics_sensitivity_output_names, warm, 9, names(geometry)), got), 1e-9);
    worst_emitted = std::max(worst_emitted, relative_error(got, emitted_differences(geometry, 9, [&](const cm::Params<double>& p, Eigen::VectorXd& f) {
      std::array<double, 9> u{};
      if (cm::forward_kinematics(p, alpha, pose, u) != Status::ok) return false;
      f = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(u.data());
      return true;
    })));
    const ref::Pose start = ref::pose_from_vector(Eigen::Map<const Eigen::Matrix<double, 9, 1>>(pose.data()));
    worst_reference = std::max(worst_reference, relative_error(got, reference_derivatives(geometry, 9, [&](const ref::Params& p, Eigen::VectorXd& f) {
      ref::Pose solved;
      if (!ref::forward_kinematics(p, s.alpha, solved, &start)) return false;
      f = ref::pose_vector(solved);
      return true;
    })));
  }
  EXPECT_LE(worst_emitted, 1e-7);
  EXPECT_LE(worst_reference, 1e-8);
  std::printf("forward_kinematics_sensitivity: vs central differences %.2e, vs the reference (Richardson) %.2e\n",
              worst_emitted, worst_reference);
}

TEST(CapamanSensitivity, JointInverseDynamicsByTheMasses) {
  double worst_emitted = 0, worst_reference = 0;
  for (const Draw& s : asymmetric_states(200, 12)) {
    const std::array<double, 9> in{s.alpha[0],    s.alpha[1],    s.alpha[2],    s.alpha_d[0], s.alpha_d[1],
                                   s.alpha_d[2], s.alpha_dd[0], s.alpha_dd[1], s.alpha_dd[2]};
    std::array<double, 90> out{};
    ASSERT_EQ(cm::inverse_dynamics_joint_sensitivity(cm::Params<double>{}, in, out), Status::ok);
    // Q and its platform's and legs' shares (the multipliers' signs are the model's convention)
    const Eigen::MatrixXd got = derivatives(cm::inverse_dynamics_joint_sensitivity_output_names, out, 9, names(masses));
    worst_emitted = std::max(worst_emitted, relative_error(got, emitted_differences(masses, 9, [&](const cm::Params<double>& p, Eigen::VectorXd& f) {
      std::array<double, 18> Q{};
      if (cm::inverse_dynamics_joint(p, in, Q) != Status::ok) return false;
      f = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(Q.data());
      return true;
    })));
    worst_reference = std::max(worst_reference, relative_error(got, reference_derivatives(masses, 9, [&](const ref::Params& p, Eigen::VectorXd& f) {
      ref::Torques t;
      if (!ref::inverse_dynamics_joint(p, s.alpha, s.alpha_d, s.alpha_dd, t)) return false;
      f.resize(9);
      f << t.Q, t.Q_platform, t.Q_legs;
      return true;
    })));
  }
  EXPECT_LE(worst_emitted, 1e-7);
  EXPECT_LE(worst_reference, 1e-8);
  std::printf("inverse_dynamics_joint_sensitivity: vs central differences %.2e, vs the reference (Richardson) %.2e\n",
              worst_emitted, worst_reference);
}

}  // namespace
