// mechgen simulate: the motion of a model under given actuator forces, integrated with a fixed
// step over the actuated coordinates (runtime/mechgen/simulate.hpp) through the model's compiled
// kernels (its shared library, as eval finds it). Each evaluation of the accelerations is
// forward_dynamics_joint from a warm start (the last dependent coordinates); after each step the
// dependent coordinates come from warm-started forward_kinematics and their rates from
// forward_velocity, so that the state stays on the closure. CSV out, one row per output step.
#include "load/loader.hpp"
#include "output_file.hpp"
#include "progress.hpp"
#include "simulate_setup.hpp"

#include <mechgen/simulate.hpp>
#include <mechgen/trajectory.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>

namespace mechgen::cli {

namespace {

void write_number(std::ostream& out, double value) { out << csv_number(value) << ','; }

/// One simulation with N actuated coordinates.
template <std::size_t N>
class Simulation {
 public:
  using State = MotionState<double, N>;
  using Vector = std::array<double, N>;

  Simulation(const Setup& setup, std::ostream& out) : s_(setup), out_(out) {}

  int run() {
    State state;
    std::copy(s_.initial_q.begin(), s_.initial_q.end(), state.q.begin());
    std::copy(s_.initial_q_d.begin(), s_.initial_q_d.end(), state.q_d.begin());
    dependent_ = s_.home_dependent;
    dependent_d_.assign(dependent_.size(), 0.0);
    write_header();
    Status status = settle(state);
    if (status == Status::ok) status = write_row(state);
    written_initial_ = status == Status::ok;
    if (status == Status::ok) status = integrate_all(state);
    if (status != Status::ok) return report_failure(state, status);
    if (!out_.flush()) throw IoError("cannot write " + s_.options.output + ": the stream failed");
    return success;
  }

 private:
  /// Every step from `state` on (a progress bar on stderr while it runs, erased before any message).
  Status integrate_all(State& state) {
    Progress progress("mechgen simulate", static_cast<std::size_t>(s_.steps), "steps");
    auto acceleration = [this](double t, const Vector& q, const Vector& q_d, Vector& q_dd) {
      return accelerations(t, q, q_d, q_dd);
    };
    long step = 0;
    auto after_step = [&](const State& now) {
      ++step;
      Status ok = settle(now);
      if (ok == Status::ok && (step % s_.options.every == 0 || step == s_.steps)) ok = write_row(now);
      progress.update(static_cast<std::size_t>(step));
      return ok;
    };
    return integrate(s_.options.integrator, state, s_.options.dt, s_.steps, acceleration, after_step);
  }

  /// Calls a kernel on the current slots, by its table entry or its warm-start entry point
  /// (from the last dependent coordinates), remembering which one failed.
  Status call(const GatheredKernel& kernel, WarmKernel warm, double* out) { return call(kernel, warm, slots_, out); }

  /// The same on other slot values (the reference motion's, for the inverse dynamics).
  Status call(const GatheredKernel& kernel, WarmKernel warm, const std::vector<double>& values, double* out) {
    in_.resize(kernel.from.size());
    for (std::size_t i = 0; i < in_.size(); ++i) in_[i] = values[kernel.from[i]];
    const int code = warm ? warm(s_.parameters.data(), in_.data(), dependent_.data(), out)
                          : kernel.info->run_d(s_.parameters.data(), in_.data(), out);
    if (code != MECHGEN_OK) failed_ = kernel.info->name;
    return static_cast<Status>(code);
  }

  /// Puts q (and q̇, Q when given) into their slots: q, x, q̇, ẋ, Q.
  void fill_slots(const Vector& q, const Vector* q_d, const Vector* force) {
    const std::size_t m = s_.dependent_count;
    slots_.resize(3 * N + 2 * m);
    std::copy(q.begin(), q.end(), slots_.begin());
    std::copy(dependent_.begin(), dependent_.end(), slots_.begin() + N);
    if (q_d) std::copy(q_d->begin(), q_d->end(), slots_.begin() + N + m);
    std::copy(dependent_d_.begin(), dependent_d_.end(), slots_.begin() + 2 * N + m);
    if (force) std::copy(force->begin(), force->end(), slots_.begin() + 2 * N + 2 * m);
  }

  Status forces(double t, const Vector& q, const Vector& q_d, Vector& force) {
    switch (s_.options.forces) {
      case ForceMode::free:
        force.fill(0.0);
        return Status::ok;
      case ForceMode::table:
        if (interpolate_table(s_.force_table.data(), s_.force_table.size() / (N + 1), t, force) == Status::ok)
          return Status::ok;
        failed_ = "the forces table";
        return Status::non_finite;
      case ForceMode::hold: {
        PdGains<double, N> gains;
        gains.kp.fill(s_.options.kp);
        gains.kd.fill(s_.options.kd);
        Vector q_ref{}, feed_forward{};
        std::copy(s_.initial_q.begin(), s_.initial_q.end(), q_ref.begin());
        std::copy(s_.hold_forces.begin(), s_.hold_forces.end(), feed_forward.begin());
        pd_control(gains, q_ref, Vector{}, feed_forward, q, q_d, force);
        return Status::ok;
      }
      case ForceMode::track:
        return tracking_forces(t, q, q_d, force);
    }
    return Status::non_finite;
  }

