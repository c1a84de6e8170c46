// The prismatic delta's emitted dynamics against paper 001 (eqs. 13–17, 20) and an
// independent second method (virtual power): check_ tier on seeded random states and along
// the paper's Lissajous path, exam_ tier for the static identities.
#include <prismatic_delta/prismatic_delta.hpp>

#include "derive/derivation.hpp"
#include "evaluate/evaluate.hpp"
#include "load/loader.hpp"
#include "prismatic_delta_reference.hpp"

#include <mechgen/trajectory.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

namespace {

namespace delta = mechgen::prismatic_delta;
namespace ref = reference::prismatic_delta;
using mechgen::Status;
using Vec3 = Eigen::Vector3d;

/// Seeded consistent states in the Kossel's print volume with brisk motions.
std::vector<ref::State> states(const ref::Params& p, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1), height(0.03, 0.13);
  std::vector<ref::State> result;
  while (static_cast<int>(result.size()) < count) {
    const double r = 0.085 * std::sqrt(0.5 * (unit(rng) + 1)), phi = M_PI * unit(rng);
    const Vec3 x(r * std::cos(phi), r * std::sin(phi), height(rng));
    ref::State s;
    if (ref::state_from_task(p, x, 0.5 * Vec3(unit(rng), unit(rng), unit(rng)),
                             10 * Vec3(unit(rng), unit(rng), unit(rng)), s))
      result.push_back(s);
  }
  return result;
}

std::array<double, 9> task_input(const ref::State& s) {
  return {s.x[0], s.x[1], s.x[2], s.xd[0], s.xd[1], s.xd[2], s.xdd[0], s.xdd[1], s.xdd[2]};
}
std::array<double, 18> full_input(const ref::State& s) {
  std::array<double, 18> in{};
  for (int i = 0; i < 3; ++i) {
    in[i] = s.q[i], in[3 + i] = s.x[i];
    in[6 + i] = s.qd[i], in[9 + i] = s.xd[i];
    in[12 + i] = s.qdd[i], in[15 + i] = s.xdd[i];
  }
  return in;
}
std::array<double, 9> joint_input(const ref::State& s) {
  return {s.q[0], s.q[1], s.q[2], s.qd[0], s.qd[1], s.qd[2], s.qdd[0], s.qdd[1], s.qdd[2]};
}

double relative(const std::array<double, 6>& got, const ref::Forces& want) {
  double worst = 0;
  for (int i = 0; i < 3; ++i) {
    worst = std::max(worst, std::fabs(got[i] - want.Q[i]) / want.Q.cwiseAbs().maxCoeff());
    worst = std::max(worst, std::fabs(got[3 + i] - want.lambda[i]) / want.lambda.cwiseAbs().maxCoeff());
  }
  return worst;
}

delta::Params<double> emitted(const ref::Params& r) {
  delta::Params<double> p;
  p.s_B = r.s_B, p.s_P = r.s_P, p.l = r.l, p.PQ = r.PQ;
  p.m_cart = r.m_cart, p.m_link = r.m_link, p.m_plat = r.m_plat, p.g = r.g;
  return p;
}

TEST(PrismaticDeltaDynamics, TaskKernelMatchesEqs13And14AndVirtualPower) {
  ref::Params r;
  for (const bool other_geometry : {false, true}) {
    if (other_geometry) r.s_B = 0.3, r.s_P = 0.06, r.l = 0.25, r.m_cart = 0.4, r.m_link = 0.035, r.m_plat = 0.8;
    const delta::Params<double> p = emitted(r);
    for (const ref::State& s : states(r, 1000, 1)) {
      std::array<double, 6> out{};
      ASSERT_EQ(delta::inverse_dynamics_task(p, task_input(s), out), Status::ok);
      EXPECT_LE(relative(out, ref::inverse_dynamics_eq14(r, s)), 1e-10);
      EXPECT_LE(relative(out, ref::inverse_dynamics_virtual_power(r, s, ref::RodModel::lumped)), 1e-10);
    }
  }
}

TEST(PrismaticDeltaDynamics, TheThreeInverseDynamicsKernelsAgree) {
  const delta::Params<double> p;
  for (const ref::State& s : states(ref::Params{}, 1000, 2)) {
    std::array<double, 6> task{}, full{}, joint{};
    ASSERT_EQ(delta::inverse_dynamics_task(p, task_input(s), task), Status::ok);
    ASSERT_EQ(delta::inverse_dynamics(p, full_input(s), full), Status::ok);
    ASSERT_EQ(delta::inverse_dynamics_joint(p, joint_input(s), joint), Status::ok);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(full[i], task[i], 1e-10 * std::fabs(task[i]) + 1e-12);
      EXPECT_NEAR(joint[i], task[i], 1e-9 * std::fabs(task[i]) + 1e-12);
    }
  }
}

