/* A delta printer's inner loop, the way firmware uses mechgen's kernels: a straight move of the
 * nozzle is split into segments, and each segment end goes through the inverse kinematics (the C
 * ABI, float) to carriage positions in motor steps. A status other than MECHGEN_OK (a point out
 * of reach) stops the move instead of driving the motors to NaN. */
#include "mechgen_prismatic_delta.h"

#include "round_trip.h"

#include <stdint.h>

enum { SEGMENTS = 100 };
static const float steps_per_metre = 80000.0f; /* 80 steps/mm: 1/16 microstepping, GT2 belt */

/* The planned move and its result, in RAM where a debugger (or the next stage) reads them. */
volatile int32_t carriage_steps[SEGMENTS + 1][3];
volatile int move_status = -1;
volatile float worst_round_trip = -1.0f;

static int32_t to_steps(float metres) {
  const float steps = metres * steps_per_metre;
  return (int32_t)(steps < 0.0f ? steps - 0.5f : steps + 0.5f);
}

/* Plans the move from `from` to `to` (nozzle positions of the platform centre, m). */
static int plan_move(const float from[3], const float to[3]) {
  for (int i = 0; i <= SEGMENTS; ++i) {
    const float s = (float)i / (float)SEGMENTS;
    float pose[MECHGEN_PRISMATIC_DELTA_INVERSE_KINEMATICS_N_IN];
    float carts[MECHGEN_PRISMATIC_DELTA_INVERSE_KINEMATICS_N_OUT];
    for (int k = 0; k < 3; ++k) pose[k] = from[k] + s * (to[k] - from[k]);
    const int status = mechgen_prismatic_delta_inverse_kinematics_f(0, pose, carts);
    if (status != MECHGEN_OK) return status;
    for (int k = 0; k < 3; ++k) carriage_steps[i][k] = to_steps(carts[k]);
    const float error = round_trip_error(pose, carts);
    if (error > worst_round_trip) worst_round_trip = error;
  }
  return MECHGEN_OK;
}

int main(void) {
  const float from[3] = {-0.05f, -0.02f, 0.03f};
  const float to[3] = {0.06f, 0.04f, 0.05f};
  move_status = plan_move(from, to);
  for (;;) {
  }
}
