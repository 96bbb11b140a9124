// Writes rff_rls version-4 fixtures (the linear calibration predictor, the default then) with the code of commit 75b0fe5, and the predictions that code
// makes after learning 20 more samples of the stream.
#include "fixture_stream.hpp"
#include "mcnn/learning/rff_rls.hpp"

#include <cstdio>
#include <string>

using namespace mcnn::learning;
using namespace mcnn::fixtures;

int main(int, char** argv) {
  for (int stop : {6, 30}) {  // while calibrating (B = 10), after
    RffRlsParameters p = RffRlsParameters::defaults(2, 2);
    p.features = 8;
    p.calibration = 10;
    p.forgetting = 0.99;
    RffRls m(p);
    for (int t = 0; t < stop; ++t) (void)m.update(stream_x(t), stream_y(stream_x(t)));
    m.save(std::string(argv[1]) + "/rff_rls_v4_after_" + std::to_string(stop) + ".bin");
    for (const double y : continue_and_predict(m, stop)) std::printf("%d %a\n", stop, y);
  }
}
