// mechgen gcode: a G-code job → the planned motion of the tool point → the model's task-space
// inverse dynamics at every sample: CSV of the forces, power and tensions, a summary of their
// peaks (with the G-code line of each), and a gnuplot figure. docs/gcode.md describes it.
#include "gcode/gcode_parser.hpp"
#include "gcode/job_report.hpp"
#include "gcode/motion_planner.hpp"
#include "evaluate/evaluate.hpp"
#include "evaluate/sampling.hpp"
#include "load/loader.hpp"
#include "cli.hpp"
#include "progress.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

namespace mechgen::cli {

namespace {

struct Options {
  std::string model, job, output = "-", summary, plot, kernels;
  std::vector<std::string> assignments;
  bool symbolic = false;
  double rate = 1000;
  std::optional<std::array<double, 3>> offset;  // mm; none: the task coordinates' home pose
  gcode::ParserSettings parser;
  gcode::PlannerSettings planner;
  double pulley_radius = 0, lead = 0;  // mm, mm/rev; 0: none
};

std::array<double, 3> triple(const std::string& option, const std::string& text) {
  std::array<double, 3> v{};
  std::istringstream in(text);
  std::string field;
  int n = 0;
  while (std::getline(in, field, ',')) {
    if (n == 3) throw UsageError(option + " needs X,Y,Z (three numbers, mm), got '" + text + "'");
    v[n++] = real_value(option, field);  // "not a number: 'a'" for a field that is not one
  }
  if (n != 3 || text.back() == ',') throw UsageError(option + " needs X,Y,Z (three numbers, mm), got '" + text + "'");
  return v;
}

Options parse_options(const std::vector<std::string>& args) {
  Options o;
  std::vector<std::string> positional;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-o") o.output = option_value(args, i);
    else if (a == "--summary") o.summary = option_value(args, i);
    else if (a == "--plot") o.plot = option_value(args, i);
    else if (a == "--kernels") o.kernels = option_value(args, i);
    else if (a == "--set") o.assignments.push_back(option_value(args, i));
    else if (a == "--symbolic") o.symbolic = true;
    else if (a == "--rate") o.rate = positive_value(a, option_value(args, i));
    else if (a == "--offset") o.offset = triple(a, option_value(args, i));
    else if (a == "--acceleration") o.parser.acceleration = positive_value(a, option_value(args, i));
    else if (a == "--feed") o.parser.feed = positive_value(a, option_value(args, i));
    else if (a == "--max-velocity") o.planner.max_velocity = positive_value(a, option_value(args, i));
    else if (a == "--junction-deviation") o.planner.junction_deviation = positive_value(a, option_value(args, i));
    else if (a == "--square-corner-velocity") o.planner.square_corner_velocity = positive_value(a, option_value(args, i));
    else if (a == "--pulley-radius") o.pulley_radius = positive_value(a, option_value(args, i));
    else if (a == "--lead") o.lead = positive_value(a, option_value(args, i));
    else if (a.size() > 1 && a[0] == '-') throw UsageError("unknown option " + a);
    else positional.push_back(a);
  }
  if (positional.size() != 2) throw UsageError("gcode needs MODEL and a G-code file (- for stdin)");
  if (o.pulley_radius > 0 && o.lead > 0) throw UsageError("give --pulley-radius or --lead, not both");
  if (!o.plot.empty() && o.output == "-") throw UsageError("--plot needs the CSV in a file (-o FILE): the figure reads it");
  if (o.rate > 1e6) throw UsageError("--rate must be at most 1e6 Hz");
  o.model = positional[0];
  o.job = positional[1];
  return o;
}

/// One kernel, compiled when the model's library has it, else GiNaC's expressions.
struct KernelCall {
  const Kernel* kernel = nullptr;
  const mechgen_kernel_info* compiled = nullptr;
  std::vector<double> out;
  Status run(const Model& model, const std::vector<double>& parameters, const std::vector<double>& in) {
    out.resize(kernel->outputs.size());
    // the kernel's inputs are the first of `in` (task_kernel checked their names)
    if (compiled) return static_cast<Status>(compiled->run_d(parameters.data(), in.data(), out.data()));
    const std::vector<double> inputs(in.begin(), in.begin() + static_cast<long>(kernel->inputs.size()));
    return evaluate_symbolic(model, *kernel, parameters, inputs, out);
  }
};

/// The kernel `name` when its inputs are the first inputs of `dynamics` (task pose, rates, ...).
std::unique_ptr<KernelCall> task_kernel(const Derivation& d, const std::string& name, const Kernel& dynamics) {
  const Kernel* k = find_kernel(d, name);
  if (!k || k->inputs.size() > dynamics.inputs.size()) return nullptr;
  for (size_t i = 0; i < k->inputs.size(); ++i)
    if (k->inputs[i].name != dynamics.inputs[i].name) return nullptr;
  auto call = std::make_unique<KernelCall>();
  call->kernel = k;
  return call;
}

std::string number(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);  // shortest round trip
  return std::string(buffer, result.ptr);
}

