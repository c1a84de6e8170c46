// The C++ kernel in a translation unit that includes only the one kernel header it calls (not
// the model's umbrella header): tests/consumer.cmake checks that an edit of the model recompiles
// it within the same build, which needs the build tool to know that generation writes the file.
#include "inverse.hpp"

#include <consumer_3rpr/inverse_kinematics.hpp>

bool leg_lengths(double x, double y, double phi, std::array<double, 3>& lengths) {
  const mechgen::consumer_3rpr::Params<double> params;  // the model's values
  return mechgen::consumer_3rpr::inverse_kinematics(params, {x, y, phi}, lengths) == mechgen::Status::ok;
}
