// Writes rff_rls version-3 fixtures with the code of commit a3e0d16, and the predictions that code
// makes after learning 20 more samples of the same stream.
#include "mcnn/learning/rff_rls.hpp"
#include <cmath>
#include <cstdio>
#include <fstream>
using namespace mcnn::learning;
static Eigen::VectorXd x_of(int t) {
  Eigen::VectorXd x(2);
  x << std::sin(0.37 * t), std::cos(0.23 * t + 1.0);
  return x;
}
static Eigen::VectorXd y_of(const Eigen::VectorXd& x) {
  Eigen::VectorXd y(2);
  y << std::sin(2 * x[0]) + 0.5 * x[1], 3 + std::cos(x[0] * x[1]);
  return y;
}
int main(int, char** argv) {
  for (int stop : {6, 30}) {  // while calibrating (B = 10), after
    RffRlsParameters p = RffRlsParameters::defaults(2, 2);
    p.features = 8;
    p.calibration = 10;
    p.forgetting = 0.99;
    RffRls m(p);
    int t = 0;
    for (; t < stop; ++t) m.update(x_of(t), y_of(x_of(t)));
    m.save(std::string(argv[1]) + "/rff_rls_v3_after_" + std::to_string(stop) + ".bin");
    for (int k = 0; k < 20; ++k, ++t) m.update(x_of(t), y_of(x_of(t)));
    Eigen::VectorXd y(2);
    for (int k = 0; k < 5; ++k) {
      m.predict(x_of(1000 + k), y);
      std::printf("%d %a %a\n", stop, y[0], y[1]);
    }
  }
}
