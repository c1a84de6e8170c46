/* The prismatic delta's print-volume float sweep (host/delta_print_sweep.hpp) run on the emulated
 * Cortex-M4F itself (QEMU mps2-an386, semihosting): the float kernels as the cross compiler built
 * them (with its fused multiply-adds, VFMA.F32, which the host's float arithmetic does not have),
 * the reference double kernels in soft-float. Prints the same lines as the host program
 * host/delta_print_sweep.cpp, each number as "x" + the 16 hex digits of its IEEE double bits:
 *   V <radius> <step_xy> <z_lo> <z_hi> <step_z>
 *   IK <emitted|marlin> <points> <unreachable> <max_um> <rms_um> <x> <y> <z> <worse_points>
 *   IKREF <max_um>
 *   ID <emitted|marlin> <points> <unreachable> <max_N> <rms_N> <x> <y> <z> <worse_points> <v_max>
 *      <a_max> <step_xy> <step_z> <max_Q_N>
 *   MECHGEN_EMBEDDED END
 * Read by scripts/embedded/report.py. */
#include "delta_print_sweep.hpp"

#include <cstdint>
#include <cstring>

#include "semihost.h"

namespace {

namespace ds = mechgen_embedded::delta_print_sweep;

char line[512];
std::size_t len = 0;

void put(const char* s) {
  while (*s && len + 1 < sizeof line) line[len++] = *s++;
}
void put_num(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof u);
  char buf[19];
  buf[0] = '\t';
  buf[1] = 'x';
  for (int i = 0; i < 16; ++i) buf[2 + i] = "0123456789abcdef"[(u >> (60 - 4 * i)) & 0xFu];
  buf[18] = 0;
  put(buf);
}
void put_count(std::size_t n) { put_num(static_cast<double>(n)); }
void end_line() {
  line[len++] = '\n';
  line[len] = 0;
  mechgen_sh_write0(line);
  len = 0;
}
void error_line(const char* tag, const char* who, std::size_t n, std::size_t bad, const ds::Error& e) {
  put(tag);
  put("\t");
  put(who);
  put_count(n);
  put_count(bad);
  put_num(e.max);
  put_num(e.rms);
  for (double c : e.at) put_num(c);
  put_count(e.worse_than_other);
}

}  // namespace

int main();
int main() {
  const ds::Volume ik_volume;
  ds::Volume dyn_volume;
  dyn_volume.step_xy = 0.0025;
  dyn_volume.step_z = 0.015;
  const double v_max = 0.3, a_max = 3.0;

  const ds::IkResult ik = ds::sweep_ik(ik_volume);
  put("V");
  for (double v : {ik_volume.radius, ik_volume.step_xy, ik_volume.z_lo, ik_volume.z_hi, ik_volume.step_z}) put_num(v);
  end_line();
  error_line("IK", "emitted", ik.points, ik.unreachable, ik.emitted);
  end_line();
  error_line("IK", "marlin", ik.points, ik.unreachable, ik.marlin);
  end_line();
  put("IKREF");
  put_num(ik.reference_check_um);
  end_line();
  const ds::DynamicsResult d = ds::sweep_dynamics(dyn_volume, v_max, a_max);
  for (int who = 0; who < 2; ++who) {
    error_line("ID", who == 0 ? "emitted" : "marlin", d.points, d.unreachable, who == 0 ? d.emitted : d.marlin);
    for (double v : {v_max, a_max, dyn_volume.step_xy, dyn_volume.step_z, d.max_q}) put_num(v);
    end_line();
  }
  put("MECHGEN_EMBEDDED END");
  end_line();
  return ik.unreachable == 0 ? 0 : 1;
}
