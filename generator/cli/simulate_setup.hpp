// mechgen simulate: its options, and what a run needs before it starts — the model's compiled
// kernels (checked against its coordinates), the parameters, the initial state and the forces.
#pragma once

#include "cli.hpp"

#include <mechgen/simulate.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace mechgen::cli {

/// How the actuator forces are chosen: zero (the motors disabled), a time table, a PD law
/// holding the initial pose (with the static forces there as feed-forward), or a PD law tracking
/// a cubic move from the initial pose to a target (with the inverse dynamics as feed-forward).
enum class ForceMode { free, table, hold, track };

struct SimulateOptions {
  std::string model, kernels, output = "-", forces_file;
  ForceMode forces = ForceMode::free;
  Integrator integrator = Integrator::rk4;
  double duration = 1.0;  ///< [s]
  double dt = 1e-3;       ///< [s]
  double kp = 100.0;      ///< PD stiffness of --hold and --track, per actuated coordinate
  double kd = 10.0;       ///< PD damping of --hold and --track
  double move_time = -1;  ///< --track: the move's duration [s] (negative: the whole run)
  long long every = 1;    ///< write every this many steps (and the last)
  std::vector<std::string> parameters;  ///< --set NAME=VALUE
  std::vector<std::string> initial;     ///< --set-initial NAME=VALUE (actuated q or q_d)
  std::vector<std::string> targets;     ///< --target NAME=VALUE (actuated q), for --track
};

/// A compiled kernel and where each of its inputs comes from: an index into the run's slots
/// q (n), x (m), q̇ (n), ẋ (m), Q (n) — a kernel takes only the inputs its expressions use.
struct GatheredKernel {
  const mechgen_kernel_info* info = nullptr;
  std::vector<std::size_t> from;
};

/// The compiled kernels a run calls; the warm-start entry points may be null.
struct SimulationKernels {
  GatheredKernel dynamics;    ///< forward_dynamics_joint: q̈ first
  GatheredKernel kinematics;  ///< forward_kinematics: x
  GatheredKernel velocity;    ///< forward_velocity: ẋ
  GatheredKernel energy;      ///< T, U
  GatheredKernel closure;     ///< Γ
  GatheredKernel inverse_dynamics;  ///< --track: inverse_dynamics_joint, from q, q̇, q̈ (its own slots)
  WarmKernel dynamics_warm = nullptr, kinematics_warm = nullptr, inverse_dynamics_warm = nullptr;
};

struct Setup {
  SimulateOptions options;
  SimulationKernels kernels;
  std::vector<double> parameters;
  std::vector<double> initial_q, initial_q_d;  ///< actuated coordinates and rates at t = 0
  std::vector<double> home_dependent;          ///< the warm start of the first forward kinematics
  std::vector<double> hold_forces;             ///< --hold: the static forces at the initial pose
  std::vector<double> target_q;                ///< --track: where the cubic move ends
  std::vector<double> force_table;             ///< --forces: rows of time, Q1..Qn
  std::size_t closure_count = 0;
  std::size_t dependent_count = 0;
  long steps = 0;
  std::vector<std::string> column_names;  ///< the CSV columns before `status`
};

/// simulate instantiates its integrator for each number of actuated coordinates up to this.
inline constexpr std::size_t max_simulated_coordinates = 12;

SimulateOptions parse_simulate_options(const std::vector<std::string>& args);

/// Loads the compiled kernels and everything else a run needs; throws a UsageError for bad
/// options or a bad forces table, an IoError for a forces file that cannot be read, and
/// std::runtime_error when the model has no compiled kernels fit to simulate it.
Setup prepare_simulation(const Model& model, const SimulateOptions& options);

}  // namespace mechgen::cli
