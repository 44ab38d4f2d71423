#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "common/error.h"
#include "control/point_mass.h"

namespace clampsim::control {
namespace {

// Table 2.1: m, k, f_max, x_e and d_u are shared; d_c = 2 sqrt(m k_e), d_o = 3 sqrt(m k_e);
// v0 = -1.12 m/s as printed (-f_max / d_u = -1.118 m/s rounded).
struct Case {
  double k_e;
  int damping;  // 0 under, 1 critical, 2 over
  double thesis;  // Table 2.2, N
};
const Case kCases[] = {{1e3, 0, 40.6}, {1e3, 1, 0}, {1e3, 2, 0},
                       {1e4, 0, 278.1}, {1e4, 1, 63.5}, {1e4, 2, 20.9}};

Plant1dParams Params(const Case& c) {
  Plant1dParams p;
  const double d_u = 2 * std::sqrt(p.m * p.k);
  p.k_e = c.k_e;
  p.d = c.damping == 0 ? d_u : (c.damping == 1 ? 2 : 3) * std::sqrt(p.m * c.k_e);
  return p;
}
double V0(const Plant1dParams&) { return -1.12; }

// Tests that the closed forms solve (2.24) with x(0) = x_e, xdot(0) = v0 (the derivation of
// App. B.1 checked against the ODE by finite differences) and name the right regime.
TEST(ClosedForm1d, SolvesTheContactOde) {
  for (const Case& c : kCases) {
    const Plant1dParams p = Params(c);
    const double v0 = V0(p);
    const ClosedForm1d cf(p, v0);
    EXPECT_EQ(static_cast<int>(cf.regime()), c.damping);
    EXPECT_NEAR(cf.x(0), p.x_e, 1e-15);
    EXPECT_NEAR(cf.v(0), v0, 1e-12);
    const double f0 = p.k_e * p.x_e - p.f_max;
    for (double t = 0.01; t < 1; t += 0.05) {
      const double h = 1e-5;
      const double a = (cf.v(t + h) - cf.v(t - h)) / (2 * h);
      EXPECT_NEAR((cf.x(t + h) - cf.x(t - h)) / (2 * h), cf.v(t), 1e-7);
      EXPECT_NEAR(p.m * a + p.d * cf.v(t) + p.k_e * cf.x(t), f0, 1e-4 * f0) << "t = " << t;
    }
  }
}

// Tests that the simulated transients (rk4, 0.1 ms) match the closed forms within 0.1% of
// f_max over the whole first contact phase, for all six cases of Table 2.2.
TEST(ClosedForm1d, MatchesSimulationWithinATenthPercentOfFmax) {
  for (const Case& c : kCases) {
    const Plant1dParams p = Params(c);
    Sim1dOptions o;
    o.x0 = p.x_e;
    o.v0 = V0(p);
    o.duration = 3;
    o.substeps = 10;
    const Sim1dResult sim = SimulatePointMass1d(p, o);
    const ClosedForm1d cf(p, o.v0);
    double worst = 0;
    for (const auto& row : sim.series.rows) {
      if (row[0] >= sim.t_contact_end) break;
      worst = std::max(worst, std::abs(row[3] - cf.f_ext(row[0])));
    }
    EXPECT_LT(worst, 1e-3 * p.f_max) << "k_e = " << c.k_e << ", case " << c.damping;
  }
}

// Tests that the closed-form and the simulated force overshoots reproduce Table 2.2 within
// 2% of each value (its zeros within 0.1% of f_max).
TEST(ClosedForm1d, ReproducesTable22) {
  for (const Case& c : kCases) {
    const Plant1dParams p = Params(c);
    const ClosedForm1d cf(p, V0(p));
    const double tolerance = c.thesis > 0 ? 0.02 * c.thesis : 1e-3 * p.f_max;
    EXPECT_NEAR(cf.ForceOvershoot(), c.thesis, tolerance) << "k_e = " << c.k_e;
    Sim1dOptions o;
    o.x0 = p.x_e;
    o.v0 = V0(p);
    o.duration = 3;
    o.substeps = 10;
    EXPECT_NEAR(SimulatePointMass1d(p, o).force_overshoot, cf.ForceOvershoot(), 1e-3 * p.f_max);
  }
}

// Tests that the 1-D plant keeps the steady-state force at f_max (2.19-2.22): the saturated
// spring holds the mass at x_ss = x_e - f_max / k_e.
TEST(PointMass1d, SettlesAtTheForceLimit) {
  Plant1dParams p = Params(kCases[4]);
  Sim1dOptions o;
  o.x0 = p.x_e;
  o.v0 = V0(p);
  o.duration = 5;
  const Sim1dResult sim = SimulatePointMass1d(p, o);
  EXPECT_NEAR(sim.series.rows.back()[3], p.f_max, 1e-9 * p.f_max);
}

// Tests that bad parameters are clear errors naming the parameter and value.
TEST(PointMass1d, RejectsBadInput) {
  Plant1dParams p;
  p.f_max = 0;
  try {
    SimulatePointMass1d(p, Sim1dOptions{});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("f_max must be > 0, got 0"), std::string::npos) << e.what();
  }
  p = Plant1dParams{};
  p.d = -1;
  EXPECT_THROW(ClosedForm1d(p, -1), Error);
  EXPECT_THROW(ParseIntegrator("rk45"), Error);
  Sim1dOptions o;
  o.dt = 0;
  EXPECT_THROW(SimulatePointMass1d(Plant1dParams{}, o), Error);
}

}  // namespace
}  // namespace clampsim::control
