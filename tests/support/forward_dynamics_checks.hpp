// check_ tier, shared by every model's forward dynamics test: the emitted forward dynamics and the
// emitted inverse dynamics are inverses of each other (full state and joint state), and the emitted
// reduced mass matrix is ∂Q/∂q̈_ind of the joint inverse dynamics (which is affine in q̈_ind, so
// the difference of two evaluations is exact up to rounding) and symmetric positive definite.
//
// A model's test supplies its emitted kernels through a struct K with n (actuated), m (dependent),
// joint_out (outputs of inverse_dynamics_joint: Q first, λ last) and static functions of the same
// names as the kernels, on the model's default parameters; states come from the test (drawn from
// the independent reference), as FullState<K> in [actuated; dependent] order.
#pragma once

#include <mechgen/status.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

namespace forward_dynamics_checks {

template <class K>
struct FullState {
  static constexpr int N = K::n + K::m;
  std::array<double, N> q{}, q_d{}, q_dd{};
};

/// max_i |got_i − want_i| / max_i |want_i| over the first `count` entries of both.
template <class A, class B>
double relative(const A& got, const B& want, size_t from, size_t count) {
  double scale = 1e-300, worst = 0;
  for (size_t i = from; i < from + count; ++i) scale = std::max(scale, std::fabs(static_cast<double>(want[i])));
  for (size_t i = from; i < from + count; ++i) worst = std::max(worst, std::fabs(got[i] - want[i]));
  return worst / scale;
}

/// The largest relative differences seen over the states, and the smallest eigenvalue of M_r
/// relative to its largest.
struct Worst {
  double forward_of_inverse = 0, forward_of_inverse_lambda = 0;  // FD(ID(q̈)) vs q̈, λ
  double inverse_of_forward = 0, inverse_of_forward_lambda = 0;  // ID(FD(Q)) vs Q, λ
  double joint_forward_of_inverse = 0, joint_forward_of_inverse_lambda = 0, joint_inverse_of_forward = 0;
  double mass_vs_differences = 0, asymmetry = 0;
  double smallest_eigenvalue_ratio = 1e300;
  bool cholesky_failed = false;
  int not_ok = 0;  // kernels that returned a status other than ok
};

template <class K>
class Checker {
 public:
  static constexpr int n = K::n, m = K::m, N = n + m;
  using State = FullState<K>;

  void run(const State& s, std::mt19937& rng) {
    full_state_round_trips(s, rng);
    joint_state_round_trips(s, rng);
    mass_matrix(s);
  }
  const Worst& worst() const { return worst_; }

 private:
  bool ok(mechgen::Status status) {
    if (status == mechgen::Status::ok) return true;
    ++worst_.not_ok;
    return false;
  }
  static void update(double& worst, double value) { worst = std::max(worst, value); }

  /// Actuator forces near those of the state's own motion (the first n of `forces`): its Q plus
  /// as much again at random.
  template <class Forces>
  std::array<double, n> other_forces(const Forces& forces, std::mt19937& rng) {
    std::uniform_real_distribution<double> unit(-1, 1);
    double scale = 0;
    for (int i = 0; i < n; ++i) scale = std::max(scale, std::fabs(forces[i]));
    std::array<double, n> other{};
    for (int i = 0; i < n; ++i) other[i] = forces[i] + scale * unit(rng);
    return other;
  }

  void full_state_round_trips(const State& s, std::mt19937& rng) {
    std::array<double, 3 * N> id_in{};
    std::copy(s.q.begin(), s.q.end(), id_in.begin());
    std::copy(s.q_d.begin(), s.q_d.end(), id_in.begin() + N);
    std::copy(s.q_dd.begin(), s.q_dd.end(), id_in.begin() + 2 * N);
    std::array<double, N> id_out{};
    if (!ok(K::inverse_dynamics(id_in, id_out))) return;
    std::array<double, 2 * N + n> fd_in{};
    std::copy(id_in.begin(), id_in.begin() + 2 * N, fd_in.begin());
    std::copy(id_out.begin(), id_out.begin() + n, fd_in.begin() + 2 * N);
    std::array<double, N> fd_out{};
    if (!ok(K::forward_dynamics(fd_in, fd_out))) return;
    update(worst_.forward_of_inverse, relative(fd_out, s.q_dd, 0, n));
    update(worst_.forward_of_inverse_lambda, relative(fd_out, id_out, n, m));
    // the other way: forces → accelerations → the same forces, completed by the forward acceleration map
    const std::array<double, n> Q = other_forces(id_out, rng);
    std::copy(Q.begin(), Q.end(), fd_in.begin() + 2 * N);
    if (!ok(K::forward_dynamics(fd_in, fd_out))) return;
    std::array<double, N + 2 * n> fa_in{};  // q_ind, q_dep, q_ind_d, q_ind_dd
    std::copy(s.q.begin(), s.q.end(), fa_in.begin());
    std::copy(s.q_d.begin(), s.q_d.begin() + n, fa_in.begin() + N);
    std::copy(fd_out.begin(), fd_out.begin() + n, fa_in.begin() + N + n);
    std::array<double, m> dependent{};
    if (!ok(K::forward_acceleration(fa_in, dependent))) return;
    std::copy(fd_out.begin(), fd_out.begin() + n, id_in.begin() + 2 * N);
    std::copy(dependent.begin(), dependent.end(), id_in.begin() + 2 * N + n);
    if (!ok(K::inverse_dynamics(id_in, id_out))) return;
    update(worst_.inverse_of_forward, relative(id_out, Q, 0, n));
    update(worst_.inverse_of_forward_lambda, relative(id_out, fd_out, n, m));
  }

