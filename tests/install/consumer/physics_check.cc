// physics_check: a program outside the project that links the INSTALLED dualhex::physics
// alone (the plant models: Eigen, no controller, no MuJoCo) and checks two constants of the
// propulsion data set that models/dualhex.xml also holds: C_L = 5.221570012628015e-7 N s^2
// and kappa = 0.014275714276855098 m. Exit 0 when both hold, 1 otherwise.
//
// Tolerance: 1e-12 relative, rounding with a wide margin (each is a few operations on the data).
#include <cmath>
#include <cstdio>

#include "dualhex/physics/propulsion_data.h"

namespace {

int failures = 0;

void expect_rel(const char* what, double got, double want) {
  const bool ok = std::fabs(got - want) <= 1e-12 * std::fabs(want);
  std::printf("%s %-34s %.17g (known %.17g)\n", ok ? "ok  " : "FAIL", what, got, want);
  if (!ok) ++failures;
}

}  // namespace

int main() {
  const dualhex::physics::PropulsionDataSet& d = dualhex::physics::propulsion_data();
  expect_rel("thrust coefficient C_L (N s^2)", d.C_L(), 5.221570012628015e-7);
  expect_rel("drag-to-thrust ratio kappa (m)", d.kappa_m(), 0.014275714276855098);
  std::printf("physics_check: %s\n", failures ? "FAILED" : "all known answers hold");
  return failures ? 1 : 0;
}
