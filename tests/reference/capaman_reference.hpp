// Independent reference for the Cassino Parallel Manipulator (CaPaMan) of Carvalho & Ceccarelli,
// "The Inverse Dynamics of Cassino Parallel Manipulator" (paper 002), written by hand from the
// paper and from textbook mechanics. It must not include generated code nor share the generator's
// derivation (docs/architecture.md, "Invariants"). Write-up: docs/capaman.md.
//
// Conventions as in docs/capaman.md. SI units: m, kg, s, rad, N, N·m, J, W.
//  * Legs k = 0, 1, 2 here are the paper's k = 1, 2, 3, at δ_k = 2πk/3. Leg frame k: origin
//    O_k = r_b X_k (middle of the frame link a_k), X_k = (cos δ_k, sin δ_k, 0) radial,
//    Y_k = (−sin δ_k, cos δ_k, 0) tangential, Z up.
//  * Articulated parallelogram in the plane (Y_k, Z) through O_k: crank b pivots at O_k − (c/2) Y_k,
//    follower d at O_k + (c/2) Y_k, both of length b at the angle α_k from Y_k towards Z; the
//    coupler c translates, its middle at O_k + b r_k with r_k = cos α_k Y_k + sin α_k Z; the
//    vertical rod CB (height h) stands on the coupler's middle; the passive slider SJ moves the ball
//    joint along X_k by s_k:  H_k = O_k + s_k X_k + b cos α_k Y_k + (b sin α_k + h) Z.
//  * Platform: centre H = (x, y, z), rotation R = Rz(yaw)·Ry(pitch)·Rx(roll) (Z-Y-X); ball joint k
//    at H + R r_p u_k with u_k = (cos δ_k, sin δ_k, 0) (= X_k). Closure Γ_k = H + R r_p u_k − H_k
//    (9 equations); dependent coordinates q = (x, y, z, yaw, pitch, roll, s1, s2, s3).
//  * ω is the platform's angular velocity in the base frame; F_k = F_ky Y_k + F_kz Z is the force
//    the leg k exerts ON the platform at H_k (sliders frictionless: no X_k component).
//  * Q_k is the actuator torque on crank k about X_k, positive in the sense of increasing α_k.
//  * Platform inertia (NOT in the paper): thin uniform disc of radius r_p, I_xx = I_yy = m r_p²/4,
//    I_zz = m r_p²/2 in the platform frame, centre of mass at H.
//
// Findings about the paper (derived below and checked in test_capaman_reference.cpp):
//  * Eq. 1 uses the rotation R = Rz(θ)·Ry(π/2 − φ)·Rz(ψ) (φ = elevation of the platform normal,
//    90° = level); with that, only one symbol is wrong: in y the last factor is sin θ, not "sin ϕ".
//    ψ is 0/0 when the platform is level (the paper's own example): only θ + ψ is defined there.
//  * Eq. 5 is right (it is Σ F_k and Σ u_k × F_k written out).
//  * Eq. 7 is the moment of F_k about the crank pivot, as if coupler and rod were welded to the
//    crank. By virtual work (the coupler translates with the crank tip) the platform's share is
//    τ_Pk = F_k · ∂H_k/∂α_k = b (F_kz cos α_k − F_ky sin α_k); eq. 7 adds (c/2) F_kz − h F_ky.
//  * Eq. 10 likewise takes the coupler's weight about the crank pivot, (b cos α + c/2) m_c g instead
//    of b cos α m_c g, leaves out the weight of crank and follower, and its γ (eq. 11) is printed as
//    tg⁻¹(F_y/F_z) — not the direction of the force it multiplies; see legs_share_eq10.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace reference::capaman {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat93 = Eigen::Matrix<double, 9, 3>;

constexpr double kPi = 3.14159265358979323846;

