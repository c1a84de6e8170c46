#include "model/functions.hpp"

#include <cmath>

namespace mechgen {

namespace {

double call_sqrt(double x) { return std::sqrt(x); }
double call_sin(double x) { return std::sin(x); }
double call_cos(double x) { return std::cos(x); }
double call_tan(double x) { return std::tan(x); }
double call_asin(double x) { return std::asin(x); }
double call_acos(double x) { return std::acos(x); }
double call_atan(double x) { return std::atan(x); }
double call_exp(double x) { return std::exp(x); }
double call_log(double x) { return std::log(x); }
double call_abs(double x) { return std::fabs(x); }
double call_atan2(double y, double x) { return std::atan2(y, x); }
double call_pow(double x, double y) { return std::pow(x, y); }

}  // namespace

const std::vector<FunctionInfo>& supported_functions() {
  static const std::vector<FunctionInfo> table = {
      {"sqrt", 1, "sqrt", CostClass::sqrt, Domain::non_negative, call_sqrt, nullptr},
      {"sin", 1, "sin", CostClass::trig, Domain::all, call_sin, nullptr},
      {"cos", 1, "cos", CostClass::trig, Domain::all, call_cos, nullptr},
      {"tan", 1, "tan", CostClass::trig, Domain::all, call_tan, nullptr},
      {"asin", 1, "asin", CostClass::trig, Domain::unit_interval, call_asin, nullptr},
      {"acos", 1, "acos", CostClass::trig, Domain::unit_interval, call_acos, nullptr},
      {"atan", 1, "atan", CostClass::trig, Domain::all, call_atan, nullptr},
      {"atan2", 2, "atan2", CostClass::trig, Domain::all, nullptr, call_atan2},
      {"exp", 1, "exp", CostClass::other, Domain::all, call_exp, nullptr},
      {"log", 1, "log", CostClass::other, Domain::positive, call_log, nullptr},
      {"abs", 1, "fabs", CostClass::other, Domain::all, call_abs, nullptr},
      // x^y with a non-constant exponent; the model writes it x^y (GiNaC's power)
      {"pow", 2, "pow", CostClass::other, Domain::non_negative, nullptr, call_pow},
  };
  return table;
}

const FunctionInfo* find_function(std::string_view name) {
  for (const FunctionInfo& f : supported_functions())
    if (f.name == name) return &f;
  return nullptr;
}

bool domain_holds(Domain domain, double x) {
  switch (domain) {
    case Domain::all: return true;
    case Domain::unit_interval: return x >= -1 && x <= 1;
    case Domain::positive: return x > 0;
    case Domain::non_negative: return x >= 0;
  }
  return false;
}

std::string_view domain_condition(Domain domain) {
  switch (domain) {
    case Domain::all: return "";
    case Domain::unit_interval: return "$x$ >= T(-1) && $x$ <= T(1)";
    case Domain::positive: return "$x$ > T(0)";
    case Domain::non_negative: return "$x$ >= T(0)";
  }
  return "";
}

std::string supported_function_list() {
  std::string list;
  for (const FunctionInfo& f : supported_functions()) {
    if (f.name == "pow") continue;  // written x^y
    list += (list.empty() ? "" : ", ") + std::string(f.name);
  }
  return list;
}

}  // namespace mechgen