TEST(PrismaticDeltaDynamics, ForceDerivativeInAccelerationIsTheReducedMassMatrix) {
  const ref::Params r;
  const delta::Params<double> p;
  for (const ref::State& s : states(r, 200, 3)) {
    // reduced mass matrix of the lumped model: m_c I + M_p Hᵀ H, ẋ = H q̇ (eq. 4)
    const Eigen::Matrix3d H =
        ref::jacobian_x(r, s.q, s.x).partialPivLu().solve(ref::jacobian_q(r, s.q, s.x));
    const Eigen::Matrix3d M = ref::lumped_cart_mass(r) * Eigen::Matrix3d::Identity() +
                              ref::lumped_platform_mass(r) * H.transpose() * H;
    std::array<double, 6> base{};
    ASSERT_EQ(delta::inverse_dynamics_joint(p, joint_input(s), base), Status::ok);
    for (int j = 0; j < 3; ++j) {
      std::array<double, 9> in = joint_input(s);
      in[6 + j] += 1.0;  // Q is affine in q̈: the difference is the column, exactly
      std::array<double, 6> moved{};
      ASSERT_EQ(delta::inverse_dynamics_joint(p, in, moved), Status::ok);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(moved[i] - base[i], M(i, j), 1e-9 * M.cwiseAbs().maxCoeff());
    }
  }
}

TEST(PrismaticDeltaDynamics, StaticForcesOfEqs16And17) {
  const ref::Params r;
  const delta::Params<double> p;
  // eq. 16: at rest in the centre, every actuator carries g (2 m_link + m_cart + m_plat/3)
  const double central = r.g * (2 * r.m_link + r.m_cart + r.m_plat / 3);
  EXPECT_NEAR(central, 4.4799, 1e-4);
  for (const double z : {0.0, 0.05, 0.12}) {
    std::array<double, 3> Q{};
    ASSERT_EQ(delta::static_forces(p, {0, 0, z}, Q), Status::ok);
    for (double q : Q) EXPECT_NEAR(q, central, 1e-12);
  }
  // eq. 17: anywhere at rest the sum is the suspended weight (6 m_link + m_plat + 3 m_cart) g
  const double weight = (6 * r.m_link + r.m_plat + 3 * r.m_cart) * r.g;
  EXPECT_NEAR(weight, 13.4397, 1e-4);
  for (const ref::State& s : states(r, 1000, 4)) {
    std::array<double, 3> Q{};
    ASSERT_EQ(delta::static_forces(p, {s.x[0], s.x[1], s.x[2]}, Q), Status::ok);
    EXPECT_NEAR(Q[0] + Q[1] + Q[2], weight, 1e-11);
    const Vec3 want = ref::static_forces(r, s.q, s.x);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(Q[i], want[i], 1e-11);
  }
}

TEST(PrismaticDeltaDynamics, EnergyPowerAndRodTensionMatchTheReference) {
  const ref::Params r;
  const delta::Params<double> p;
  for (const ref::State& s : states(r, 1000, 5)) {
    std::array<double, 12> e_in{};
    for (int i = 0; i < 3; ++i) e_in[i] = s.q[i], e_in[3 + i] = s.x[i], e_in[6 + i] = s.qd[i], e_in[9 + i] = s.xd[i];
    std::array<double, 2> TU{};
    ASSERT_EQ(delta::energy(p, e_in, TU), Status::ok);
    EXPECT_NEAR(TU[0], ref::kinetic_energy(r, s.qd, s.xd, ref::RodModel::lumped), 1e-14);
    EXPECT_NEAR(TU[1], ref::potential_energy(r, s.q, s.x), 1e-14);
    const ref::Forces f = ref::inverse_dynamics_eq14(r, s);
    std::array<double, 1> P{};
    ASSERT_EQ(delta::power(p, full_input(s), P), Status::ok);
    EXPECT_NEAR(P[0], f.Q.dot(s.qd), 1e-10 * (f.Q.cwiseAbs().maxCoeff() * s.qd.cwiseAbs().maxCoeff()));
    std::array<double, 3> tension{};
    ASSERT_EQ(delta::rod_tension(p, task_input(s), tension), Status::ok);
    const Vec3 want = ref::rod_tension(r, f.lambda);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(tension[i], want[i], 1e-10 * want.cwiseAbs().maxCoeff());
  }
}