/// Prototype data of §4 (SI) plus the assumed platform inertia. The disc inertia defaults are
/// computed from the defaults of m and r_p; set I_pxx..I_pzz again if you change those.
struct Params {
  double b = 0.080;     ///< [m] crank and follower length b_k
  double h = 0.116;     ///< [m] height of the rod CB above the coupler's middle
  double c = 0.200;     ///< [m] coupler length (= frame link length a_k)
  double r_p = 0.1095;  ///< [m] radius of the ball joints on the platform
  double r_b = 0.1095;  ///< [m] radius of the leg origins O_k on the base
  double m = 2.912;     ///< [kg] movable platform
  double m_b = 0.103;   ///< [kg] crank b_k
  double m_d = 0.103;   ///< [kg] follower d_k
  double m_c = 0.547;   ///< [kg] coupler c_k (with the slider guide; the rod CB is massless)
  double I_Gb = 0.00013;  ///< [kg m²] crank about its centre, about the axis X_k
  double I_Gd = 0.00013;  ///< [kg m²] follower about its centre, about the axis X_k
  double I_Gc = 0.0027;   ///< [kg m²] coupler (translates: never enters the dynamics)
  double g = 9.81;        ///< [m/s²] gravity, along −Z
  double I_pxx = m * r_p * r_p / 4;  ///< [kg m²] platform, body frame (assumption: thin disc)
  double I_pyy = m * r_p * r_p / 4;  ///< [kg m²] platform, body frame (assumption: thin disc)
  double I_pzz = m * r_p * r_p / 2;  ///< [kg m²] platform, body frame (assumption: thin disc)
};

// ---------------------------------------------------------------------------------------------
// Geometry of the legs (§2, Fig. 1)
// ---------------------------------------------------------------------------------------------

/// δ_k [rad] of leg k = 0, 1, 2 (the paper's δ_1..δ_3 = 0, 2π/3, 4π/3, eq. 6).
double leg_angle(int k);

/// X_k: radial unit vector of leg k, the slider's direction (also u_k of eq. 6 without r_p R).
Vec3 leg_x(int k);

/// Y_k: tangential unit vector of leg k, the parallelogram's horizontal axis.
Vec3 leg_y(int k);

/// O_k = r_b X_k [m]: middle of the frame link of leg k.
Vec3 leg_origin(const Params& p, int k);

/// r_k = cos α Y_k + sin α Z: unit vector along crank and follower of leg k at crank angle α [rad].
Vec3 link_direction(int k, double alpha);

/// t_k = ∂r_k/∂α = −sin α Y_k + cos α Z: direction of the crank tip's velocity.
Vec3 link_tangent(int k, double alpha);

/// Crank pivot O_k − (c/2) Y_k [m].
Vec3 crank_pivot(const Params& p, int k);

/// Follower pivot O_k + (c/2) Y_k [m].
Vec3 follower_pivot(const Params& p, int k);

/// Crank tip (= left end of the coupler) [m].
Vec3 crank_tip(const Params& p, int k, double alpha);

/// Follower tip (= right end of the coupler) [m].
Vec3 follower_tip(const Params& p, int k, double alpha);

/// Coupler's middle O_k + b r_k [m] (its mass centre, §3.2; the foot of the rod CB).
Vec3 coupler_centre(const Params& p, int k, double alpha);

/// Crank's mass centre pivot + (b/2) r_k [m] (§3.2: mass centres at the figure centres).
Vec3 crank_centre(const Params& p, int k, double alpha);

/// Follower's mass centre [m].
Vec3 follower_centre(const Params& p, int k, double alpha);

/// Ball-joint centre of leg k, H_k = O_k + s X_k + b cos α Y_k + (b sin α + h) Z [m], for the
/// crank angle α [rad] and the slide s [m].
Vec3 leg_joint(const Params& p, int k, double alpha, double s);

/// ∂H_k/∂α = b t_k [m/rad]: the only way the crank moves H_k (the coupler translates).
Vec3 leg_joint_dalpha(const Params& p, int k, double alpha);

