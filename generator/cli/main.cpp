// mechgen — model file → derived, optimised, emitted kernels. See `mechgen --help`.
#include "emit/emitter.hpp"
#include "load/loader.hpp"
#include "cli.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>

namespace {

const char* const help = R"(usage: mechgen <command> [options]

Turns a mechanism description (a YAML model file) into verified C++ kernels.

commands:
  generate MODEL... [-o DIR] [--bake] [--c-prefix P] [--namespace NS]
      derive and emit every kernel of each model into DIR/<model>/ (default DIR: generated);
      the folder is replaced as a whole, and files that did not change keep their timestamps
  check MODEL... [--samples N] [--seed S] [--kernels DIR]
      load and derive; print dimensions, kernels and operation counts; evaluate the
      optimised kernels (and the compiled ones, when found) against the symbolic
      expressions at N random states (default 200)
  eval MODEL KERNEL [--keep-inputs] [--set NAME=VALUE]... [--symbolic] [--kernels DIR]
      read CSV with a header from stdin (columns named after the kernel's inputs), write
      CSV to stdout: the outputs (%.17g) and a final status column; --keep-inputs writes
      every input column first, as read (also those the kernel does not use, such as a
      time; a name that is also an output's appears twice). A model whose shared
      library libmechgen_<model>.so was built from this very file runs its compiled
      kernels; other model files (or --symbolic) evaluate the symbolic expressions
      numerically. The library is looked for in --kernels DIR, then $MECHGEN_KERNEL_PATH
      (colon-separated), then the build's kernel folder ($MECHGEN_NO_DEFAULT_KERNELS=1
      skips that one).
  sample MODEL [--kernel KERNEL] [--count N] [--seed S] [--set NAME=VALUE]...
      seeded random consistent states as CSV: the kernel's inputs, or every coordinate,
      rate and acceleration (test vectors for firmware and for eval)
  gcode MODEL JOB.gcode [-o CSV] [--summary FILE] [--plot FIGURE.png] [--rate HZ]
        [--offset X,Y,Z] [--acceleration A] [--feed F] [--max-velocity V]
        [--junction-deviation D | --square-corner-velocity V] [--pulley-radius R | --lead L]
        [--set NAME=VALUE]... [--symbolic] [--kernels DIR]
      plan the job's moves (G0/G1, G90/G91, G92, G4, F, M204 S/P/T, M201 X/Y/Z) as printer
      firmware does (trapezoids, junction deviation D mm (default 0.013) or Klipper's square
      corner velocity V mm/s, look-ahead over the whole job), sample them at HZ (default 1000)
      and evaluate inverse_dynamics_task (and inverse_velocity, rod_tension) at each sample.
      The task pose is (X, Y, Z + offset) in mm scaled to the model's unit; the default offset
      is the model's home pose. CSV (to stdout or -o): t, G-code line, pose and its rates and
      accelerations, the kernels' outputs, power Q q_d per actuator, torque and rpm with a
      transmission (pulley radius R mm or lead L mm/rev), status. The summary (stderr or
      --summary): peak and RMS of each with the time and G-code line of the peak, and the
      samples that are not ok with their lines. --plot draws the forces with gnuplot
      (script beside it, FIGURE.png.gp); defaults: A 3000 mm/s^2, F 50 mm/s until the G-code
      sets them. docs/gcode.md describes it.
  simulate MODEL [--duration T] [--dt H] [--integrator rk4|semi_implicit_euler]
           [--free | --forces F.csv | --hold | --track [--target NAME=VALUE]... [--move-time M]]
           [--kp K] [--kd D] [--set-initial NAME=VALUE]... [--set NAME=VALUE]... [--every N]
           [-o FILE] [--kernels DIR]
      integrate the motion with a fixed step H (default 1e-3 s) for T seconds (default 1) over
      the actuated coordinates, through the model's compiled kernels (forward_dynamics_joint,
      then forward_kinematics and forward_velocity after each step, the kinematics warm-started
      from the last pose, so that the closure holds; no compiled kernels: exit status 3).
      Forces: zero (--free, the default), a CSV table with columns time and the forces
      (linear interpolation, the end rows held beyond them), a PD law holding the
      initial pose (gains K, D, default 100 and 10, plus the static forces there), or one
      tracking the cubic move from the initial pose to the targets in M seconds (default T),
      plus the move's inverse dynamics (inverse_dynamics_joint) as feed-forward. The start
      is the home pose at rest unless --set-initial sets an actuated coordinate or its rate
      (NAME_d). Writes CSV (to FILE, default stdout): time, coordinates, rates, forces, T, U,
      E = T + U, closure (max |Gamma|) and status, every N-th step; a kernel that fails ends
      the run with a last row naming its status, a message and exit status 1
  help                  this text
  version               the generator's and GiNaC's versions

exit status: 0 ok, 1 a check failed or a kernel returned a status, 2 usage, 3 bad model file,
  4 an I/O error (a file or folder that cannot be written)
)";