  /// PD on the cubic move from the initial pose to the target (runtime/mechgen/trajectory.hpp's rest-to-rest
  /// cubic, one per actuated coordinate), plus the inverse dynamics of the move as feed-forward (computed torque).
  Status tracking_forces(double t, const Vector& q, const Vector& q_d, Vector& force) {
    Vector q_ref{}, q_d_ref{};
    reference_.assign(3 * N, 0.0);
    for (std::size_t i = 0; i < N; ++i) {
      const CubicSample<double> r = cubic_law(CubicLaw<double>{s_.initial_q[i], s_.target_q[i], 0.0, s_.options.move_time}, t);
      q_ref[i] = reference_[i] = r.alpha;
      q_d_ref[i] = reference_[N + i] = r.alpha_d;
      reference_[2 * N + i] = r.alpha_dd;
    }
    tracking_out_.resize(static_cast<std::size_t>(s_.kernels.inverse_dynamics.info->n_out));  // allocates once
    const Status status = call(s_.kernels.inverse_dynamics, s_.kernels.inverse_dynamics_warm, reference_, tracking_out_.data());
    if (status != Status::ok) return status;
    PdGains<double, N> gains;
    gains.kp.fill(s_.options.kp);
    gains.kd.fill(s_.options.kd);
    Vector feed_forward{};
    std::copy(tracking_out_.begin(), tracking_out_.begin() + N, feed_forward.begin());
    pd_control(gains, q_ref, q_d_ref, feed_forward, q, q_d, force);
    return Status::ok;
  }

  Status accelerations(double t, const Vector& q, const Vector& q_d, Vector& q_dd) {
    Vector force{};
    const Status status = forces(t, q, q_d, force);
    if (status != Status::ok) return status;
    fill_slots(q, &q_d, &force);
    dynamics_out_.resize(static_cast<std::size_t>(s_.kernels.dynamics.info->n_out));
    const Status solved = call(s_.kernels.dynamics, s_.kernels.dynamics_warm, dynamics_out_.data());
    if (solved == Status::ok) std::copy(dynamics_out_.begin(), dynamics_out_.begin() + N, q_dd.begin());
    return solved;
  }

  /// The dependent coordinates and rates of `state`, from the previous ones as the warm start.
  Status settle(const State& state) {
    std::vector<double> solved(s_.dependent_count), rates(s_.dependent_count);
    fill_slots(state.q, &state.q_d, nullptr);
    Status status = call(s_.kernels.kinematics, s_.kernels.kinematics_warm, solved.data());
    if (status != Status::ok) return status;
    dependent_ = solved;
    fill_slots(state.q, &state.q_d, nullptr);
    status = call(s_.kernels.velocity, nullptr, rates.data());
    if (status == Status::ok) dependent_d_ = rates;
    return status;
  }

  void write_header() {
    for (const std::string& name : s_.column_names) out_ << name << ',';
    out_ << "status\n";
  }

  Status write_row(const State& state) {
    Vector force{};
    Status status = forces(state.t, state.q, state.q_d, force);
    std::vector<double> energy(2), closure(s_.closure_count);
    fill_slots(state.q, &state.q_d, &force);
    if (status == Status::ok) status = call(s_.kernels.closure, nullptr, closure.data());
    if (status == Status::ok) status = call(s_.kernels.energy, nullptr, energy.data());
    if (status != Status::ok) return status;
    double residual = 0;
    for (double gamma : closure) residual = std::max(residual, std::fabs(gamma));
    write_number(out_, state.t);
    for (double v : state.q) write_number(out_, v);
    for (double v : dependent_) write_number(out_, v);
    for (double v : state.q_d) write_number(out_, v);
    for (double v : dependent_d_) write_number(out_, v);
    for (double v : force) write_number(out_, v);
    for (double v : {energy[0], energy[1], energy[0] + energy[1], residual}) write_number(out_, v);
    out_ << "ok\n";
    return Status::ok;
  }

  /// A last row with the time of the step that failed and the status; the message on stderr.
  int report_failure(const State& last_ok, Status status) {
    const double t = last_ok.t + (written_initial_ ? s_.options.dt : 0.0);
    const std::string when = csv_number(t);
    out_ << when;
    for (std::size_t i = 1; i < s_.column_names.size(); ++i) out_ << ',';
    out_ << ',' << to_string(status) << '\n';
    out_.flush();
    std::cerr << "mechgen: error: at t = " << when << " s: " << failed_ << " returned " << to_string(status) << '\n';
    return failure;
  }

  const Setup& s_;
  std::ostream& out_;
  std::vector<double> dependent_, dependent_d_;  ///< x and ẋ of the last settled state
  std::vector<double> slots_, in_, dynamics_out_, reference_, tracking_out_;
  std::string failed_ = "the integrator (the new state is not finite)";
  bool written_initial_ = false;
};

template <std::size_t N>
int dispatch(const Setup& setup, std::ostream& out) {
  if constexpr (N == 0) {
    throw UsageError("simulate handles 1 to " + std::to_string(max_simulated_coordinates) + " actuated coordinates");
  } else {
    if (setup.initial_q.size() == N) return Simulation<N>(setup, out).run();
    return dispatch<N - 1>(setup, out);
  }
}

}  // namespace

int simulate(const std::vector<std::string>& args) {
  const SimulateOptions options = parse_simulate_options(args);
  const Model model = load_model(options.model);
  const Setup setup = prepare_simulation(model, options);
  // The file appears when the run is over (also one a kernel stopped, whose rows up to the failure
  // it holds, as eval keeps a table with failed rows); an exception on the way leaves none.
  OutputFile output(options.output);
  const int result = dispatch<max_simulated_coordinates>(setup, output.stream());
  output.commit();
  return result;
}

}  // namespace mechgen::cli