/// ∂²H_k/∂α² = −b r_k [m/rad²].
Vec3 leg_joint_dalpha2(const Params& p, int k, double alpha);

/// The paper's leg-plane coordinates of H_k used by eq. 1: y_k = b cos α_k, z_k = b sin α_k + h [m].
void leg_plane_coordinates(const Params& p, const Vec3& alpha, Vec3& y, Vec3& z);

// ---------------------------------------------------------------------------------------------
// Rotations
// ---------------------------------------------------------------------------------------------

Mat3 rot_x(double a);
Mat3 rot_y(double a);
Mat3 rot_z(double a);

/// [v]×: the matrix of v × (·).
Mat3 skew(const Vec3& v);

/// R = Rz(yaw)·Ry(pitch)·Rx(roll) from angles = (yaw, pitch, roll) [rad] (the model's convention).
Mat3 rotation_zyx(const Vec3& angles);

/// (yaw, pitch, roll) [rad] of a rotation matrix, pitch in [−π/2, π/2] (regular for |pitch| < π/2).
Vec3 zyx_angles(const Mat3& R);

/// E(yaw, pitch): ω = E (yaw_d, pitch_d, roll_d) in the base frame; columns Z, Rz(yaw) Y,
/// Rz(yaw) Ry(pitch) X (the axes of the three elementary rotations); det E = cos(pitch).
Mat3 angular_velocity_map(const Vec3& angles);

/// Ė for the angle rates angles_d [rad/s]: ω̇ = E ä + Ė ȧ [rad/s²]. Each column is the rate of a
/// rotating axis: (yaw_d Z) × (Rz Y) and (yaw_d Z + pitch_d Rz Y) × (Rz Ry X).
Mat3 angular_velocity_map_dot(const Vec3& angles, const Vec3& angles_d);

/// Regularity test of an LU factorisation: smallest over largest |pivot| above 1e-10 (a cheap
/// stand-in for the condition number; Eigen's rcond() trips -Wmaybe-uninitialized on g++ 12).
template <class LU>
bool is_regular(const LU& lu) {
  const auto d = lu.matrixLU().diagonal().cwiseAbs();
  return d.allFinite() && d.minCoeff() > 1e-10 * d.maxCoeff();
}

// ---------------------------------------------------------------------------------------------
// Closure and its Jacobians
// ---------------------------------------------------------------------------------------------

/// Dependent coordinates: platform centre H [m], angles (yaw, pitch, roll) [rad], slides s [m].
struct Pose {
  Vec3 H = Vec3::Zero();
  Vec3 angles = Vec3::Zero();
  Vec3 s = Vec3::Zero();
};

/// q = (x, y, z, yaw, pitch, roll, s1, s2, s3).
Vec9 pose_vector(const Pose& q);
Pose pose_from_vector(const Vec9& v);

/// Home pose = the assembly at α_k = 90° (H = (0, 0, b + h), no rotation, s_k = r_p − r_b).
Pose home_pose(const Params& p);

/// Platform ball joint k, H + R r_p u_k [m] (eqs. 4, 6).
Vec3 platform_joint(const Params& p, const Pose& q, int k);

/// Closure Γ = (Γ_1; Γ_2; Γ_3), Γ_k = H + R r_p u_k − H_k(α_k, s_k) [m]; zero on the mechanism.
Vec9 closure(const Params& p, const Vec3& alpha, const Pose& q);

/// ∂Γ/∂q [m, m/rad] for q = (x, y, z, yaw, pitch, roll, s1, s2, s3). Hand-derived: ∂/∂H = I;
/// ∂(R ρ⁰)/∂angle_j = e_j × (R ρ⁰) with e_j the columns of E (∂Rz/∂yaw = [Z]× Rz, and so on),
/// i.e. −[ρ_k]× E with ρ_k = R r_p u_k; ∂Γ_k/∂s_k = −X_k.
Mat9 closure_jacobian_dep(const Params& p, const Pose& q);