/// Whether a message already starts with "FILE:LINE:COL: error:" (a model error a later stage
/// located itself): then it is printed as it is, so that every model error's first line starts
/// with its location.
bool starts_with_location(const std::string& message) {
  const size_t end = message.find(": error:");
  if (end == std::string::npos) return false;
  size_t i = end;
  for (int number = 0; number < 2; ++number) {  // ":COL", then ":LINE", read backwards
    size_t digits = 0;
    while (i > 0 && message[i - 1] >= '0' && message[i - 1] <= '9') --i, ++digits;
    if (digits == 0 || i == 0 || message[i - 1] != ':') return false;
    --i;
  }
  return i > 0 && message.find('\n') > end;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << help;
    return mechgen::cli::usage;
  }
  const std::string command = args.front();
  args.erase(args.begin());
  try {
    // `mechgen --help`, and `mechgen <command> --help` as most command lines accept it
    const bool asks_help = std::find(args.begin(), args.end(), "--help") != args.end() ||
                           std::find(args.begin(), args.end(), "-h") != args.end();
    if (command == "help" || command == "--help" || command == "-h" || asks_help) {
      std::cout << help;
      return mechgen::cli::success;
    }
    if (command == "version" || command == "--version") {
      std::cout << "mechgen " << mechgen::generator_version() << " (GiNaC " << GiNaC::version_major
                << '.' << GiNaC::version_minor << '.' << GiNaC::version_micro << ")\n";
      return mechgen::cli::success;
    }
    if (command == "generate") return mechgen::cli::generate(args);
    if (command == "check") return mechgen::cli::check(args);
    if (command == "eval") return mechgen::cli::eval(args);
    if (command == "sample") return mechgen::cli::sample(args);
    if (command == "gcode") return mechgen::cli::gcode(args);
    if (command == "simulate") return mechgen::cli::simulate(args);
    throw mechgen::cli::UsageError("unknown command '" + command + "'");
  } catch (const mechgen::cli::UsageError& error) {
    std::cerr << "mechgen: " << error.what() << " (see mechgen --help)\n";
    return mechgen::cli::usage;
  } catch (const mechgen::ModelError& error) {
    std::cerr << error.formatted() << '\n';
    return mechgen::cli::bad_model;
  } catch (const mechgen::cli::IoError& error) {
    std::cerr << "mechgen: error: " << error.what() << '\n';
    return mechgen::cli::io_error;
  } catch (const std::filesystem::filesystem_error& error) {
    // any other filesystem failure is not the model file's fault either
    std::cerr << "mechgen: error: " << error.what() << '\n';
    return mechgen::cli::io_error;
  } catch (const std::exception& error) {
    if (starts_with_location(error.what())) std::cerr << error.what() << '\n';
    else std::cerr << "mechgen: error: " << error.what() << '\n';
    return mechgen::cli::bad_model;
  }
}
