// The help texts of `mechgen`: one per command, the single source of `mechgen <command> --help`
// and of the command list of `mechgen --help` (which prints each command's usage line and summary).
#include "help.hpp"

namespace mechgen::cli {

namespace {

const char* const exit_codes =
    "exit status: 0 ok, 1 a check failed or a kernel returned a status, 2 usage, 3 bad model file,\n"
    "  4 an I/O error (a file or folder that cannot be written)\n";

const CommandHelp commands[] = {
    {"generate", "MODEL... [-o DIR] [--bake] [--c-prefix P] [--namespace NS]",
     "derive and emit every kernel of each model into DIR/<model>/",
     R"(arguments:
  MODEL...          model files (YAML); all are loaded and rendered before anything is written
options:
  -o, --output DIR  the output folder (default: generated); DIR/<model>/ is replaced as a whole
                    (staged beside it, swapped in by one rename), and files whose content did not
                    change keep their timestamps
  --bake            parameters as literals (the model's defaults), folded into the expressions
  --c-prefix P      the C ABI's prefix of names (default: mechgen): P_<model>_<kernel>_d
  --namespace NS    the C++ namespace (default: mechgen::<model>)
)"},
    {"check", "MODEL... [--samples N] [--seed S] [--kernels DIR]",
     "derive; print dimensions, kernels and operation counts; check them numerically",
     R"(arguments:
  MODEL...          model files (YAML)
options:
  --samples N       random consistent states to evaluate at (default: 200, 1 to 1000000)
  --seed S          the random generator's seed (default: 1)
  --kernels DIR     look for the compiled kernels (libmechgen_<model>.so) in DIR first
The optimised programs, and the compiled kernels when their library was built from this very
model file, are compared with the symbolic expressions at N states (relative 1e-10).
)"},
    {"eval", "MODEL KERNEL [FILE] [-o OUT] [--keep-inputs] [--set NAME=VALUE]... [--symbolic] [--kernels DIR]",
     "evaluate a kernel on every row of a CSV table",
     R"(arguments:
  MODEL             a model file (YAML)
  KERNEL            one of its kernels (e.g. inverse_kinematics)
  FILE              CSV with a header naming the kernel's inputs (extra columns are ignored);
                    - or none: stdin
options:
  -o OUT            write the result to OUT (written to a temporary file beside it, then renamed;
                    - : stdout, the default)
  --keep-inputs     every input column first, as read (also those the kernel does not use, such
                    as a time; a name that is also an output's appears twice)
  --set NAME=VALUE  a parameter's value instead of the model's default (repeatable)
  --symbolic        evaluate the symbolic expressions even when compiled kernels are found
  --kernels DIR     look for libmechgen_<model>.so in DIR first
Output: the kernel's outputs (%.17g) and a final status column. A model whose shared library
libmechgen_<model>.so was built from this very file runs its compiled kernels; other model files
(or --symbolic) evaluate the symbolic expressions numerically. The library is looked for in
--kernels DIR, then $MECHGEN_KERNEL_PATH (colon-separated), then the build's kernel folder
($MECHGEN_NO_DEFAULT_KERNELS=1 skips that one). A row whose kernel fails exits 1.
)"},
    {"sample", "MODEL [--kernel KERNEL | --every-kernel DIR] [--count N] [--seed S] [--set NAME=VALUE]... [--symbolic] [--kernels DIR]",
     "seeded random consistent states as CSV (test vectors for firmware and for eval)",
     R"(arguments:
  MODEL             a model file (YAML)
options:
  --kernel KERNEL   write that kernel's inputs, in its order (default: every coordinate, rate
                    and acceleration)
  --every-kernel DIR  write every kernel's inputs, DIR/KERNEL.csv each (the same states --kernel
                    writes), from one derivation; no file appears unless all states assemble
  --count N         how many states (default: 10, 1 to 100000000)
  --seed S          the random generator's seed (default: 1)
  --set NAME=VALUE  a parameter's value instead of the model's default (repeatable)
  --symbolic        solve the states with the symbolic expressions, not the compiled kernels
  --kernels DIR     look for libmechgen_<model>.so in DIR first
Actuated coordinates are drawn around home, rates and accelerations in +-1; the dependent ones
come from the direct kinematics, the forces Q from the inverse dynamics: the compiled kernels
when the model's library was built from this very file, else the symbolic expressions. Fewer
states than N assemble: exit 1.
)"},
    {"gcode",
     "MODEL JOB.gcode [-o CSV] [--summary FILE] [--plot FIGURE.png] [--rate HZ] [--offset X,Y,Z]\n"
     "        [--acceleration A] [--feed F] [--max-velocity V]\n"
     "        [--junction-deviation D | --square-corner-velocity V] [--pulley-radius R | --lead L]\n"
     "        [--set NAME=VALUE]... [--symbolic] [--kernels DIR]",
     "actuator forces along a 3D printer's G-code job",
     R"(arguments:
  MODEL             a model file (YAML) with an inverse_dynamics_task kernel
  JOB.gcode         the job (G0/G1, G90/G91, G92, G4, F, M204 S/P/T, M201 X/Y/Z); - : stdin
options:
  -o CSV            the samples as CSV (default: - , stdout)
  --summary FILE    the summary (default: stderr)
  --plot FIG.png    draw the forces with gnuplot (script beside it, FIG.png.gp; needs -o)
  --rate HZ         samples per second (default: 1000, at most 1e6)
  --offset X,Y,Z    mm added to the G-code position (default: the model's home pose)
  --acceleration A  mm/s^2 until the G-code sets it (default: 3000)
  --feed F          mm/s until the G-code sets it (default: 50)
  --max-velocity V  mm/s, a cap on every move (default: none)
  --junction-deviation D      Marlin's corner rule, mm (default: 0.013)
  --square-corner-velocity V  Klipper's corner rule, mm/s (instead of D)
  --pulley-radius R | --lead L  a transmission: torque and rpm columns (R mm, or L mm/rev)
  --set NAME=VALUE  a parameter's value instead of the model's default (repeatable)
  --symbolic        evaluate the symbolic expressions even when compiled kernels are found
  --kernels DIR     look for libmechgen_<model>.so in DIR first
The moves are planned as printer firmware does (trapezoids, corners, look-ahead over the whole
job), sampled at HZ, and inverse_dynamics_task (and inverse_velocity, rod_tension) is evaluated
at each sample. CSV: t, G-code line, pose and its rates and accelerations, the kernels' outputs,
power Q q_d per actuator, torque and rpm with a transmission, status. The summary: peak and RMS
of each with the time and line of the peak, and the samples that are not ok (exit 1).
docs/gcode.md describes it.
)"},
    {"simulate",
     "MODEL [--duration T] [--dt H] [--integrator rk4|semi_implicit_euler]\n"
     "        [--free | --forces F.csv | --hold | --track [--target NAME=VALUE]... [--move-time M]]\n"
     "        [--kp K] [--kd D] [--set-initial NAME=VALUE]... [--set NAME=VALUE]... [--every N]\n"
     "        [-o FILE] [--kernels DIR]",
     "integrate the motion through the compiled forward dynamics",
     R"(arguments:
  MODEL             a model file (YAML) whose compiled kernels are found (else exit 3)
options:
  --duration T      seconds to simulate (default: 1)
  --dt H            the fixed step, s (default: 1e-3)
  --integrator I    rk4 (default) or semi_implicit_euler
  --free            zero actuator forces (the default)
  --forces F.csv    forces from a table: columns time and Q1..Qn (linear interpolation, the end
                    rows held beyond them)
  --hold            a PD law holding the initial pose, plus the static forces there
  --track           a PD law tracking the cubic move from the initial pose to the targets,
                    plus the move's inverse dynamics (inverse_dynamics_joint) as feed-forward
  --target NAME=VALUE   an actuated coordinate's target (with --track; default: its start)
  --move-time M     the move's duration (with --track; default: T)
  --kp K, --kd D    the PD gains (default: 100 and 10)
  --set-initial NAME=VALUE  the start of an actuated coordinate or of its rate (NAME_d);
                    default: the home pose at rest
  --set NAME=VALUE  a parameter's value instead of the model's default (repeatable)
  --every N         write every N-th step (default: 1)
  -o FILE           the CSV (default: - , stdout)
  --kernels DIR     look for libmechgen_<model>.so in DIR first
Each step evaluates forward_dynamics_joint, then forward_kinematics and forward_velocity
warm-started from the last pose, so that the closure holds. CSV: time, coordinates, rates,
forces, T, U, E = T + U, closure (max |Gamma|) and status; a kernel that fails ends the run with
a last row naming its status, a message and exit 1. docs/simulation.md describes it.
)"},
    {"identify", "MODEL --data FILE --fit NAME[,NAME...] [-o OUT] [--set NAME=VALUE]... [--symbolic] [--kernels DIR]",
     "fit parameters the forces are linear in (masses, inertias) to a measured joint motion",
     R"(arguments:
  MODEL             a model file (YAML) whose sensitivities list inverse_dynamics_joint
options:
  --data FILE       CSV with a header: the joint motion (inverse_dynamics_joint's inputs, e.g.
                    q1 q1_d q1_dd ...) and the measured forces Q1..Qn; extra columns are ignored
  --fit NAMES       the parameters to fit, comma-separated; each must be among the model's
                    sensitivities of inverse_dynamics_joint
  -o OUT            write the report to OUT (a temporary file renamed into place; - : stdout)
  --set NAME=VALUE  a parameter's value instead of the model's default (repeatable): the
                    parameters not fitted keep these values
  --symbolic        evaluate the symbolic expressions even when compiled kernels are found
  --kernels DIR     look for libmechgen_<model>.so in DIR first
The regressor Y = dQ/dtheta comes from inverse_dynamics_joint_sensitivity at the model's values
theta; the fit is the linear least squares Y theta = Q - (Q(theta) - Y theta) over every row and
force (Householder QR with column pivoting). The report (CSV after '#' comment lines) says
whether the forces are linear in theta (Q(0) + Y theta reproduces Q(theta) to 1e-9 of the
largest force; otherwise the fit is that of the linearisation at the model's values, and the exit
status is 1), the rank, then quantity,value,standard_error per parameter or, for data that
cannot tell some apart, per identifiable combination (base parameter, e.g. m1 + 3*m2),
and the residual.
)"},
    {"calibrate",
     "MODEL --probes FILE --fit NAME,NAME,... [--set NAME=VALUE]... [--homed-height MM]\n"
     "        [--height OUTPUT] [--height-offset PARAMETER] [--max-iterations N] [-o FILE] [--kernels DIR]",
     "fit parameters to probe measurements (Levenberg-Marquardt) and print firmware settings",
     R"(arguments:
  MODEL             a model file (YAML) whose compiled kernels include
                    forward_kinematics_sensitivity (the model's `sensitivities:` key)
options:
  --probes FILE     CSV with a header: the forward kinematics' inputs (the actuated coordinates
                    at each probe, e.g. q1,q2,q3) and `height`, the nozzle's measured height
                    above the bed there (0 for a nozzle-contact probe); other columns ignored
  --fit NAMES       the parameters to fit, comma-separated; each needs its sensitivity
  --set NAME=VALUE  a parameter's start value instead of the model's default (repeatable); the
                    start values are the geometry the firmware used when it probed
  --homed-height MM the firmware's current M665 H, for the absolute H in the printed lines
  --height OUTPUT   the forward kinematics' output that is the height (default for the
                    calibrated delta: z)
  --height-offset P the parameter subtracted from it (default for the calibrated delta: PQ;
                    - : none)
  --max-iterations N  at most N Levenberg-Marquardt steps (default: 100)
  -o FILE           write the report to FILE (temporary file, then renamed; default: stdout)
  --kernels DIR     look for libmechgen_<model>.so in DIR first
Residuals are (height output - offset)(probe; parameters) - measured height; their Jacobian comes
from the compiled sensitivity kernel, never from finite differences. The report: iterations,
RMS and largest residual before and after, the fitted values with their standard errors
(sigma^2 (J^T J)^-1, sigma^2 = |r|^2/(m - n)), the correlation matrix, and for the calibrated
delta the RepRapFirmware and Marlin M665/M666 lines and what they cannot take. A fit that does
not converge exits 1; a bad probe file prints FILE:LINE:COLUMN and exits 2. docs/calibration.md
describes the probe format and the firmware mapping.
)"},
};

}  // namespace

const CommandHelp* command_help(const std::string& name) {
  for (const CommandHelp& c : commands)
    if (name == c.name) return &c;
  return nullptr;
}

std::string usage_text(const CommandHelp& c) {
  return std::string("usage: mechgen ") + c.name + " " + c.synopsis + "\n\n" + c.summary + ".\n\n" + c.details + "\n" + exit_codes;
}

std::string general_help() {
  std::string text =
      "usage: mechgen <command> [options]\n"
      "       mechgen <command> --help   that command's arguments, options and defaults\n\n"
      "Turns a mechanism description (a YAML model file) into verified C++ kernels.\n\n"
      "commands:\n";
  for (const CommandHelp& c : commands)
    text += std::string("  ") + c.name + " " + c.synopsis + "\n      " + c.summary + "\n";
  text += "  help [COMMAND]        this text, or a command's\n"
          "  version               the generator's and GiNaC's versions\n\n";
  return text + exit_codes;
}

}  // namespace mechgen::cli
