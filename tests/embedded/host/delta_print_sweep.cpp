// Prints the prismatic delta's print-volume float sweep (delta_print_sweep.hpp) for the report
// (scripts/embedded/report.py, docs/embedded.md), tab-separated:
//   V <radius> <step_xy> <z_lo> <z_hi> <step_z>                    the volume [m]
//   IK <kernel> <points> <unreachable> <max_um> <rms_um> <x> <y> <z> <worse_points>
//   IKREF <max |emitted double - hand-written long double| [um]>
//   IKGRID <step_xy> <step_z> <points> <emitted max> <emitted rms> <marlin max> <marlin rms>  [um],
//          the same sweep on other grids
//   ID <kernel> <points> <unreachable> <max_N> <rms_N> <x> <y> <z> <worse_points> <v_max> <a_max>
//      <step_xy> <step_z> <max_Q_N>
//
//   mechgen_delta_print_sweep [--dynamics-step-xy M] [--dynamics-step-z M] [--rates V] [--accelerations A]
#include "delta_print_sweep.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

int main(int argc, char** argv) {
  namespace ds = mechgen_embedded::delta_print_sweep;
  ds::Volume ik_volume;
  ds::Volume dyn_volume;
  dyn_volume.step_xy = 0.0025;
  dyn_volume.step_z = 0.015;
  double v_max = 0.3, a_max = 3.0;  // 300 mm/s, 3000 mm/s^2: a fast printer's limits
  for (int i = 1; i + 1 < argc; i += 2) {
    const double value = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--dynamics-step-xy")) dyn_volume.step_xy = value;
    else if (!std::strcmp(argv[i], "--dynamics-step-z")) dyn_volume.step_z = value;
    else if (!std::strcmp(argv[i], "--rates")) v_max = value;
    else if (!std::strcmp(argv[i], "--accelerations")) a_max = value;
    else {
      std::fprintf(stderr, "mechgen_delta_print_sweep: unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  const ds::IkResult ik = ds::sweep_ik(ik_volume);
  std::printf("V\t%g\t%g\t%g\t%g\t%g\n", ik_volume.radius, ik_volume.step_xy, ik_volume.z_lo, ik_volume.z_hi,
              ik_volume.step_z);
  const auto line = [](const char* tag, const char* who, std::size_t n, std::size_t bad, const ds::Error& e) {
    std::printf("%s\t%s\t%zu\t%zu\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%zu", tag, who, n, bad, e.max, e.rms, e.at[0], e.at[1],
                e.at[2], e.worse_than_other);
  };
  line("IK", "emitted", ik.points, ik.unreachable, ik.emitted);
  std::printf("\n");
  line("IK", "marlin", ik.points, ik.unreachable, ik.marlin);
  std::printf("\n");
  std::printf("IKREF\t%.6g\n", ik.reference_check_um);
  // How much the comparison of the maxima depends on the grid (the RMS does not).
  const double grids[][2] = {{0.0005, 0.01}, {0.0007, 0.007}, {0.0013, 0.013}, {0.002, 0.005}, {0.001, 0.003}};
  for (const auto& g : grids) {
    ds::Volume v = ik_volume;
    v.step_xy = g[0];
    v.step_z = g[1];
    const ds::IkResult r = ds::sweep_ik(v);
    std::printf("IKGRID\t%g\t%g\t%zu\t%.6g\t%.6g\t%.6g\t%.6g\n", g[0], g[1], r.points, r.emitted.max, r.emitted.rms,
                r.marlin.max, r.marlin.rms);
  }
  const ds::DynamicsResult d = ds::sweep_dynamics(dyn_volume, v_max, a_max);
  line("ID", "emitted", d.points, d.unreachable, d.emitted);
  std::printf("\t%g\t%g\t%g\t%g\t%.6g\n", v_max, a_max, dyn_volume.step_xy, dyn_volume.step_z, d.max_q);
  line("ID", "marlin", d.points, d.unreachable, d.marlin);
  std::printf("\t%g\t%g\t%g\t%g\t%.6g\n", v_max, a_max, dyn_volume.step_xy, dyn_volume.step_z, d.max_q);
  return ik.unreachable == 0 ? 0 : 1;
}
