// The one table of the functions a model may call: everything the loader, the evaluators,
// the optimiser's cost model and the emitters need to know about each of them.
//
// A function not in this table is rejected by the loader (with its location), so no later
// stage can meet one. Adding a function is adding one row here.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace mechgen {

/// How the optimiser counts a call in the kernel headers' operation counts.
enum class CostClass {
  sqrt,   ///< square root (GiNaC's sqrt(x) is the power x^(1/2): counted as sqrt)
  trig,   ///< sin, cos, tan, asin, acos, atan, atan2
  other,  ///< exp, log, pow, abs
};

/// Where a function is defined over the reals. Outside it the kernel returns
/// Status::outside_workspace (never a NaN); the emitted code and both evaluators test the
/// same condition, `domain_holds`.
enum class Domain {
  all,             ///< every finite argument
  unit_interval,   ///< −1 ≤ x ≤ 1 (asin, acos)
  positive,        ///< x > 0 (log)
  non_negative,    ///< x ≥ 0 (sqrt)
};

struct FunctionInfo {
  std::string_view name;    ///< as written in a model file, and GiNaC's name
  int arity;                ///< number of arguments
  std::string_view c_name;  ///< the <cmath> spelling without namespace (abs → fabs)
  CostClass cost;
  Domain domain;            ///< of the first argument
  double (*evaluate1)(double);          ///< arity 1
  double (*evaluate2)(double, double);  ///< arity 2
};

/// Every supported function, in a fixed order.
const std::vector<FunctionInfo>& supported_functions();

/// The row of `name`, or nullptr when a model may not call it.
const FunctionInfo* find_function(std::string_view name);

/// Whether `x` is inside the function's domain (NaN is not).
bool domain_holds(Domain domain, double x);

/// The condition `domain_holds` as C++ source, a Printer template over the argument `$x$`
/// of scalar type T (false for NaN, like domain_holds); empty for Domain::all.
std::string_view domain_condition(Domain domain);

/// "sqrt, sin, cos, ..." for error messages and docs.
std::string supported_function_list();

}  // namespace mechgen
