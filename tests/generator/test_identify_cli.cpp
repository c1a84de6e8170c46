// `mechgen identify` as a user runs it, on synthetic motion data from the independent references
// (tests/reference/: their own kinematics and inverse dynamics, no generated code): CaPaMan's
// platform, crank and coupler masses come back to 1e-9; its crank and follower masses, which
// enter the dynamics alike (a parallelogram: the two move as one), and the delta's three masses
// (the lumped model sees m_cart + m_link and m_plat + 3 m_link, paper 001 eq. 14) are reported as
// the combinations the data fix, with the true combined values. A parameter the forces are not
// linear in (the slider's rod length) is said to be so, with exit 1.
#include "capaman_reference.hpp"
#include "prismatic_delta_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <random>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out, err;
};

fs::path scratch() {
  const auto dir = fs::temp_directory_path() / ("mechgen_identify_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

Result identify(const std::string& args) {
  const auto dir = scratch();
  const std::string command = std::string("cd ") + MECHGEN_SOURCE_DIR + " && " + MECHGEN_EXECUTABLE + " identify " +
                              args + " --kernels " + MECHGEN_KERNEL_DIR + " > " + (dir / "out").string() + " 2> " +
                              (dir / "err").string() + " < /dev/null";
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

/// The report's quantity,value rows: quantity text → value.
std::map<std::string, double> quantities(const std::string& report) {
  std::map<std::string, double> q;
  std::istringstream in(report);
  std::string line;
  bool table = false;
  while (std::getline(in, line)) {
    if (line.rfind("quantity,", 0) == 0) table = true;
    else if (table && !line.empty() && line[0] != '#') {
      const size_t comma = line.find(',');
      q[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
    }
  }
  return q;
}

/// The value of a combination "a*x + y - b*z" at the given parameter values.
double combination_value(const std::string& text, const std::map<std::string, double>& values) {
  double sum = 0, sign = 1;
  std::istringstream in(text);
  for (std::string token; in >> token;) {
    if (token == "+") sign = 1;
    else if (token == "-") sign = -1;
    else {
      if (token[0] == '-') sign = -1, token = token.substr(1);
      const size_t star = token.find('*');
      const double c = star == std::string::npos ? 1 : std::stod(token.substr(0, star));
      sum += sign * c * values.at(star == std::string::npos ? token : token.substr(star + 1));
      sign = 1;
    }
  }
  return sum;
}

std::string number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

/// CaPaMan's joint motion and the reference's crank torques, one CSV row per state.
fs::path capaman_data(int count) {
  namespace ref = reference::capaman;
  const fs::path file = scratch() / "capaman_motion.csv";
  std::ofstream out(file);
  out << "time,alpha1,alpha2,alpha3,alpha1_d,alpha2_d,alpha3_d,alpha1_dd,alpha2_dd,alpha3_dd,Q1,Q2,Q3\n";
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(60 * M_PI / 180, 120 * M_PI / 180), rate(-3, 3), acc(-30, 30);
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d a(angle(rng), angle(rng), angle(rng)), a_d(rate(rng), rate(rng), rate(rng)),
        a_dd(acc(rng), acc(rng), acc(rng));
    ref::Torques t;
    if (!ref::inverse_dynamics_joint(ref::Params{}, a, a_d, a_dd, t)) continue;
    out << i;
    for (const Eigen::Vector3d* v : std::initializer_list<const Eigen::Vector3d*>{&a, &a_d, &a_dd, &t.Q})
      for (int k = 0; k < 3; ++k) out << ',' << number((*v)[k]);
    out << '\n';
  }
  return file;
}

TEST(Identify, CapamanMassesComeBackFromTheReferencesTorques) {
  const reference::capaman::Params p;
  const Result r = identify("models/capaman.yaml --data " + capaman_data(200).string() + " --fit m,m_b,m_c");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("linear in the fitted parameters: yes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rank: 3 of 3\n"), std::string::npos) << r.out;
  const std::map<std::string, double> q = quantities(r.out);
  ASSERT_EQ(q.size(), 3u) << r.out;
  EXPECT_NEAR(q.at("m"), p.m, 1e-9 * p.m);
  EXPECT_NEAR(q.at("m_b"), p.m_b, 1e-9 * p.m_b);
  EXPECT_NEAR(q.at("m_c"), p.m_c, 1e-9 * p.m_c);
}

TEST(Identify, CapamansCrankAndFollowerAreOneBaseParameter) {
  const reference::capaman::Params p;
  const Result r = identify("models/capaman.yaml --data " + capaman_data(100).string() + " --fit m,m_b,m_d,m_c");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("rank: 3 of 4: the data fix only these combinations"), std::string::npos) << r.out;
  const std::map<std::string, double> q = quantities(r.out);
  ASSERT_EQ(q.size(), 3u) << r.out;
  const std::map<std::string, double> truth = {{"m", p.m}, {"m_b", p.m_b}, {"m_d", p.m_d}, {"m_c", p.m_c}};
  bool crank_and_follower = false;
  for (const auto& [text, value] : q) {
    EXPECT_NEAR(value, combination_value(text, truth), 1e-9 * std::fabs(value)) << text;
    crank_and_follower = crank_and_follower || text == "m_b + m_d" || text == "m_d + m_b";
  }
  EXPECT_TRUE(crank_and_follower) << r.out;
}

TEST(Identify, TheLumpedDeltaFixesTwoCombinationsOfItsThreeMasses) {
  namespace ref = reference::prismatic_delta;
  const ref::Params p;
  const fs::path file = scratch() / "delta_motion.csv";
  {
    std::ofstream out(file);
    out << "q1,q2,q3,q1_d,q2_d,q3_d,q1_dd,q2_dd,q3_dd,Q1,Q2,Q3\n";
    std::mt19937 rng(8);
    std::uniform_real_distribution<double> unit(-1, 1), height(0.03, 0.13);
    for (int rows = 0; rows < 100;) {
      const Eigen::Vector3d x(0.06 * unit(rng), 0.06 * unit(rng), height(rng));
      ref::State s;
      if (!ref::state_from_task(p, x, {unit(rng), unit(rng), unit(rng)}, {10 * unit(rng), 10 * unit(rng), 10 * unit(rng)}, s))
        continue;
      const ref::Forces f = ref::inverse_dynamics_virtual_power(p, s, ref::RodModel::lumped);
      bool first = true;
      for (const Eigen::Vector3d* v : std::initializer_list<const Eigen::Vector3d*>{&s.q, &s.qd, &s.qdd, &f.Q})
        for (int k = 0; k < 3; ++k) out << (first ? "" : ",") << number((*v)[k]), first = false;
      out << '\n';
      ++rows;
    }
  }
  const Result r = identify("models/prismatic_delta.yaml --data " + file.string() + " --fit m_cart,m_link,m_plat");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("rank: 2 of 3"), std::string::npos) << r.out;
  const std::map<std::string, double> q = quantities(r.out);
  ASSERT_EQ(q.size(), 2u) << r.out;
  const std::map<std::string, double> truth = {{"m_cart", p.m_cart}, {"m_link", p.m_link}, {"m_plat", p.m_plat}};
  for (const auto& [text, value] : q) EXPECT_NEAR(value, combination_value(text, truth), 1e-9 * std::fabs(value)) << text;
}

TEST(Identify, SaysSoWhenTheForcesAreNotLinear) {
  // the slider (tests/models/slider.yaml) with a rod length to fit: Q = −m ẍ q/x is not linear in l
  std::ifstream in(std::string(MECHGEN_SOURCE_DIR) + "/tests/models/slider.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const fs::path model = scratch() / "slider.yaml";
  std::ofstream(model) << text.str() << "sensitivities:\n  inverse_dynamics_joint: [m, l]\n";
  const fs::path data = scratch() / "slider.csv";
  std::ofstream(data) << "q,q_d,q_dd,Q1\n0.3,0.1,0.2,-0.5\n0.2,-0.3,0.1,0.4\n0.25,0.2,-0.4,0.1\n";
  const Result r = identify(model.string() + " --data " + data.string() + " --fit m,l");
  EXPECT_EQ(r.exit_code, 1) << r.err << r.out;
  EXPECT_NE(r.out.find("linear in the fitted parameters: NO"), std::string::npos) << r.out;
  const Result usage = identify(model.string() + " --data " + data.string() + " --fit g");
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_NE(usage.err.find("--fit g: the model's sensitivities of inverse_dynamics_joint list only m l"), std::string::npos)
      << usage.err;
}

}  // namespace
