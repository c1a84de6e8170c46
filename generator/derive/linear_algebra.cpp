#include "derive/linear_algebra.hpp"

#include <mechgen/linear_solve.hpp>

#include <cmath>
#include <stdexcept>

namespace mechgen {

using GiNaC::ex;
using GiNaC::matrix;

bool symbol_free(const ex& e) {
  if (GiNaC::is_a<GiNaC::symbol>(e)) return false;
  for (size_t i = 0; i < e.nops(); ++i)
    if (!symbol_free(e.op(i))) return false;
  return true;
}

std::vector<ex> multiply(const matrix& A, const std::vector<ex>& v) {
  std::vector<ex> r(A.rows(), 0);
  for (unsigned i = 0; i < A.rows(); ++i)
    for (unsigned j = 0; j < A.cols(); ++j) r[i] += A(i, j) * v[j];
  return r;
}

std::vector<ex> multiply_transposed(const matrix& A, const std::vector<ex>& v) {
  return multiply(transposed(A), v);
}

std::vector<ex> negate(const std::vector<ex>& v) {
  std::vector<ex> r;
  for (const ex& e : v) r.push_back(-e);
  return r;
}

std::vector<ex> subtract(const std::vector<ex>& a, const std::vector<ex>& b) {
  std::vector<ex> r;
  for (size_t i = 0; i < a.size(); ++i) r.push_back(a[i] - b[i]);
  return r;
}

matrix transposed(const matrix& A) { return A.transpose(); }

matrix substituted(const matrix& A, const GiNaC::exmap& map) {
  matrix r(A.rows(), A.cols());
  for (unsigned i = 0; i < A.rows(); ++i)
    for (unsigned j = 0; j < A.cols(); ++j) r(i, j) = A(i, j).subs(map);
  return r;
}

std::vector<ex> substituted(const std::vector<ex>& v, const GiNaC::exmap& map) {
  std::vector<ex> r;
  for (const ex& e : v) r.push_back(e.subs(map));
  return r;
}

namespace {

/// The (i, j) cofactor (−1)^(i+j) det(minor) of a matrix of at most 3×3, as products of
/// the entries themselves, so that the optimiser shares them between det and adj.
ex cofactor(const matrix& A, unsigned i, unsigned j) {
  const unsigned n = A.rows();
  if (n == 1) return 1;
  std::vector<unsigned> rows, cols;
  for (unsigned r = 0; r < n; ++r)
    if (r != i) rows.push_back(r);
  for (unsigned c = 0; c < n; ++c)
    if (c != j) cols.push_back(c);
  const ex minor = n == 2 ? A(rows[0], cols[0])
                          : A(rows[0], cols[0]) * A(rows[1], cols[1]) - A(rows[0], cols[1]) * A(rows[1], cols[0]);
  return (i + j) % 2 ? -minor : minor;
}

/// The numeric content of an entry: the rational factor GiNaC keeps in front of it.
GiNaC::numeric numeric_factor(const ex& e) {
  if (GiNaC::is_a<GiNaC::numeric>(e)) return GiNaC::ex_to<GiNaC::numeric>(e);
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    const ex last = e.op(e.nops() - 1);
    if (GiNaC::is_a<GiNaC::numeric>(last)) return GiNaC::ex_to<GiNaC::numeric>(last);
  }
  return 1;
}

/// How many negative powers (divisions) an expression holds.
int negative_powers(const ex& e) {
  int count = 0;
  if (GiNaC::is_a<GiNaC::power>(e) && GiNaC::is_a<GiNaC::numeric>(e.op(1)) &&
      GiNaC::ex_to<GiNaC::numeric>(e.op(1)) < 0)
    ++count;
  for (size_t i = 0; i < e.nops(); ++i) count += negative_powers(e.op(i));
  return count;
}

}  // namespace

bool solve_numeric(std::vector<double> a, std::vector<double>& b) {
  if (a.size() != b.size() * b.size()) throw std::logic_error("solve_numeric: shape mismatch");
  return solve_linear_in_place(a.data(), b.data(), b.size()) == Status::ok;
}

