// Uses an installed mcnn: learns y = 2x on [0, 1] and checks one prediction.
#include <mcnn/learning/lwpr.hpp>

#include <cstdio>

int main() {
  mcnn::learning::LwprParameters p = mcnn::learning::LwprParameters::defaults(1, 1);
  p.set_init_D_spherical(1.0);
  mcnn::learning::Lwpr model(p);
  Eigen::VectorXd x(1), y(1);
  for (int i = 0; i < 500; ++i) {
    x << (i % 100) / 100.0;
    y << 2.0 * x[0];
    if (!mcnn::learning::succeeded(model.update(x, y))) return 1;
  }
  x << 0.5;
  if (!mcnn::learning::succeeded(model.predict(x, y))) return 1;
  std::printf("installed mcnn: prediction at 0.5 = %.4f (expected 1.0)\n", y[0]);
  return (y[0] > 0.95 && y[0] < 1.05) ? 0 : 1;
}
