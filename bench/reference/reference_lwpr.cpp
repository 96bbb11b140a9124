// The reference LWPR library (Klanke & Vijayakumar, github.com/ipab-slmc/lwpr; not part of mcnn and not
// built by it) on a numeric data file, with the reference settings of bench/granular_layers.py (init_D
// 0.05, init_alpha 0.3, update_D, no meta, diagonal metric, norm_in / norm_out = the training columns'
// standard deviations): online nMSE, test nMSE, receptive fields per output and µs per update, to set
// beside `mcnn learn` with the same settings (docs/benchmarks.md § Granular layers). Build and run:
//   git clone https://github.com/ipab-slmc/lwpr /tmp/lwpr && cmake -S /tmp/lwpr -B /tmp/lwpr/build \
//     -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_FLAGS=-O3 && make -C /tmp/lwpr/build lwpr_static
//   g++ -O3 -I/usr/include/eigen3 -I/tmp/lwpr/include -I/tmp/lwpr/build bench/reference/reference_lwpr.cpp \
//     /tmp/lwpr/build/liblwpr.a -o /tmp/reference_lwpr
//   /tmp/reference_lwpr TRAIN TEST N_IN N_OUT     (the first N_IN columns are inputs, the next N_OUT outputs)
#include <lwpr.hh>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
using V = std::vector<double>;
std::vector<V> load(const char* p) {
  std::ifstream f(p);
  std::string line;
  std::vector<V> rows;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    V r;
    double x;
    while (s >> x) r.push_back(x);
    rows.push_back(r);
  }
  return rows;
}
int main(int argc, char** argv) {
  const int nin = atoi(argv[3]), nout = atoi(argv[4]);
  auto tr = load(argv[1]), te = load(argv[2]);
  LWPR_Object m(nin, nout);
  V mu(nin + nout, 0), sd(nin + nout, 0);
  for (auto& r : tr)
    for (int j = 0; j < nin + nout; ++j) mu[j] += r[j] / tr.size();
  for (auto& r : tr)
    for (int j = 0; j < nin + nout; ++j) sd[j] += (r[j] - mu[j]) * (r[j] - mu[j]) / tr.size();
  V ni(nin), no(nout);
  for (int j = 0; j < nin; ++j) ni[j] = sqrt(sd[j]);
  for (int j = 0; j < nout; ++j) no[j] = sqrt(sd[nin + j]);
  m.normIn(ni);
  m.normOut(no);
  m.setInitD(0.05);
  m.setInitAlpha(0.3);
  m.updateD(true);
  m.useMeta(false);
  m.diagOnly(true);
  V sse(nout, 0);
  double us = 0;
  for (auto& r : tr) {
    V x(r.begin(), r.begin() + nin), y(r.begin() + nin, r.begin() + nin + nout);
    V yp = m.predict(x);
    for (int j = 0; j < nout; ++j) sse[j] += (yp[j] - y[j]) * (yp[j] - y[j]);
    auto t0 = std::chrono::steady_clock::now();
    m.update(x, y);
    us += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  }
  printf("online");
  for (int j = 0; j < nout; ++j) printf(" %.4f", sse[j] / tr.size() / sd[nin + j]);
  V tm(nout, 0), tv(nout, 0), ts(nout, 0);
  for (auto& r : te)
    for (int j = 0; j < nout; ++j) tm[j] += r[nin + j] / te.size();
  for (auto& r : te) {
    V x(r.begin(), r.begin() + nin);
    V yp = m.predict(x);
    for (int j = 0; j < nout; ++j) {
      ts[j] += (yp[j] - r[nin + j]) * (yp[j] - r[nin + j]);
      tv[j] += (r[nin + j] - tm[j]) * (r[nin + j] - tm[j]);
    }
  }
  printf("\ntest");
  double mean = 0;
  for (int j = 0; j < nout; ++j) {
    printf(" %.4f", ts[j] / tv[j]);
    mean += ts[j] / tv[j] / nout;
  }
  printf("\nmean test %.4f\nrfs", mean);
  int tot = 0;
  for (int j = 0; j < nout; ++j) {
    printf(" %d", m.numRFS(j));
    tot += m.numRFS(j);
  }
  printf(" (total %d)\nus/update %.1f\n", tot, us / tr.size());
}