/// ∂Γ/∂α [m/rad]: column k is −∂H_k/∂α_k = −b t_k in the rows of leg k.
Mat93 closure_jacobian_ind(const Params& p, const Vec3& alpha);

// ---------------------------------------------------------------------------------------------
// Direct kinematics by Newton (numeric; the closed form of eq. 1 is further below)
// ---------------------------------------------------------------------------------------------

/// Direct position kinematics: the pose q for crank angles α [rad], by Newton's method with a
/// backtracking line search on the 9 closure equations, starting from `warm_start` (or the home
/// pose). Returns false, leaving `out` untouched, if the mechanism does not assemble (no
/// convergence to |Γ| ≤ tol [m] in max_iterations), if ∂Γ/∂q is singular there, or on non-finite
/// input. Yaw and roll are returned in (−π, π].
bool forward_kinematics(const Params& p, const Vec3& alpha, Pose& out,
                        const Pose* warm_start = nullptr, int max_iterations = 60,
                        double tol = 1e-13);

// ---------------------------------------------------------------------------------------------
// Velocity and acceleration (closure differentiated once and twice, solved linearly)
// ---------------------------------------------------------------------------------------------

/// Platform velocity state: v = Ḣ [m/s], ω [rad/s] (base frame), angle rates [rad/s], ṡ [m/s].
struct Rates {
  Vec3 v = Vec3::Zero(), omega = Vec3::Zero(), angles_d = Vec3::Zero(), s_d = Vec3::Zero();
};

/// Platform acceleration state: a = Ḧ [m/s²], ω̇ [rad/s²], angle accelerations [rad/s²], s̈ [m/s²].
struct Accelerations {
  Vec3 a = Vec3::Zero(), omega_d = Vec3::Zero(), angles_dd = Vec3::Zero(), s_dd = Vec3::Zero();
};

/// Matrix A of the velocity closure in the unknowns (v, ω, ṡ): leg k's rows say
/// v + ω × ρ_k − ṡ_k X_k = Ḣ_k (ρ_k = R r_p u_k), i.e. A = [I, −[ρ_k]×, −X_k e_kᵀ] per leg.
Mat9 velocity_matrix(const Params& p, const Pose& q);

/// Forward velocity: (v, ω, ṡ) from A x = (Ḣ_k = b α̇_k t_k), then angle rates = E⁻¹ ω; pose q must
/// be the assembly for α [rad]; α̇ [rad/s]. False if A or E is singular.
bool forward_velocity(const Params& p, const Vec3& alpha, const Pose& q, const Vec3& alpha_d,
                      Rates& out);

/// Forward acceleration: the closure differentiated twice,
///   a + ω̇ × ρ_k + ω × (ω × ρ_k) − s̈_k X_k = b α̈_k t_k − b α̇_k² r_k,
/// solved for (a, ω̇, s̈) with the same A; angle accelerations = E⁻¹ (ω̇ − Ė ȧ). Units as in Rates.
bool forward_acceleration(const Params& p, const Vec3& alpha, const Pose& q, const Vec3& alpha_d,
                          const Rates& rates, const Vec3& alpha_dd, Accelerations& out);

/// A full consistent state of the mechanism.
struct State {
  Vec3 alpha = Vec3::Zero();     ///< [rad] crank angles
  Vec3 alpha_d = Vec3::Zero();   ///< [rad/s]
  Vec3 alpha_dd = Vec3::Zero();  ///< [rad/s²]
  Pose pose;
  Rates rates;
  Accelerations acc;
};

/// State from the joint motion α [rad], α̇ [rad/s], α̈ [rad/s²] through forward_kinematics,
/// forward_velocity and forward_acceleration; false (s unspecified) where any of them fails.
bool state_from_joint(const Params& p, const Vec3& alpha, const Vec3& alpha_d, const Vec3& alpha_dd,
                      State& s, const Pose* warm_start = nullptr);