std::string mm(const std::array<double, 3>& v) {
  return "(" + number(v[0]) + ", " + number(v[1]) + ", " + number(v[2]) + ") mm";
}

/// The model side of a job: its kernels, the frame and the units.
struct Setup {
  Model model;
  Derivation derivation;
  std::vector<double> parameters;
  KernelCall dynamics;                                ///< inverse_dynamics_task
  std::unique_ptr<KernelCall> velocity, tension;      ///< inverse_velocity, rod_tension (when there)
  std::array<double, 3> offset{};                     ///< mm, added to the G-code's coordinates
  double to_model = 1e-3;                             ///< model length unit per mm
  size_t actuators = 0;
  size_t output_columns = 0;  ///< CSV columns between the task state and status
};

/// The transmission factors: motor torque = Q · torque_per_force, motor speed in rpm = q̇ · rpm_per_speed.
struct Transmission {
  double torque_per_force = 0, rpm_per_speed = 0;
  std::string text;
};

std::unique_ptr<Setup> load_setup(const Options& o) {
  auto s = std::make_unique<Setup>();
  s->model = load_model(o.model);
  s->derivation = derive(s->model);
  s->parameters = parameters_with(s->model, o.assignments);
  const Kernel* dynamics = find_kernel(s->derivation, "inverse_dynamics_task");
  if (!dynamics) throw std::runtime_error(o.model + ": the model has no inverse_dynamics_task kernel, which gcode evaluates");
  const std::vector<Coordinate>& task = s->model.dependent;
  if (task.size() != 3 || dynamics->inputs.size() != 9)
    throw std::runtime_error(o.model + ": gcode drives three task coordinates (G-code X Y Z); the model has " +
                             std::to_string(task.size()));
  for (const Coordinate& c : task)
    if (c.unit != task.front().unit || (c.unit != "m" && c.unit != "mm"))
      throw std::runtime_error(o.model + ": gcode needs the task coordinates in m or mm; " + c.name + " is in '" + c.unit + "'");
  s->to_model = task.front().unit == "m" ? 1e-3 : 1.0;
  s->actuators = s->model.actuated.size();
  s->dynamics.kernel = dynamics;
  s->velocity = task_kernel(s->derivation, "inverse_velocity", *dynamics);
  s->tension = task_kernel(s->derivation, "rod_tension", *dynamics);
  if (o.offset)
    s->offset = *o.offset;
  else
    for (int k = 0; k < 3; ++k) s->offset[k] = task[k].home.to_double() / s->to_model;
  if (!o.symbolic) {
    const CompiledModel library = find_compiled_model(s->model, o.kernels);
    if (!library.info)
      std::cerr << "mechgen: note: " << o.model << ": " << library.why_not << "; evaluating with GiNaC numerics (slow)\n";
    s->dynamics.compiled = compiled_kernel(library, *dynamics);
    if (s->velocity) s->velocity->compiled = compiled_kernel(library, *s->velocity->kernel);
    if (s->tension) s->tension->compiled = compiled_kernel(library, *s->tension->kernel);
  }
  return s;
}

