// `mechgen simulate` as a user runs it, through the compiled kernels: free motion under gravity of
// both models (energy conserved, closure kept, the delta's mass centre on the free-fall parabola),
// a forces table, the PD hold and the tracking of a cubic move against closed-form motions, and
// the failure and usage paths.
// The expected values come from mechanics (the parabola, the paper's static force), not from
// the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace {

struct Result {
  int exit_code = -1;
  std::string out, err;
};

std::filesystem::path scratch() {
  const auto dir = std::filesystem::temp_directory_path() / ("mechgen_simulate_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

/// Runs `mechgen simulate ARGS` from the source folder (`env`: assignments before it).
Result simulate(const std::string& args, const std::string& env = "") {
  const auto dir = scratch();
  const std::string command = std::string("cd ") + MECHGEN_SOURCE_DIR + " && " + env + " " + MECHGEN_EXECUTABLE +
                              " simulate " + args +
                              (args.find("--kernels") == std::string::npos ? std::string(" --kernels ") + MECHGEN_KERNEL_DIR : "") +
                              " > " +
                              (dir / "out").string() + " 2> " + (dir / "err").string() + " < /dev/null";
  const int status = std::system(command.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::stringstream o, e;
  o << std::ifstream(dir / "out").rdbuf();
  e << std::ifstream(dir / "err").rdbuf();
  r.out = o.str();
  r.err = e.str();
  return r;
}

/// The CSV as columns by header name (the status column as 1 for ok, 0 otherwise).
struct Table {
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> column;
  std::vector<std::string> status;
  const std::vector<double>& operator[](const std::string& name) const { return column.at(name); }
  std::size_t rows() const { return status.size(); }
};

Table parse(const std::string& text) {
  Table t;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::istringstream names(line);
  for (std::string name; std::getline(names, name, ',');) t.header.push_back(name);
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string field;
    for (std::size_t c = 0; c < t.header.size() && std::getline(fields, field, ','); ++c) {
      if (t.header[c] == "status") t.status.push_back(field);
      else t.column[t.header[c]].push_back(field.empty() ? std::nan("") : std::stod(field));
    }
  }
  return t;
}

double max_abs_change(const std::vector<double>& v) {
  double worst = 0;
  for (double x : v) worst = std::max(worst, std::abs(x - v.front()));
  return worst;
}

const std::string delta = "models/prismatic_delta.yaml";
const std::string capaman = "models/capaman.yaml";

// The delta model's masses and g (models/prismatic_delta.yaml): carts, rods (lumped: half at
// each end), platform.
constexpr double m_cart = 0.25, m_link = 0.02, m_plat = 0.5, g = 9.81;
constexpr double total_mass = 3 * m_cart + 6 * m_link + m_plat;

/// Free motion, RK4, h = 1e-4 s, 1 s: the carts thrown upward with unequal rates (so that the
/// platform swings 13 cm sideways and back; 1 s of free flight needs at least g/8 = 1.23 m of
/// rail, which the model's rails, unbounded, have).
const std::string delta_throw = delta + " --free --dt 1e-4 --set-initial q1_d=5.005 --set-initial q2_d=4.905"
                                        " --set-initial q3_d=4.805";

TEST(Simulate, DeltaFreeMotionConservesEnergyAndItsMassCentreFallsFreely) {
  const Result r = simulate(delta_throw);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = parse(r.out);
  ASSERT_EQ(t.rows(), 10001u);
  EXPECT_EQ(t["time"].back(), 1.0);
  const double peak_kinetic = *std::max_element(t["T"].begin(), t["T"].end());
  EXPECT_GT(peak_kinetic, 10.0);
  // Total energy drift relative to the peak kinetic energy (E itself depends on U's datum).
  EXPECT_LE(max_abs_change(t["E"]) / peak_kinetic, 1e-8);
  // The closure: |P_i − A_i|² − l² [m²]; 1e-13 m² is a rod length error below 1e-12 m (2l > 0.1 m).
  EXPECT_LE(*std::max_element(t["closure"].begin(), t["closure"].end()), 1e-13);
  // Rails and rods push sideways only, Q = 0: the mass centre's height is a free-fall parabola.
  auto centre = [&](const char* suffix, std::size_t k) {
    const std::string s = suffix;
    return ((m_cart + m_link) * (t["q1" + s][k] + t["q2" + s][k] + t["q3" + s][k]) + (3 * m_link + m_plat) * t["z" + s][k]) /
           total_mass;
  };
  double worst = 0;
  for (std::size_t k = 0; k < t.rows(); ++k) {
    const double time = t["time"][k];
    worst = std::max(worst, std::abs(centre("", k) - (centre("", 0) + centre("_d", 0) * time - g * time * time / 2)));
    ASSERT_EQ(t.status[k], "ok") << "t = " << time;
  }
  EXPECT_LE(worst, 1e-10) << "m";
  // It went up and came down (the carts fall), and the platform moved sideways.
  EXPECT_LT(t["q1_d"].back(), -4.0);
  EXPECT_GT(max_abs_change(t["y"]), 0.05);
  for (const char* forces : {"Q1", "Q2", "Q3"}) EXPECT_EQ(max_abs_change(t[forces]), 0.0);
}

TEST(Simulate, CapamanFreeSwingConservesEnergyOnTheClosure) {
  // The home pose (cranks up) is CaPaMan's unstable equilibrium; the free motion that stays in
  // its workspace for 1 s swings about the stable one, cranks down: from −60°, −70°, −50° at rest.
  const Result r = simulate(capaman + " --dt 1e-4 --set-initial alpha1=-1.0471975511965976"
                                      " --set-initial alpha2=-1.2217304763960306 --set-initial alpha3=-0.8726646259971648");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = parse(r.out);
  ASSERT_EQ(t.rows(), 10001u);
  const double peak_kinetic = *std::max_element(t["T"].begin(), t["T"].end());
  EXPECT_GT(peak_kinetic, 0.4);
  EXPECT_LE(max_abs_change(t["E"]) / peak_kinetic, 1e-8);
  EXPECT_LE(*std::max_element(t["closure"].begin(), t["closure"].end()), 1e-13);
  EXPECT_GT(max_abs_change(t["alpha2"]), 0.5);  // a swing of the cranks …
  EXPECT_GT(max_abs_change(t["roll"]), 0.1);    // … that tilts the platform (roll from −0.073 to 0.071 rad)
  EXPECT_EQ(std::count(t.status.begin(), t.status.end(), "ok"), 10001);
}

TEST(Simulate, ForcesTableLiftsTheDeltaAsTheClosedFormSays) {
  // Q_i = Mg/3 + a·t for t ≤ 1 s, then held at Mg/3 + a: by symmetry the delta translates
  // vertically, M z̈ = 3a·t, so Δq = a t³/(2M) at t ≤ 1 and then grows with a constant 3a/M.
  const double a = 0.5, hover = total_mass * g / 3;
  const auto path = scratch() / "forces.csv";
  {
    std::ofstream f(path);
    f.precision(17);
    f << "time,Q3,Q1,Q2,comment\n0," << hover << ',' << hover << ',' << hover << ",start\n1," << hover + a << ','
      << hover + a << ',' << hover + a << ",end\n";
  }
  const Result r = simulate(delta + " --duration 1.5 --dt 1e-3 --every 500 --forces " + path.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = parse(r.out);
  ASSERT_EQ(t.rows(), 4u);  // 0, 0.5, 1, 1.5 s
  const double q0 = t["q1"][0];
  EXPECT_NEAR(t["q1"][1] - q0, a * 0.125 / (2 * total_mass), 1e-12);
  EXPECT_NEAR(t["Q2"][1], hover + a * 0.5, 1e-12);  // linear interpolation
  EXPECT_NEAR(t["q2"][2] - q0, a / (2 * total_mass), 1e-12);
  const double after = a / (2 * total_mass) + 1.5 * a / total_mass * 0.5 + 1.5 * a / total_mass * 0.25;
  EXPECT_NEAR(t["q3"][3] - q0, after, 1e-12);
  EXPECT_NEAR(t["Q3"][3], hover + a, 1e-12);  // held after the last row
  EXPECT_NEAR(t["x"][3], 0.0, 1e-12);
}

TEST(Simulate, HoldKeepsTheHomePoseAndDampsAKick) {
  const Result still = simulate(delta + " --hold --dt 1e-3 --every 1000");
  ASSERT_EQ(still.exit_code, 0) << still.err;
  const Table s = parse(still.out);
  EXPECT_NEAR(s["Q1"][0], 4.4799, 5e-5);  // paper 001 eq. 16: 4.4799 N per actuator at rest in the centre
  EXPECT_LE(max_abs_change(s["q1"]), 1e-12);
  const Result kicked = simulate(delta + " --hold --kp 2000 --kd 60 --dt 1e-3 --set-initial q1_d=0.1");
  ASSERT_EQ(kicked.exit_code, 0) << kicked.err;
  const Table k = parse(kicked.out);
  EXPECT_GT(max_abs_change(k["q1"]), 1e-3);
  EXPECT_LT(std::abs(k["q1"].back() - k["q1"][0]), 1e-6);
  EXPECT_LT(std::abs(k["q1_d"].back()), 1e-5);
}

TEST(Simulate, TrackFollowsTheCubicMoveWithTheInverseDynamicsAsFeedForward) {
  // CaPaMan's cranks 60° → 120° in 0.5 s on the cubic law of paper 002 eq. 2. Without PD gains
  // the motion follows from the feed-forward alone (inverse dynamics of the reference, forward
  // dynamics of the simulation), about an unstable pose; with them too.
  const double from = 3.14159265358979323846 / 3, to = 2 * from, move = 0.5;
  // (Only the move: after it the reference's acceleration jumps to 0, which costs RK4 its order
  // over the step after the jump.)
  const std::string args = capaman + " --track --duration 0.5 --dt 1e-3 --every 10"
                                     " --set-initial alpha1=1.0471975511965976 --set-initial alpha2=1.0471975511965976"
                                     " --set-initial alpha3=1.0471975511965976 --target alpha1=2.0943951023931953"
                                     " --target alpha2=2.0943951023931953 --target alpha3=2.0943951023931953";
  for (const std::string gains : {" --kp 0 --kd 0", ""}) {
    const Result r = simulate(args + gains);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Table t = parse(r.out);
    ASSERT_EQ(t.rows(), 51u);
    double worst = 0;
    for (std::size_t k = 0; k < t.rows(); ++k) {
      const double tau = t["time"][k] / move;
      const double reference = from + (to - from) * (3 * tau * tau - 2 * tau * tau * tau);
      for (const char* crank : {"alpha1", "alpha2", "alpha3"}) worst = std::max(worst, std::abs(t[crank][k] - reference));
    }
    EXPECT_LT(worst, 1e-7) << "rad," << gains;
    EXPECT_GT(t["Q1"][0], 0.5);  // it takes a torque to start the move
    EXPECT_LT(t["Q1"][50], -0.5);  // and to stop it
  }
  EXPECT_EQ(simulate(delta + " --target q1=0.3").exit_code, 2);
}

TEST(Simulate, AFailingKernelEndsTheRunWithItsStatus) {
  // One cart thrown 5 m/s faster than the others: the platform leaves the workspace.
  const Result r = simulate(delta + " --dt 1e-3 --set-initial q1_d=5");
  EXPECT_EQ(r.exit_code, 1);
  const Table t = parse(r.out);
  ASSERT_GE(t.rows(), 2u);
  EXPECT_EQ(t.status.back(), "outside_workspace");
  EXPECT_EQ(std::count(t.status.begin(), t.status.end(), "ok"), static_cast<long>(t.rows() - 1));
  EXPECT_TRUE(std::isnan(t["q1"].back()));
  EXPECT_NE(r.err.find("mechgen: error: at t = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("returned outside_workspace"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("error:"), r.err.rfind("error:")) << r.err;
}

TEST(Simulate, HeaderSemiImplicitEulerAndEvery) {
  const Result r = simulate(capaman + " --integrator semi_implicit_euler --duration 0.01 --dt 1e-3 --every 4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Table t = parse(r.out);
  const std::vector<std::string> first = {"time", "alpha1", "alpha2", "alpha3", "x", "y", "z", "yaw"};
  EXPECT_TRUE(std::equal(first.begin(), first.end(), t.header.begin()));
  const std::vector<std::string> last = {"Q1", "Q2", "Q3", "T", "U", "E", "closure", "status"};
  EXPECT_TRUE(std::equal(last.begin(), last.end(), t.header.end() - static_cast<long>(last.size())));
  EXPECT_EQ(t["time"], (std::vector<double>{0, 0.004, 0.008, 0.01}));
  EXPECT_EQ(max_abs_change(t["alpha1"]), 0.0);  // the home pose is an equilibrium
}

TEST(Simulate, TheOutputFileAppearsWholeOrNotAtAll) {
  const auto dir = scratch() / "whole";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "run.csv").string();
  { std::ofstream(file) << "previous\n"; }
  // Killed in the middle of a long run: the previous file is untouched.
  const Result killed = simulate(delta + " --duration 1e6 --every 100000 -o " + file, "timeout -s KILL 1");
  EXPECT_NE(killed.exit_code, 0);
  std::stringstream before;
  before << std::ifstream(file).rdbuf();
  EXPECT_EQ(before.str(), "previous\n");
  // A run that ends (here with a failing kernel) replaces it, with every row up to the failure.
  const Result failed = simulate(delta + " --dt 1e-3 --set-initial q1_d=5 -o " + file);
  EXPECT_EQ(failed.exit_code, 1);
  std::stringstream after;
  after << std::ifstream(file).rdbuf();
  const Table t = parse(after.str());
  ASSERT_GE(t.rows(), 2u);
  EXPECT_EQ(t.status.back(), "outside_workspace");
  std::filesystem::remove_all(dir);
}

TEST(Simulate, UsageIoAndLibraryErrors) {
  for (const std::string& args : std::vector<std::string>{"", "--dt 0 " + delta, "--dt abc " + delta, delta + " --free --hold",
                                 delta + " --set-initial x=0.1", delta + " --set-initial nope=1",
                                 delta + " --integrator euler", delta + " --bogus", delta + " " + delta}) {
    const Result r = simulate(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("see mechgen simulate --help"), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_NE(simulate(delta + " --set-initial z=1").err.find("dependent coordinate"), std::string::npos);
  const Result help = simulate("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("simulate MODEL"), std::string::npos);
  const auto dir = scratch();
  const Result no_file = simulate(delta + " --forces " + (dir / "missing.csv").string());
  EXPECT_EQ(no_file.exit_code, 4) << no_file.err;
  EXPECT_NE(no_file.err.find("cannot read"), std::string::npos) << no_file.err;
  { std::ofstream(dir / "bad.csv") << "time,Q1,Q2\n0,1,2\n"; }
  const Result missing_column = simulate(delta + " --forces " + (dir / "bad.csv").string());
  EXPECT_EQ(missing_column.exit_code, 2);
  EXPECT_NE(missing_column.err.find("no column 'Q3'"), std::string::npos) << missing_column.err;
  { std::ofstream(dir / "backwards.csv") << "time,Q1,Q2,Q3\n1,0,0,0\n0.5,0,0,0\n"; }
  const Result backwards = simulate(delta + " --forces " + (dir / "backwards.csv").string());
  EXPECT_EQ(backwards.exit_code, 2);
  EXPECT_NE(backwards.err.find("backwards.csv:3: the times must increase strictly"), std::string::npos) << backwards.err;
  const Result unwritable = simulate(delta + " -o " + (dir / "no/such/folder.csv").string());
  EXPECT_EQ(unwritable.exit_code, 4) << unwritable.err;
  // Without its compiled kernels a model cannot be simulated (GiNaC numerics would be too slow).
  const Result no_library = simulate(delta + " --kernels " + dir.string(), "MECHGEN_NO_DEFAULT_KERNELS=1");
  EXPECT_EQ(no_library.exit_code, 3);
  EXPECT_NE(no_library.err.find("simulate runs the compiled kernels"), std::string::npos) << no_library.err;
}

}  // namespace