  void joint_state_round_trips(const State& s, std::mt19937& rng) {
    std::array<double, 3 * n> id_in{};
    for (int i = 0; i < n; ++i) id_in[i] = s.q[i], id_in[n + i] = s.q_d[i], id_in[2 * n + i] = s.q_dd[i];
    std::array<double, K::joint_out> id_out{};
    if (!ok(K::inverse_dynamics_joint(id_in, id_out))) return;
    std::array<double, 3 * n> fd_in = id_in;
    std::copy(id_out.begin(), id_out.begin() + n, fd_in.begin() + 2 * n);
    std::array<double, N> fd_out{};
    if (!ok(K::forward_dynamics_joint(fd_in, fd_out))) return;
    update(worst_.joint_forward_of_inverse, relative(fd_out, s.q_dd, 0, n));
    std::array<double, m> lambda_fd{}, lambda_id{};  // λ: after the accelerations, after Q and its shares
    std::copy(fd_out.begin() + n, fd_out.end(), lambda_fd.begin());
    std::copy(id_out.end() - m, id_out.end(), lambda_id.begin());
    update(worst_.joint_forward_of_inverse_lambda, relative(lambda_fd, lambda_id, 0, m));
    const std::array<double, n> Q = other_forces(id_out, rng);
    std::copy(Q.begin(), Q.end(), fd_in.begin() + 2 * n);
    if (!ok(K::forward_dynamics_joint(fd_in, fd_out))) return;
    std::copy(fd_out.begin(), fd_out.begin() + n, id_in.begin() + 2 * n);
    if (!ok(K::inverse_dynamics_joint(id_in, id_out))) return;
    update(worst_.joint_inverse_of_forward, relative(id_out, Q, 0, n));
  }

  /// M_r against (Q(q̈_ind = e_j) − Q(q̈_ind = −e_j)) / 2 of the joint inverse dynamics.
  void mass_matrix(const State& s) {
    std::array<double, N> pose{};
    std::copy(s.q.begin(), s.q.end(), pose.begin());
    std::array<double, n * n> M{};
    if (!ok(K::mass_matrix(pose, M))) return;
    Eigen::Matrix<double, n, n> emitted, differences;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) emitted(i, j) = M[i * n + j];
    for (int j = 0; j < n; ++j) {
      std::array<double, 3 * n> in{};
      for (int i = 0; i < n; ++i) in[i] = s.q[i], in[n + i] = s.q_d[i];
      std::array<double, K::joint_out> plus{}, minus{};
      in[2 * n + j] = 1;
      if (!ok(K::inverse_dynamics_joint(in, plus))) return;
      in[2 * n + j] = -1;
      if (!ok(K::inverse_dynamics_joint(in, minus))) return;
      for (int i = 0; i < n; ++i) differences(i, j) = (plus[i] - minus[i]) / 2;
    }
    const double scale = emitted.cwiseAbs().maxCoeff();
    update(worst_.mass_vs_differences, (emitted - differences).cwiseAbs().maxCoeff() / scale);
    update(worst_.asymmetry, (emitted - emitted.transpose()).cwiseAbs().maxCoeff() / scale);
    if (Eigen::LLT<Eigen::Matrix<double, n, n>>(emitted).info() != Eigen::Success) worst_.cholesky_failed = true;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, n, n>> eigen(emitted);
    worst_.smallest_eigenvalue_ratio =
        std::min(worst_.smallest_eigenvalue_ratio, eigen.eigenvalues().minCoeff() / eigen.eigenvalues().maxCoeff());
  }

  Worst worst_;
};

}  // namespace forward_dynamics_checks