Transmission transmission(const Options& o, const Setup& s) {
  Transmission t;
  if (o.pulley_radius <= 0 && o.lead <= 0) return t;
  for (const Coordinate& q : s.model.actuated)
    if (q.unit != "m") throw UsageError("--pulley-radius and --lead need linear actuators (in m); " + q.name + " is in '" + q.unit + "'");
  const double pi = 3.14159265358979323846;
  if (o.pulley_radius > 0) {  // belt on a pulley of radius r: τ = Q r, ω = q̇ / r
    const double r = o.pulley_radius * 1e-3;
    t.torque_per_force = r, t.rpm_per_speed = 60 / (2 * pi * r);
    t.text = "transmission: pulley radius " + number(o.pulley_radius) + " mm (torque = Q r, speed = q_d / r)";
  } else {  // lead screw of lead L per revolution: τ = Q L / 2π, n = q̇ / L
    const double lead = o.lead * 1e-3;
    t.torque_per_force = lead / (2 * pi), t.rpm_per_speed = 60 / lead;
    t.text = "transmission: lead " + number(o.lead) + " mm/rev (torque = Q L / 2 pi, speed = q_d / L), no losses";
  }
  return t;
}

std::vector<std::string> settings_text(const Options& o, const Setup& s) {
  const std::string& x = s.model.dependent[0].name;
  const std::string& y = s.model.dependent[1].name;
  const std::string& z = s.model.dependent[2].name;
  std::vector<std::string> lines;
  std::string corner = "junction deviation " + number(o.planner.junction_deviation) + " mm";
  if (o.planner.square_corner_velocity > 0)
    corner = "square corner velocity " + number(o.planner.square_corner_velocity) + " mm/s (junction deviation V^2 (sqrt 2 - 1) / a)";
  lines.push_back("planner: trapezoids, " + corner + ", look-ahead over the whole job; until the G-code sets them: " +
                  number(o.parser.acceleration) + " mm/s^2, " + number(o.parser.feed) + " mm/s" +
                  (std::isfinite(o.planner.max_velocity) ? ", speed cap " + number(o.planner.max_velocity) + " mm/s" : ""));
  lines.push_back("frame: (" + x + ", " + y + ", " + z + ") = (G-code X Y Z + offset) x " + number(s.to_model) + " " +
                  s.model.dependent[0].unit + "/mm; offset " + mm(s.offset) +
                  (!o.offset ? " (the model's home pose: G-code 0,0,0 is " + x + " " + y + " " + z + " home)" : ""));
  auto how = [](const KernelCall& k) { return k.kernel->name + (k.compiled ? " (compiled)" : " (GiNaC numerics)"); };
  lines.push_back("kernels: " + how(s.dynamics) + (s.velocity ? ", " + how(*s.velocity) : "") +
                  (s.tension ? ", " + how(*s.tension) : ""));
  return lines;
}

/// The CSV header: t, line, the task state, then each kernel's outputs, power, motor, status.
size_t write_header(std::ostream& out, const Setup& s, const Transmission& drive) {
  std::ostringstream csv;
  out << "t,line";
  for (const Variable& v : s.dynamics.kernel->inputs) out << ',' << v.name;
  for (const Variable& v : s.dynamics.kernel->outputs) csv << ',' << v.name;
  if (s.velocity) {
    for (const Variable& v : s.velocity->kernel->outputs) csv << ',' << v.name;
    for (size_t i = 0; i < s.actuators; ++i) csv << ",power_" << s.model.actuated[i].name;
  }
  if (s.tension)
    for (const Variable& v : s.tension->kernel->outputs) csv << ',' << v.name;
  if (drive.torque_per_force > 0) {
    for (size_t i = 0; i < s.actuators; ++i) csv << ",torque_" << s.model.actuated[i].name;
    if (s.velocity)
      for (size_t i = 0; i < s.actuators; ++i) csv << ",rpm_" << s.model.actuated[i].name;
  }
  const std::string outputs = csv.str();
  out << outputs << ",status\n";
  return static_cast<size_t>(std::count(outputs.begin(), outputs.end(), ','));
}