double determinant_numeric(std::vector<double> a) {
  const size_t n = static_cast<size_t>(std::llround(std::sqrt(static_cast<double>(a.size()))));
  if (n * n != a.size()) throw std::logic_error("determinant_numeric: not square");
  double det = 1;
  for (size_t k = 0; k < n; ++k) {
    size_t pivot = k;
    for (size_t i = k + 1; i < n; ++i)
      if (std::fabs(a[i * n + k]) > std::fabs(a[pivot * n + k])) pivot = i;
    if (a[pivot * n + k] == 0) return 0;
    if (pivot != k) {
      for (size_t j = 0; j < n; ++j) std::swap(a[k * n + j], a[pivot * n + j]);
      det = -det;
    }
    det *= a[k * n + k];
    for (size_t i = k + 1; i < n; ++i) {
      const double factor = a[i * n + k] / a[k * n + k];
      for (size_t j = k; j < n; ++j) a[i * n + j] -= factor * a[k * n + j];
    }
  }
  return det;
}

ex small_determinant(const matrix& A) {
  const unsigned n = A.rows();
  if (n == 1) return A(0, 0);
  ex det = 0;
  for (unsigned j = 0; j < n; ++j) det += A(0, j) * cofactor(A, 0, j);
  return det;
}

matrix side_by_side(const matrix& A, const matrix& B) {
  if (A.rows() != B.rows()) throw std::logic_error("side_by_side: row counts differ");
  matrix C(A.rows(), A.cols() + B.cols());
  for (unsigned i = 0; i < A.rows(); ++i) {
    for (unsigned j = 0; j < A.cols(); ++j) C(i, j) = A(i, j);
    for (unsigned j = 0; j < B.cols(); ++j) C(i, A.cols() + j) = B(i, j);
  }
  return C;
}

ex squared_row_norm(const matrix& A, unsigned i) {
  ex sum = 0;
  for (unsigned j = 0; j < A.cols(); ++j) sum += A(i, j) * A(i, j);
  return sum;
}

ex squared_row_norms_product(const matrix& A) {
  ex product = 1;
  for (unsigned i = 0; i < A.rows(); ++i) product *= squared_row_norm(A, i);
  return product;
}

std::vector<ex> solve_small(Kernel& kernel, const matrix& A_in, const std::vector<ex>& b_in,
                            const std::string& tag, const matrix* conditioning_rows) {
  const matrix& rows = conditioning_rows ? *conditioning_rows : A_in;
  const unsigned n = A_in.rows();
  if (n != A_in.cols() || n != b_in.size()) throw std::logic_error("solve_small: shape mismatch");
  if (n > 3) {
    // solved numerically in the kernel: no symbolic inverse of a large matrix
    auto system = std::make_shared<LinearSystem>();
    system->A = A_in;
    system->b = b_in;
    std::vector<ex> x;
    for (unsigned i = 0; i < n; ++i) {
      system->x.push_back(GiNaC::symbol(tag + "_x" + std::to_string(i + 1)));
      x.push_back(system->x.back());
    }
    kernel.bindings.push_back({GiNaC::symbol(tag + "_system"), 0, system});
    return x;
  }
  // Scale each row by the numeric factor its entries share (e.g. the 2 of a squared-form
  // closure): the solution is the same and every cofactor loses a multiplication.
  if (rows.rows() != n) throw std::logic_error("solve_small: conditioning rows do not match");
  matrix A = A_in;
  std::vector<ex> b = b_in;
  std::vector<GiNaC::numeric> scaled_by(n, 1);  // row i of A and b divided by scaled_by[i]
  for (unsigned i = 0; i < n; ++i) {
    GiNaC::numeric factor = 0;
    for (unsigned j = 0; j < n; ++j) {
      if (A(i, j).is_zero()) continue;
      const GiNaC::numeric f = GiNaC::abs(numeric_factor(A(i, j)));
      factor = factor.is_zero() ? f : (f < factor ? f : factor);
    }
    bool common = !factor.is_zero() && !(factor - 1).is_zero();
    for (unsigned j = 0; j < n && common; ++j)
      if (!A(i, j).is_zero() && !(numeric_factor(A(i, j)) / factor).is_integer()) common = false;
    if (!common) continue;
    for (unsigned j = 0; j < n; ++j) A(i, j) = A(i, j) / factor;
    b[i] = b[i] / factor;
    scaled_by[i] = factor;
  }
  bool diagonal = true;
  for (unsigned i = 0; i < n; ++i)
    for (unsigned j = 0; j < n; ++j)
      if (i != j && !A(i, j).is_zero()) diagonal = false;
  std::vector<ex> x(n);
  if (diagonal) {
    // each pivot A(i, i) against its row of `rows` (the same factor removed); a row with
    // nothing else would compare the pivot with itself: its zero check is all there is
    for (unsigned i = 0; i < n; ++i) {
      unsigned others = 0;
      for (unsigned j = 0; j < rows.cols(); ++j) others += rows(i, j).is_zero() ? 0 : 1;
      if (others > 1)
        kernel.conditions.push_back({A(i, i), squared_row_norm(rows, i) / (scaled_by[i] * scaled_by[i])});
    }
    // term by term, so that a term holding the divisor as a factor cancels it
    // ((s ż + r)/s = ż + r/s): fewer operations, and what the optimiser can share
    for (unsigned i = 0; i < n; ++i) {
      if (!GiNaC::is_a<GiNaC::add>(b[i])) {
        x[i] = b[i] / A(i, i);
        continue;
      }
      ex cancelled = 0, rest = 0;
      for (size_t t = 0; t < b[i].nops(); ++t) {
        const ex term = b[i].op(t), quotient = term / A(i, i);
        if (negative_powers(quotient) <= negative_powers(term)) cancelled += quotient;
        else rest += term;
      }
      x[i] = cancelled + rest / A(i, i);
    }
    return x;
  }
  const GiNaC::symbol det("det_" + tag);
  kernel.bindings.push_back({det, small_determinant(A), nullptr});
  // Hadamard's ratio |det A_in| / ∏ ‖rows_i‖ (det A_in = det · ∏ scaled_by): the singularity
  // kernel's conditioning when `rows` are Γ_dep's
  ex scale = 1;
  for (unsigned i = 0; i < n; ++i) scale *= squared_row_norm(rows, i) / (scaled_by[i] * scaled_by[i]);
  kernel.conditions.push_back({det, scale});
  for (unsigned i = 0; i < n; ++i) {
    ex numerator = 0;  // (adj(A) b)_i, adj(A)_ij = cofactor_ji
    for (unsigned j = 0; j < n; ++j) numerator += cofactor(A, j, i) * b[j];
    x[i] = numerator / det;
  }
  return x;
}