/// Along the paper's path (eq. 18 at constant speed, eq. 19), the actuators' power Qᵀq̇ equals
/// d(T+U)/dt computed from the reference energies by a fourth-order central difference in u —
/// independently of Q (paper 001, eq. 20 and Fig. 5).
TEST(PrismaticDeltaDynamics, EnergyBalanceAlongTheLissajousPath) {
  const ref::Params r;
  const delta::Params<double> p;
  const mechgen::LissajousPath<double> path{0.06, 0.06, r.PQ};
  auto state_at = [&](double u, double v, ref::State& s) {
    mechgen::TaskSample<double> m{};
    EXPECT_TRUE(mechgen::constant_speed_sample(path, u, v, m));
    const Vec3 x(m.position[0], m.position[1], m.position[2]);
    const Vec3 xd(m.velocity[0], m.velocity[1], m.velocity[2]);
    const Vec3 xdd(m.acceleration[0], m.acceleration[1], m.acceleration[2]);
    return ref::state_from_task(r, x, xd, xdd, s);
  };
  for (const double v : {0.010, 0.050, 0.200}) {
    double peak = 0, worst = 0;
    const double h = 1e-4;
    for (int k = 1; k < 1000; ++k) {
      const double u = k / 1000.0;
      ref::State s;
      ASSERT_TRUE(state_at(u, v, s));
      auto energy = [&](double w) {
        ref::State t;
        EXPECT_TRUE(state_at(w, v, t));
        return ref::kinetic_energy(r, t.qd, t.xd, ref::RodModel::lumped) + ref::potential_energy(r, t.q, t.x);
      };
      mechgen::PathRates<double> rates{};
      ASSERT_TRUE(mechgen::constant_speed_rates(mechgen::lissajous(path, u), v, rates));
      const double dE_du = (-energy(u + 2 * h) + 8 * energy(u + h) - 8 * energy(u - h) + energy(u - 2 * h)) / (12 * h);
      std::array<double, 6> out{};
      ASSERT_EQ(delta::inverse_dynamics_task(p, task_input(s), out), Status::ok);
      const double power = out[0] * s.qd[0] + out[1] * s.qd[1] + out[2] * s.qd[2];
      peak = std::max(peak, std::fabs(power));
      worst = std::max(worst, std::fabs(power - dE_du * rates.u_d));
    }
    std::printf("v = %.0f mm/s: peak power %.4g W, largest |Qᵀq̇ − d(T+U)/dt| %.3g W (%.2g of peak)\n",
                v * 1e3, peak, worst, worst / peak);
    EXPECT_LE(worst, 1e-8 * peak) << "v = " << v;
  }
}

/// Uniform rods: the generator's dynamics for `link_model: uniform` (evaluated by GiNaC)
/// against the virtual-power reference, the only other source for them.
TEST(PrismaticDeltaDynamics, UniformRodsMatchVirtualPower) {
  std::ifstream in(std::string(MECHGEN_SOURCE_DIR) + "/models/prismatic_delta.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string lumped = "link_model: lumped";
  ASSERT_NE(yaml.find(lumped), std::string::npos);
  yaml.replace(yaml.find(lumped), lumped.size(), "link_model: uniform");
  const mechgen::Model model = mechgen::parse_model(yaml, "prismatic_delta_uniform.yaml");
  const mechgen::Derivation d = mechgen::derive(model);
  const mechgen::Kernel* kernel = nullptr;
  for (const auto& k : d.kernels)
    if (k.name == "inverse_dynamics_task") kernel = &k;
  ASSERT_NE(kernel, nullptr);
  const ref::Params r;
  const std::vector<double> parameters{r.s_B, r.s_P, r.l, r.PQ, r.m_cart, r.m_link, r.m_plat, r.g};
  double largest_difference_from_lumped = 0;
  for (const ref::State& s : states(r, 100, 6)) {
    const auto in_task = task_input(s);
    std::vector<double> out;
    ASSERT_EQ(mechgen::evaluate_symbolic(model, *kernel, parameters, {in_task.begin(), in_task.end()}, out), Status::ok);
    std::array<double, 6> got{};
    std::copy(out.begin(), out.end(), got.begin());
    EXPECT_LE(relative(got, ref::inverse_dynamics_virtual_power(r, s, ref::RodModel::uniform)), 1e-10);
    const ref::Forces lumped_forces = ref::inverse_dynamics_eq14(r, s);
    for (int i = 0; i < 3; ++i) largest_difference_from_lumped = std::max(largest_difference_from_lumped, std::fabs(got[i] - lumped_forces.Q[i]));
  }
  EXPECT_GT(largest_difference_from_lumped, 1e-4) << "the rod model must make a difference";
}

}  // namespace