/// The report's columns (names, units, CSV column numbers) in the order write_header writes them.
void declare_columns(gcode::JobReport& r, const Setup& s, const Transmission& drive) {
  int column = 3 + static_cast<int>(s.dynamics.kernel->inputs.size());
  const std::vector<Variable>& forces = s.dynamics.kernel->outputs;
  for (size_t i = 0; i < s.actuators; ++i) {
    // a force on a linear actuator, a torque on a revolute one, unless the kernel says otherwise
    const std::string& q = s.model.actuated[i].unit;
    const std::string unit = !forces[i].unit.empty() ? forces[i].unit : q == "m" ? "N" : q == "rad" ? "N m" : "";
    r.forces.push_back({forces[i].name, unit, column + static_cast<int>(i)});
  }
  column += static_cast<int>(forces.size());
  if (s.velocity) {
    column += static_cast<int>(s.velocity->kernel->outputs.size());
    for (size_t i = 0; i < s.actuators; ++i) r.powers.push_back({"power_" + s.model.actuated[i].name, "W", column++});
  }
  if (s.tension)
    for (const Variable& v : s.tension->kernel->outputs) r.tensions.push_back({v.name, v.unit.empty() && s.to_model == 1e-3 ? "N" : v.unit, column++});
  if (drive.torque_per_force > 0) {
    for (size_t i = 0; i < s.actuators; ++i) r.torques.push_back({"torque_" + s.model.actuated[i].name, "N m", column++});
    if (s.velocity)
      for (size_t i = 0; i < s.actuators; ++i) r.speeds.push_back({"rpm_" + s.model.actuated[i].name, "rpm", column++});
  }
}

/// Evaluates the kernels at one sample and writes its CSV row; returns its status.
Status write_sample(std::ostream& csv, Setup& s, const Transmission& drive, double t, const gcode::ToolState& tool,
                    gcode::JobReport& r) {
  std::vector<double> state;  // the task pose, rates and accelerations in the model's units
  for (const auto* v : {&tool.position, &tool.velocity, &tool.acceleration})
    for (int k = 0; k < 3; ++k) state.push_back(((*v)[k] + (v == &tool.position ? s.offset[k] : 0.0)) * s.to_model);
  std::string row = number(t) + ',' + std::to_string(tool.line);
  for (double v : state) row += ',' + number(v);
  Status status = s.dynamics.run(s.model, s.parameters, state);
  if (status == Status::ok && s.velocity) status = s.velocity->run(s.model, s.parameters, state);
  if (status == Status::ok && s.tension) status = s.tension->run(s.model, s.parameters, state);
  if (status != Status::ok) {
    csv << row << std::string(s.output_columns, ',') << ',' << to_string(status) << '\n';
    r.add_failure(t, tool.line, status);
    return status;
  }
  auto put = [&](double v) { row += ',' + number(v); };
  for (double v : s.dynamics.out) put(v);
  for (size_t i = 0; i < s.actuators; ++i) r.forces[i].add(s.dynamics.out[i], t, tool.line);
  if (s.velocity) {
    for (double v : s.velocity->out) put(v);
    for (size_t i = 0; i < s.actuators; ++i) {
      const double power = s.dynamics.out[i] * s.velocity->out[i];  // Q_i q̇_i
      put(power);
      r.powers[i].add(power, t, tool.line);
    }
  }
  if (s.tension)
    for (size_t i = 0; i < s.tension->out.size(); ++i) put(s.tension->out[i]), r.tensions[i].add(s.tension->out[i], t, tool.line);
  if (drive.torque_per_force > 0) {
    for (size_t i = 0; i < s.actuators; ++i) {
      const double torque = s.dynamics.out[i] * drive.torque_per_force;
      put(torque), r.torques[i].add(torque, t, tool.line);
    }
    for (size_t i = 0; i < r.speeds.size(); ++i) {
      const double rpm = s.velocity->out[i] * drive.rpm_per_speed;
      put(rpm), r.speeds[i].add(rpm, t, tool.line);
    }
  }
  csv << row << ",ok\n";
  return status;
}