std::vector<ex> solve_symmetric_positive_definite(Kernel& kernel, const matrix& A, const std::vector<ex>& b,
                                                  const std::string& tag) {
  const unsigned n = A.rows();
  if (n != A.cols() || n != b.size()) throw std::logic_error("solve_symmetric_positive_definite: shape mismatch");
  auto bind = [&](const std::string& name, const ex& value) -> ex {
    const GiNaC::symbol s(tag + "_" + name);
    kernel.bindings.push_back({s, value, nullptr});
    return s;
  };
  std::vector<ex> d(n);  // the pivots of A = L D Lᵀ
  std::vector<std::vector<ex>> L(n, std::vector<ex>(n, 0));  // unit lower triangular
  for (unsigned j = 0; j < n; ++j) {
    ex pivot = A(j, j);
    for (unsigned k = 0; k < j; ++k) pivot -= L[j][k] * L[j][k] * d[k];
    d[j] = bind("d" + std::to_string(j + 1), pivot);
    for (unsigned i = j + 1; i < n; ++i) {
      ex entry = A(i, j);
      for (unsigned k = 0; k < j; ++k) entry -= L[i][k] * L[j][k] * d[k];
      L[i][j] = bind("L_" + std::to_string(i + 1) + "_" + std::to_string(j + 1), entry / d[j]);
    }
  }
  std::vector<ex> y(n);  // L y = b, then D z = y and Lᵀ x = z
  for (unsigned i = 0; i < n; ++i) {
    ex value = b[i];
    for (unsigned k = 0; k < i; ++k) value -= L[i][k] * y[k];
    y[i] = bind("y" + std::to_string(i + 1), value);
  }
  std::vector<ex> x(n);
  for (unsigned i = n; i-- > 0;) {
    ex value = y[i] / d[i];
    for (unsigned k = i + 1; k < n; ++k) value -= L[k][i] * x[k];
    x[i] = i == 0 ? value : bind("x" + std::to_string(i + 1), value);
  }
  return x;
}

}  // namespace mechgen