// ---------------------------------------------------------------------------------------------
// The paper's closed-form direct kinematics, eq. 1
// ---------------------------------------------------------------------------------------------
//
// Derivation (what fixes the convention and exposes the typo). With R = [R_ij] and ρ_k = r_p R u_k,
// the Z and Y_k components of the closure give z_k = z + r_p (R31 cos δ_k + R32 sin δ_k) and
// y_k = Y_k·H + r_p Y_kᵀ R u_k. Hence z = Σz_k/3, R31 = (z1 − z)/r_p, R32 = (z2 − z3)/(√3 r_p),
// Σy_k = (3/2) r_p (R21 − R12), y3 − y2 = √3 x − √3 r_p (R11 − R22)/2, y1 = y + r_p R21.
// With R = Rz(θ) Ry(β) Rz(ψ): R31 = −sin β cos ψ, R32 = sin β sin ψ, R21 − R12 = (1 + cos β) sin(θ + ψ),
// R11 − R22 = −(1 − cos β) cos(θ − ψ), R21 = sin θ cos β cos ψ + cos θ sin ψ. Eq. 1 is exactly this
// with cos β = sin φ, i.e. β = π/2 − φ, and its sign rule (z ≥ z1 ⇒ cos φ ≥ 0) makes β ≥ 0 when
// cos ψ > 0 (ψ from the principal tan⁻¹). So the paper's R = Rz(θ)·Ry(π/2 − φ)·Rz(ψ).

/// Platform pose in the paper's terms: H [m] and (θ, φ, ψ) [rad] of eq. 1.
struct PaperPose {
  Vec3 H = Vec3::Zero();
  double theta = 0, phi = kPi / 2, psi = 0;
};

/// The paper's rotation R = Rz(θ)·Ry(π/2 − φ)·Rz(ψ) (deduced from eq. 1, see above).
Mat3 paper_rotation(double theta, double phi, double psi);

/// Eq. 1 exactly as printed, from the leg-plane coordinates y_k, z_k [m] of H_k. The only
/// interpretations: the second glyph "ϕ" in y is read as the φ it looks like (so y contains
/// sin²φ), tan⁻¹ is the principal value of the printed quotient, and ψ = 0 when that quotient is
/// 0/0 (level platform, where eq. 1 is undefined). False if an asin/acos argument leaves [−1, 1].
bool eq1_printed(const Params& p, const Vec3& y, const Vec3& z, PaperPose& out);

/// Eq. 1 corrected: y = y1 − r_p (sin ψ cos θ + cos ψ sin φ sin θ) (the printed "sin ϕ" is sin θ);
/// ψ and the sign of cos φ are taken together from (z − z1, (z2 − z3)/√3) = r_p sin β (cos ψ, sin ψ),
/// ψ ∈ (−π/2, π/2] (same as the printed tan⁻¹ and sign rule wherever 2z1 ≠ z2 + z3, and defined at
/// 2z1 = z2 + z3); ψ = 0 for a level platform (then only θ + ψ is defined). Units as eq1_printed.
/// False if the platform cannot close (|sin β| > 1 or |sin(θ + ψ)| > 1), which is exact: these
/// two conditions are necessary and sufficient for the assembly.
bool eq1_corrected(const Params& p, const Vec3& y, const Vec3& z, PaperPose& out);

/// Convenience: eq1_corrected from the crank angles α [rad].
bool eq1_corrected(const Params& p, const Vec3& alpha, PaperPose& out);

/// Convenience: eq1_printed from the crank angles α [rad].
bool eq1_printed(const Params& p, const Vec3& alpha, PaperPose& out);

// ---------------------------------------------------------------------------------------------
// Newton–Euler of the platform, eqs. 3–6
// ---------------------------------------------------------------------------------------------

