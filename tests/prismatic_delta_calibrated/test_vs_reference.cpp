// The calibrated delta's kinematics kernels against the independent reference
// (tests/reference/calibrated_delta_reference.hpp: per-tower trilateration in long double) at
// random trims of up to 2 mm and 1° (and bed slopes up to 1 %), and the probe generator's
// promise: at its carriage positions the true geometry's nozzle is on the bed.
#include <prismatic_delta_calibrated/mechgen_prismatic_delta_calibrated.h>
#include <prismatic_delta_calibrated/prismatic_delta_calibrated.hpp>

#include "../support/delta_antiparallel_rods.hpp"
#include "calibrated_delta_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

namespace ref = reference::calibrated_delta;

/// Random trims: angles ±1°, lengths ±2 mm, slopes ±1 %.
ref::Geometry random_geometry(std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1, 1);
  ref::Geometry g;
  for (int i = 0; i < 3; ++i) {
    g.da[i] = unit(rng) * ref::pi / 180;
    g.dr[i] = unit(rng) * 0.002;
    g.dl[i] = unit(rng) * 0.002;
    g.e[i] = unit(rng) * 0.002;
  }
  g.tilt_x = unit(rng) * 0.01;
  g.tilt_y = unit(rng) * 0.01;
  return g;
}

/// The model's parameter array for a reference geometry, by the table's names.
std::vector<double> parameters(const ref::Geometry& g) {
  const mechgen_model_info& m = mechgen_prismatic_delta_calibrated_model;
  std::vector<double> p(m.param_defaults, m.param_defaults + m.n_params);
  for (int i = 0; i < m.n_params; ++i) {
    const std::string name = m.param_names[i];
    auto set = [&](const char* base, const std::array<ref::real, 3>& v) {
      for (int k = 0; k < 3; ++k)
        if (name == base + std::to_string(k + 1)) p[i] = static_cast<double>(v[k]);
    };
    set("da", g.da), set("dr", g.dr), set("dl", g.dl), set("e", g.e);
    if (name == "tilt_x") p[i] = static_cast<double>(g.tilt_x);
    if (name == "tilt_y") p[i] = static_cast<double>(g.tilt_y);
  }
  return p;
}

TEST(PrismaticDeltaCalibrated, KinematicsMatchTheReferenceAtRandomTrims) {
  std::mt19937 rng(1616);
  std::uniform_real_distribution<double> disc(-0.06, 0.06), height(0.0, 0.15);
  double worst_fk = 0, worst_ik = 0;
  for (int n = 0; n < 500; ++n) {
    const ref::Geometry g = random_geometry(rng);
    const std::vector<double> p = parameters(g);
    const double task[3] = {disc(rng), disc(rng), 0.03 + height(rng)};
    ref::Vec3 q_ref;
    ASSERT_TRUE(ref::carriages(g, task[0], task[1], task[2], q_ref));
    double q[3];
    ASSERT_EQ(mechgen_prismatic_delta_calibrated_inverse_kinematics_d(p.data(), task, q), 0);
    for (int i = 0; i < 3; ++i) worst_ik = std::max(worst_ik, std::abs(q[i] - static_cast<double>(q_ref[i])));
    ref::Vec3 x_ref;
    ASSERT_TRUE(ref::platform(g, q_ref, x_ref));
    const double q_in[3] = {static_cast<double>(q_ref[0]), static_cast<double>(q_ref[1]), static_cast<double>(q_ref[2])};
    double x[3];
    ASSERT_EQ(mechgen_prismatic_delta_calibrated_forward_kinematics_d(p.data(), q_in, x), 0);
    for (int i = 0; i < 3; ++i) {
      worst_fk = std::max(worst_fk, std::abs(x[i] - static_cast<double>(x_ref[i])));
      // the reference's own round trip: its trilateration inverts its inverse kinematics
      ASSERT_NEAR(static_cast<double>(x_ref[i]), task[i], 1e-15);
    }
  }
  std::printf("largest |difference| over 500 geometries: inverse %.2g m, forward %.2g m\n", worst_ik, worst_fk);
  EXPECT_LE(worst_ik, 1e-14);
  EXPECT_LE(worst_fk, 1e-14);
}

TEST(PrismaticDeltaCalibrated, ProbesPutTheTrueNozzleOnTheBed) {
  std::mt19937 rng(7);
  const ref::Geometry nominal;
  const ref::Geometry truth = random_geometry(rng);
  std::vector<ref::Probe> probes;
  ASSERT_TRUE(ref::make_probes(nominal, truth, 16, 0.07L, 0, 1, probes));
  ASSERT_EQ(probes.size(), 16u);
  const std::vector<double> p = parameters(truth);
  for (const ref::Probe& probe : probes) {
    const double q[3] = {static_cast<double>(probe.q[0]), static_cast<double>(probe.q[1]), static_cast<double>(probe.q[2])};
    double x[3];
    ASSERT_EQ(mechgen_prismatic_delta_calibrated_forward_kinematics_d(p.data(), q, x), 0);
    EXPECT_NEAR(x[2] - 0.030, 0.0, 1e-15);  // z − PQ: the nozzle on the bed
  }
}

}  // namespace

// Issue 12: the calibrated delta at zero trims at the symmetric delta's exactly singular state
// (rods 1 and 2 antiparallel, support/delta_antiparallel_rods.hpp, built from the symmetric
// reference's geometry): every kernel that solves with Γ_dep or Γ_depᵀ returns `singular`, the
// determinant being a few units of rounding (far below √ε of Hadamard's bound).
namespace {

TEST(CalibratedDeltaSingular, ForceKernelsReturnSingularWhereTwoRodsAreAntiparallel) {
  namespace cd = mechgen::prismatic_delta_calibrated;
  const reference::prismatic_delta::Params rp;
  const std::array<double, 6> s = delta_singular::antiparallel_rods(rp);
  const cd::Params<double> p;  // zero trims
  ASSERT_EQ(p.s_B, rp.s_B);
  ASSERT_EQ(p.l, rp.l);
  std::array<double, 3> gamma{};
  ASSERT_EQ(cd::closure(p, s, gamma), mechgen::Status::ok);
  for (double g : gamma) EXPECT_LE(std::fabs(g), 1e-16);
  std::array<double, 18> full{s[0], s[1], s[2], s[3], s[4], s[5]};
  full[17] = 1;
  std::array<double, 6> out{7, 7, 7, 7, 7, 7};
  EXPECT_EQ(cd::inverse_dynamics(p, full, out), mechgen::Status::singular) << "Q1 = " << out[0];
  std::array<double, 15> with_forces{s[0], s[1], s[2], s[3], s[4], s[5]};
  with_forces[12] = 1;
  EXPECT_EQ(cd::forward_dynamics(p, with_forces, out), mechgen::Status::singular);
  std::array<double, 9> M{};
  EXPECT_EQ(cd::mass_matrix(p, s, M), mechgen::Status::singular);
  for (double v : out) EXPECT_EQ(v, 7) << "outputs are written only on ok";
}

}  // namespace
