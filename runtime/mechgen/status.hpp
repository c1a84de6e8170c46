// The status every mechgen kernel returns. Outputs are written only on Status::ok.
#pragma once

#include "status.h"

namespace mechgen {

enum class Status : int {
  ok = MECHGEN_OK,
  outside_workspace = MECHGEN_OUTSIDE_WORKSPACE,  ///< a negative square root: no assembly
  singular = MECHGEN_SINGULAR,                    ///< a divisor is zero, or a Jacobian's conditioning is below √ε
  not_converged = MECHGEN_NOT_CONVERGED,          ///< Newton's iteration cap was reached
  non_finite = MECHGEN_NON_FINITE,                ///< an input or a result is inf or NaN
  wrong_assembly = MECHGEN_WRONG_ASSEMBLY,        ///< converged, but det Γ_dep's sign is not home's
};

/// A short lower-case name, as the CLI prints it in its `status` column.
constexpr const char* to_string(Status status) noexcept {
  switch (status) {
    case Status::ok: return "ok";
    case Status::outside_workspace: return "outside_workspace";
    case Status::singular: return "singular";
    case Status::not_converged: return "not_converged";
    case Status::non_finite: return "non_finite";
    case Status::wrong_assembly: return "wrong_assembly";
  }
  return "unknown";
}

}  // namespace mechgen