/// Platform inertia tensor about H in the base frame, I = R I_c Rᵀ [kg m²] (§3.1; I_c assumed).
Mat3 platform_inertia(const Params& p, const Mat3& R);

/// Eq. 5 as printed: the resultant (F_x, F_y, F_z, N_x, N_y, N_z) = M f of the unknown joint forces
/// f = (F1y, F2y, F3y, F1z, F2z, F3z) [N], with u_k = r_p R (cos δ_k, sin δ_k, 0) [m] (eq. 6).
Mat6 eq5_matrix(const Params& p, const Mat3& R);

/// The same resultant from eq. 4 directly: columns (Y_k; ρ_k × Y_k) for F_ky, (Z; ρ_k × Z) for F_kz.
Mat6 resultant_matrix(const Params& p, const Mat3& R);

/// Joint forces on the platform F_ky, F_kz [N] (in leg frame k) from eqs. 3–6 with F_ext = N_ext = 0:
/// Σ F_k = m (a_H + g Z), Σ ρ_k × F_k = I ω̇ + ω × (I ω). False if the 6×6 system is singular.
bool platform_forces(const Params& p, const State& s, Vec3& F_y, Vec3& F_z);

/// F_k = F_ky Y_k + F_kz Z [N], the force of leg k on the platform in the base frame.
Vec3 joint_force(int k, const Vec3& F_y, const Vec3& F_z);

// ---------------------------------------------------------------------------------------------
// Crank torques: exact (virtual work) and the paper's eqs. 7, 10–11
// ---------------------------------------------------------------------------------------------

/// Platform's share of the crank torques, exact [N·m]: the platform pushes the leg with −F_k at
/// H_k; the leg's massless part (rod, slider; inertia is in legs_share_*) is in equilibrium, so by
/// virtual work Q δα = F_k·δH_k = F_k·(b t_k δα + X_k δs) and F_k ⊥ X_k:
/// τ_Pk = F_k·∂H_k/∂α_k = b (F_kz cos α_k − F_ky sin α_k). Replaces eq. 7.
Vec3 platform_share_exact(const Params& p, const Vec3& alpha, const Vec3& F_y, const Vec3& F_z);

/// Eq. 7 as printed [N·m]: τ_Pk = F_kz (b cos α_k + c/2) − F_ky (b sin α_k + h), the moment of
/// F_k about the crank pivot (exact minus this = −((c/2) F_kz − h F_ky)).
Vec3 platform_share_eq7(const Params& p, const Vec3& alpha, const Vec3& F_y, const Vec3& F_z);

/// Legs' share of crank k's torque, exact [N·m], by virtual work of crank, follower and coupler:
/// τ_Mk = Σ_bodies (m a_G − m g⃗)·∂G/∂α + (I_Gb + I_Gd) α̈, with ∂G/∂α = (b/2) t for the mass
/// centres of crank and follower, b t for the translating coupler, a_G = ∂G/∂α α̈ − (lever) α̇² r.
double legs_share_exact(const Params& p, int k, double alpha, double alpha_d, double alpha_dd);

/// Closed form of legs_share_exact (Lagrange: the leg's T = ½ J α̇² with constant J):
/// τ_Mk = J α̈ + g b cos α (m_b/2 + m_d/2 + m_c), J = I_Gb + I_Gd + (m_b + m_d) b²/4 + m_c b² [kg m²].
double legs_share_closed_form(const Params& p, double alpha, double alpha_dd);

/// How to read γ_k of eq. 11 (the printed formula does not give the direction of F_23).
enum class GammaReading {
  printed,          ///< γ = tg⁻¹(F_y/F_z) of the printed components, principal value
  force_direction,  ///< γ = direction angle from Y_k (towards Z) of the crank's force on the coupler
};

/// Crank-tip acceleration in leg k's plane [m/s²]: (Y_k, Z) components of b (α̈ t − α̇² r); the
/// coupler has it, crank and follower centres have half of it (common direction β_k of eq. 11).
void tip_acceleration(const Params& p, double alpha, double alpha_d, double alpha_dd, double& ay,
                      double& az);

