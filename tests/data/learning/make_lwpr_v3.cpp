// Writes LWPR format-version-3 fixtures (binary and JSON) with the code of commit f313893 (before
// recycle_fields; max_fields 5, nearest_offset), and the predictions that code makes after learning 20
// more samples of the stream.
#include "fixture_stream.hpp"
#include "mcnn/learning/lwpr.hpp"

#include <cstdio>
#include <string>

using namespace mcnn::learning;
using namespace mcnn::fixtures;

int main(int, char** argv) {
  LwprParameters p = LwprParameters::defaults(2, 2);
  p.init_D = Eigen::MatrixXd::Identity(2, 2) * 4.0;
  p.update_D = true;
  p.w_gen = 0.3;
  p.max_fields = 5;
  p.nearest_offset = true;
  Lwpr m(p);
  for (int t = 0; t < 60; ++t) (void)m.update(stream_x(t), stream_y(stream_x(t)));
  std::printf("fields %d %d\n", m.num_receptive_fields(0), m.num_receptive_fields(1));
  m.save_binary(std::string(argv[1]) + "/lwpr_v3_after_60.bin");
  m.save_json(std::string(argv[1]) + "/lwpr_v3_after_60.json");
  for (const double y : continue_and_predict(m, 60)) std::printf("%a\n", y);
}