std::ostream& open_output(const std::string& path, std::ofstream& file) {
  if (path == "-") return std::cout;
  file.open(path);
  if (!file) throw IoError("cannot write " + path);
  return file;
}

void draw(const Options& o, const gcode::JobReport& r) {
  const std::string script = o.plot + ".gp";
  {
    std::ofstream out(script);
    if (!out) throw IoError("cannot write " + script);
    gcode::write_plot_script(out, r, o.output, o.plot);
    if (!out.flush()) throw IoError("cannot write " + script);
  }
  std::string command = "gnuplot '";
  for (char c : script) command += c == '\'' ? std::string("'\\''") : std::string(1, c);
  command += "'";
  if (std::system(command.c_str()) != 0)
    std::cerr << "mechgen: warning: gnuplot did not draw " << o.plot << "; the script is " << script << '\n';
}

int run_samples(const Options& o, Setup& s, const Transmission& drive, const gcode::Plan& plan, gcode::JobReport& r) {
  std::ofstream file;
  std::ostream& csv = open_output(o.output, file);
  s.output_columns = write_header(csv, s, drive);
  declare_columns(r, s, drive);
  gcode::PlanSampler sampler(plan);
  const long count = static_cast<long>(std::floor(plan.duration * o.rate + 1e-9)) + 1;
  {
    Progress progress("mechgen gcode", static_cast<std::size_t>(count), "samples");  // erased before the summary
    for (long k = 0; k < count; ++k) {
      const double t = static_cast<double>(k) / o.rate;
      write_sample(csv, s, drive, t, sampler.at(t), r);
      progress.update(static_cast<std::size_t>(k + 1));
    }
  }
  r.samples = count;
  if (!csv.flush()) throw IoError("cannot write " + o.output);
  if (file.is_open()) file.close();
  if (o.summary.empty()) {
    gcode::write_summary(std::cerr, r);
  } else {
    std::ofstream summary(o.summary);
    gcode::write_summary(summary, r);
    if (!summary.flush()) throw IoError("cannot write " + o.summary);
  }
  if (!o.plot.empty()) draw(o, r);
  return r.failed ? failure : success;
}

}  // namespace

int gcode(const std::vector<std::string>& args) {
  const Options o = parse_options(args);
  // the job first: its errors need no model
  const gcode::ParserSettings& parser = o.parser;
  gcode::Program program;
  try {
    if (o.job == "-") {
      program = gcode::parse(std::cin, "<stdin>", parser);
    } else {
      std::ifstream in(o.job);
      if (!in) throw IoError("cannot read " + o.job);
      program = gcode::parse(in, o.job, parser);
    }
  } catch (const gcode::GcodeError& error) {
    throw UsageError(std::string(error.what()));
  }
  const gcode::Plan plan = gcode::plan_motion(program.moves, o.planner);
  const std::unique_ptr<Setup> setup = load_setup(o);
  const Transmission drive = transmission(o, *setup);

  gcode::JobReport report;
  report.model = setup->model.name;
  report.job = o.job == "-" ? "<stdin>" : o.job;
  report.lines = program.lines;
  report.moves = static_cast<int>(program.moves.size());
  report.duration = plan.duration;
  report.rate = o.rate;
  report.settings = settings_text(o, *setup);
  if (!drive.text.empty()) report.settings.push_back(drive.text);
  report.warnings = program.warnings;
  return run_samples(o, *setup, drive, plan, report);
}

}  // namespace mechgen::cli
