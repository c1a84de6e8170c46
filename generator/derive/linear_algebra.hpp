// Small symbolic linear algebra for the derivation: products, and the solution of systems
// of at most 3×3 by one determinant (no symbolic inverse of larger matrices: the expressions swell).
#pragma once

#include "model/kernel.hpp"

#include <ginac/ginac.h>

#include <string>
#include <vector>

namespace mechgen {

/// True when `e` holds no symbol: an exact constant such as sqrt(3)/6.
bool symbol_free(const GiNaC::ex& e);

std::vector<GiNaC::ex> multiply(const GiNaC::matrix& A, const std::vector<GiNaC::ex>& v);
std::vector<GiNaC::ex> multiply_transposed(const GiNaC::matrix& A, const std::vector<GiNaC::ex>& v);
std::vector<GiNaC::ex> negate(const std::vector<GiNaC::ex>& v);
std::vector<GiNaC::ex> subtract(const std::vector<GiNaC::ex>& a, const std::vector<GiNaC::ex>& b);
GiNaC::matrix transposed(const GiNaC::matrix& A);
GiNaC::matrix substituted(const GiNaC::matrix& A, const GiNaC::exmap& map);
std::vector<GiNaC::ex> substituted(const std::vector<GiNaC::ex>& v, const GiNaC::exmap& map);

/// det(A) for n ≤ 3 by cofactors of the first row, the entries left unexpanded.
GiNaC::ex small_determinant(const GiNaC::matrix& A);

/// Σ_j A(i, j)², the squared norm of row i.
GiNaC::ex squared_row_norm(const GiNaC::matrix& A, unsigned i);

/// ∏_i ‖row_i‖², the square of the denominator of Hadamard's ratio |det A| / ∏ ‖row_i‖.
GiNaC::ex squared_row_norms_product(const GiNaC::matrix& A);

/// [A B]: the rows of A continued by those of B.
GiNaC::matrix side_by_side(const GiNaC::matrix& A, const GiNaC::matrix& B);

/// Solves A x = b (n ≤ 3): row by row for a diagonal A, otherwise x = adj(A) b / det(A)
/// with det(A) bound once in `kernel` (named det_<tag>) so that one reciprocal serves all rows.
/// Adds the divisors' conditioning checks to kernel.conditions (Kernel::conditions): det(A)
/// against the product of the norms of `conditioning_rows` (Hadamard's ratio; A's own rows by
/// default; Γ_dep's for a solve with Γ_depᵀ, so that the ratio is the singularity kernel's), and
/// each pivot of a diagonal A against its row of `conditioning_rows` (for Γ_ind, the whole
/// closure row [Γ_ind Γ_dep]: the pivot vanishes at an inverse-kinematics singularity while the
/// row does not).
std::vector<GiNaC::ex> solve_small(Kernel& kernel, const GiNaC::matrix& A,
                                   const std::vector<GiNaC::ex>& b, const std::string& tag,
                                   const GiNaC::matrix* conditioning_rows = nullptr);

/// Solves A x = b for a symmetric positive definite A of any size by the LDLᵀ factorisation
/// (no pivoting: every pivot of an SPD matrix is positive), written out at generation time as
/// straight-line bindings in `kernel` named <tag>_d<j>, <tag>_L_<i>_<j>, <tag>_y<i>; only A's
/// lower triangle is read. The kernel's status is `singular` where a pivot d_j is zero.
std::vector<GiNaC::ex> solve_symmetric_positive_definite(Kernel& kernel, const GiNaC::matrix& A,
                                                         const std::vector<GiNaC::ex>& b,
                                                         const std::string& tag);

/// Solves the n×n row-major system a x = b in double, in place (b becomes x), with partial
/// pivoting; false when a pivot is exactly zero. For the numeric evaluators of the generator.
bool solve_numeric(std::vector<double> a, std::vector<double>& b);

/// det of the n×n row-major matrix a in double, by elimination with partial pivoting.
double determinant_numeric(std::vector<double> a);

}  // namespace mechgen