/// Eq. 10 with eqs. 8, 9, 11 as printed [N·m], for one leg:
///   τ_M = 2 l_b F_inb sin(α − β − π) + F_23 b sin(α + π − γ) + (b cos α + c/2) m_c g,
///   l_b = b/2 + I_Gb α̈ / (F_inb sin(α − β + π)),
///   F_23 = |(F_inc [cos(β + π) + sin(π − β)/(2 tan α)], F_inc sin(β + π)/2)|, γ per `reading`.
/// Interpretations: F_inb = m_b |a_Gb| and F_inc = m_c |a_Gc| are magnitudes (eq. 8 as vectors,
/// their directions carried by β); β = atan2 of the mass-centre acceleration in (Y_k, Z) (the same
/// for crank, follower and coupler); the factor 2 counts crank and follower (so it assumes
/// m_d = m_b, I_Gd = I_Gb); where l_b F_inb is 0/0 (α̈ = 0 with a radial or zero acceleration) its
/// limit I_Gb α̈ / sin(α − β + π) = 0 is used.
double legs_share_eq10(const Params& p, double alpha, double alpha_d, double alpha_dd,
                       GammaReading reading = GammaReading::printed);

/// Crank torques [N·m] with the paper's split (Fig. 4h): total Q = Q_platform (τ_P) + Q_legs (τ_M);
/// F_y, F_z [N]: joint forces on the platform in the leg frames (eq. 5's unknowns).
struct Torques {
  Vec3 Q = Vec3::Zero(), Q_platform = Vec3::Zero(), Q_legs = Vec3::Zero();
  Vec3 F_y = Vec3::Zero(), F_z = Vec3::Zero();
};

/// Exact inverse dynamics for a consistent state: platform by Newton–Euler (eqs. 3–6), its share by
/// virtual work (platform_share_exact), legs by virtual work (legs_share_exact). False if singular.
bool inverse_dynamics(const Params& p, const State& s, Torques& out);

/// The paper's variant: same F_k (eqs. 3–6), τ_P by eq. 7, τ_M by eqs. 8–11 (legs_share_eq10).
bool inverse_dynamics_paper(const Params& p, const State& s, Torques& out,
                            GammaReading reading = GammaReading::printed);

/// Exact inverse dynamics from the joint state α [rad], α̇ [rad/s], α̈ [rad/s²]: Q1..Q3 and the
/// split [N·m]; the state (pose, rates, accelerations) goes to *state if given. False if the
/// mechanism does not assemble or is singular there.
bool inverse_dynamics_joint(const Params& p, const Vec3& alpha, const Vec3& alpha_d, const Vec3& alpha_dd,
                            Torques& out, State* state = nullptr, const Pose* warm_start = nullptr);

/// Crank torques at rest [N·m] (α̇ = α̈ = 0): the gradient of U along the mechanism's motion.
bool static_forces(const Params& p, const Vec3& alpha, Vec3& Q, const Pose* warm_start = nullptr);

// ---------------------------------------------------------------------------------------------
// Energy and power
// ---------------------------------------------------------------------------------------------

/// Kinetic and potential energy [J]; U measured from z = 0 (the base plane).
struct Energy {
  double T = 0, U = 0;                    ///< totals
  double T_platform = 0, T_legs = 0;      ///< platform ½ m v² + ½ ωᵀ I ω; cranks, followers, couplers
  double U_platform = 0, U_legs = 0;      ///< m g z; Σ g (m_b z_Gb + m_d z_Gd + m_c z_Gc)
};

/// Energy of a state (any α̇ with its consistent platform rates): each body from its own velocity.
Energy energy(const Params& p, const State& s);

/// Actuator power P = Σ Q_k α̇_k [W].
double power(const Vec3& Q, const Vec3& alpha_d);

}  // namespace reference::capaman
