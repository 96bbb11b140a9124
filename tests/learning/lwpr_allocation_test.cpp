// Real-time contract: update and the predict calls allocate nothing while every output stays within
// its preallocated capacity. This program replaces the global operator new and (outside the sanitizer
// build) malloc to count allocations.
#include "cpp/rls_granular_layer.hpp"
#include "../test_temp.hpp"

#include "mcnn/cerebellum/circuit.hpp"
#include "mcnn/cerebellum/rff_rls_granular_layer.hpp"
#include "mcnn/control/presets.hpp"
#include "mcnn/experiments/experiment_config.hpp"
#include "mcnn/plants/mujoco_plant.hpp"
#include "mcnn/plants/two_link_arm.hpp"
#include "mcnn/learning/lwpr.hpp"
#include "mcnn/learning/lwpr_benchmarks.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <cerrno>
#include <cstdlib>
#include <new>
#include <random>
#include <tuple>

// GCC sees these replacements inlined next to their callers and warns that free() receives memory
// from operator new; here operator new *is* malloc, so the pairing is correct.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<long> g_bytes{0};
std::atomic<bool> g_counting{false};
void count(std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
    g_bytes.fetch_add(static_cast<long>(size), std::memory_order_relaxed);
  }
}
}  // namespace

// Eigen's dynamic matrices (and MuJoCo, and C code) allocate with malloc, not operator new, so
// outside the sanitizer build the C allocator's entry points are replaced too: each counts and hands
// the request to glibc's own allocator, whose free() releases it. (AddressSanitizer owns malloc, so
// its build counts operator new only.)
#if defined(__SANITIZE_ADDRESS__)
#define MCNN_COUNT_OPERATOR_NEW 1
#else
#define MCNN_COUNT_OPERATOR_NEW 0
extern "C" {
void* __libc_malloc(std::size_t size) noexcept;
void* __libc_calloc(std::size_t n, std::size_t size) noexcept;
void* __libc_realloc(void* p, std::size_t size) noexcept;
void* __libc_memalign(std::size_t alignment, std::size_t size) noexcept;
void* malloc(std::size_t size) noexcept {
  count(size);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count(n * size);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  count(size);
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  count(size);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count(size);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  count(size);
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}
#endif

void* operator new(std::size_t size) {
  if (MCNN_COUNT_OPERATOR_NEW) count(size);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
// The nothrow forms too (std::stable_sort's temporary buffer uses them): all of them on malloc, so that
// every delete below frees what its new allocated.
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (MCNN_COUNT_OPERATOR_NEW) count(size);
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& t) noexcept { return operator new(size, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace mcnn::learning {
namespace {

/// Runs `steps` update/predict rounds on a 2-D stream and returns the allocations counted.
long allocations_during(Lwpr& m, int steps, bool* grew) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(2), y(1), yp(1), sigma(1), w(1);
  Eigen::MatrixXd J(1, 2);
  *grew = false;
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < steps; ++i) {
    x << u(rng), u(rng);
    y << cross_function(x[0], x[1]);
    const LwprStatus s = m.update(x, y);
    *grew |= s == LwprStatus::capacity_grown;
    (void)m.predict(x, yp);
    (void)m.predict(x, yp, w, 0.001);
    (void)m.predict_with_confidence(x, yp, sigma);
    (void)m.predict_with_jacobian(x, yp, J);
  }
  g_counting = false;
  return g_allocations.load();
}

TEST(LwprMemory, PreallocatedBytesBoundWhatConstructionAllocates) {
  // The estimate experiments use to refuse huge configurations before allocating
  // (experiments/memory_estimate.hpp): at least what a new model allocates, and not far above it.
  for (const bool diag_only : {true, false}) {
    for (const auto& [n_in, n_out, capacity] :
         {std::tuple{2, 1, 8}, std::tuple{6, 3, 64}, std::tuple{12, 2, 128}, std::tuple{21, 7, 16}}) {
      LwprParameters p = LwprParameters::defaults(n_in, n_out);
      p.diag_only = diag_only;
      p.capacity = capacity;
      g_bytes = 0;
      g_counting = true;
      const Lwpr m(p);
      g_counting = false;
      const double allocated = static_cast<double>(g_bytes.load());
      const double estimate = Lwpr::preallocated_bytes(p);
      EXPECT_GE(estimate, allocated) << n_in << " × " << n_out << " × " << capacity << " diag " << diag_only;
      EXPECT_LE(estimate, 1.3 * allocated + 8192.0)
          << n_in << " × " << n_out << " × " << capacity << " diag " << diag_only;
    }
  }
}

TEST(LwprRealTime, UpdateAndPredictAllocateNothingWithinCapacity) {
  for (const bool diag_only : {true, false}) {
    LwprParameters p = cross_benchmark_parameters();
    p.diag_only = diag_only;
    p.meta = !diag_only;
    p.capacity = 256;  // more than the ~60 fields this stream needs
    Lwpr m(p);
    bool grew = false;
    EXPECT_EQ(allocations_during(m, 20000, &grew), 0) << "diag_only=" << diag_only;
    EXPECT_FALSE(grew);
    EXPECT_GT(m.num_receptive_fields(0), 20);
  }
}

TEST(LwprRealTime, ExceedingTheCapacityAllocatesAndIsReported) {
  LwprParameters p = cross_benchmark_parameters();
  p.capacity = 4;
  Lwpr m(p);
  bool grew = false;
  EXPECT_GT(allocations_during(m, 2000, &grew), 0);
  EXPECT_TRUE(grew);
  EXPECT_GE(m.capacity_growths(), 1);
}

TEST(CircuitRealTime, TickAllocatesNothingAfterWarmUp) {
  // A tandem-sized circuit with its LWPR granular layer: 3 joints, 2 channels, 6 mossy fibres.
  cerebellum::CircuitParameters p = cerebellum::CircuitParameters::make(3, 2, 6);
  p.lwpr.set_init_D_spherical(5.0);
  p.lwpr.capacity = 256;
  cerebellum::Circuit circuit(p);
  Eigen::VectorXd mf(6), teach(3), y(3);
  Eigen::MatrixXd e(3, 2);
  const auto inputs = [&](int t) {
    for (int i = 0; i < 6; ++i) mf[i] = std::sin(0.01 * t * (i + 1));
    for (int n = 0; n < 3; ++n) teach[n] = std::cos(0.02 * t + n);
    e.setConstant(0.1 * std::sin(0.05 * t));
  };
  for (int t = 0; t < 500; ++t) {  // warm-up: the LWPR creates its first fields
    inputs(t);
    ASSERT_TRUE(cerebellum::succeeded(circuit.tick(mf, teach, e, y)));
  }
  g_allocations = 0;
  g_counting = true;
  bool all_ok = true;
  for (int t = 500; t < 5500; ++t) {
    inputs(t);
    all_ok &= circuit.tick(mf, teach, e, y) == cerebellum::CircuitStatus::ok;
  }
  g_counting = false;
  EXPECT_TRUE(all_ok);
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(circuit.state().units.minCoeff(), 1);
}

TEST(CircuitRealTime, TickWithARegisteredUserGranularLayerAllocatesNothing) {
  example::RlsGranularLayer::register_once();
  cerebellum::CircuitParameters p = cerebellum::CircuitParameters::make(3, 2, 6);
  p.granular = "rls";
  p.granular_settings = R"({"forgetting": 0.995})";
  cerebellum::Circuit circuit(p);
  Eigen::VectorXd mf(6), teach(3), y(3);
  Eigen::MatrixXd e(3, 2);
  g_allocations = 0;
  g_counting = true;
  bool all_ok = true;
  for (int t = 0; t < 5000; ++t) {
    for (int i = 0; i < 6; ++i) mf[i] = std::sin(0.01 * t + i);
    teach = mf.head(3) - 0.5 * mf.tail(3);
    e.setConstant(0.1 * std::sin(0.05 * t));
    all_ok &= circuit.tick(mf, teach, e, y) == cerebellum::CircuitStatus::ok;
  }
  g_counting = false;
  EXPECT_TRUE(all_ok);
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(circuit.state().units[0], 7);
}

TEST(CircuitRealTime, TickWithTheRandomFeatureLayerAllocatesNothingThroughCalibrationAndReplay) {
  // Both solvers (the covariance one with the mean calibration predictor too), forgetting on; the
  // 5 000 ticks cover the calibration (500 samples), the median heuristic on its tick, the replay of
  // the stored samples and plain RLS updates.
  for (const char* solver : {R"("cholesky")", R"("covariance")", R"("covariance", "calibration_predictor": "mean")"}) {
    cerebellum::CircuitParameters p = cerebellum::CircuitParameters::make(3, 2, 6);
    p.granular = "rff_rls";
    p.granular_settings = fmt::format(R"({{"features": 60, "forgetting": 0.999, "solver": {}}})", solver);
    cerebellum::Circuit circuit(p);
    Eigen::VectorXd mf(6), teach(3), y(3);
    Eigen::MatrixXd e(3, 2);
    g_allocations = 0;
    g_counting = true;
    bool all_ok = true;
    for (int t = 0; t < 5000; ++t) {
      for (int i = 0; i < 6; ++i) mf[i] = std::sin(0.01 * t + i);
      teach = mf.head(3) - 0.5 * mf.tail(3).cwiseAbs2();
      e.setConstant(0.1 * std::sin(0.05 * t));
      all_ok &= circuit.tick(mf, teach, e, y) == cerebellum::CircuitStatus::ok;
    }
    g_counting = false;
    EXPECT_TRUE(all_ok) << solver;
    EXPECT_EQ(g_allocations.load(), 0) << solver;
    const auto* layer = dynamic_cast<const cerebellum::RffRlsGranularLayer*>(circuit.granular_layer());
    ASSERT_NE(layer, nullptr);
    EXPECT_EQ(layer->model().samples_learned(), 5000) << solver;  // 4 500 new + 500 replayed
  }
}

TEST(CircuitRealTime, TickWithThePerJointLayoutAllocatesNothingAfterWarmUp) {
  for (const char* granular : {"lwpr", "rff_rls"}) {
    cerebellum::CircuitParameters p = cerebellum::CircuitParameters::make(4, 2, 8);
    p.granular = granular;
    p.granular_layout = cerebellum::GranularLayout::per_joint;
    p.granular_neighbours = 1;
    p.lwpr.set_init_D_spherical(5.0);
    if (std::string(granular) == "rff_rls") p.granular_settings = R"({"features": 40, "calibration": 100})";
    cerebellum::Circuit circuit(p);
    Eigen::VectorXd mf(8), teach(4), y(4);
    Eigen::MatrixXd e = Eigen::MatrixXd::Constant(4, 2, 0.05);
    const auto tick = [&](int t) {
      for (int i = 0; i < 8; ++i) mf[i] = std::sin(0.01 * t + i);
      teach = mf.head(4).cwiseProduct(mf.tail(4));
      return circuit.tick(mf, teach, e, y);
    };
    for (int t = 0; t < 3000; ++t) ASSERT_TRUE(cerebellum::succeeded(tick(t)));  // LWPR grows its fields
    g_allocations = 0;
    g_counting = true;
    bool all_ok = true;
    for (int t = 3000; t < 6000; ++t) all_ok &= tick(t) == cerebellum::CircuitStatus::ok;
    g_counting = false;
    EXPECT_TRUE(all_ok) << granular;
    EXPECT_EQ(g_allocations.load(), 0) << granular;
  }
}

TEST(ControllerRealTime, UpdateAndPlantStepAllocateNothingAfterWarmUp) {
  plants::TwoLinkArm arm(control::arm2_spec_plant());
  control::CerebellarController c(control::arm2_spec_setting(control::Architecture::tandem),
                                  control::arm2_spec_reference());
  Eigen::VectorXd tau(2);
  int k = 0;
  for (; k < 1500; ++k) {  // 30 s: learning has started at 20 s, corrections at 28 s
    ASSERT_TRUE(control::succeeded(c.update(k * 0.02, arm.q(), arm.qdot(), tau)));
    arm.step(tau, 0.02);
  }
  g_allocations = 0;
  g_counting = true;
  bool all_ok = true;
  for (; k < 6500; ++k) {
    all_ok &= c.update(k * 0.02, arm.q(), arm.qdot(), tau) == control::ControllerStatus::ok;
    arm.step(tau, 0.02);
  }
  g_counting = false;
  EXPECT_TRUE(all_ok);
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(ControllerRealTime, TandemSchemeOnTheMujocoIcubTaskWithBallDropsAllocatesNothing) {
  // The shipped Appendix-C task: MuJoCo physics, held joints, the ball dropped again whenever it
  // falls. (MuJoCo allocates its own memory when the model is made and not in mj_step; what this
  // counts is our code around it: controller, plant wrapper, drops.)
  const experiments::ExperimentConfig x =
      experiments::load_experiment(MCNN_SOURCE_DIR "/examples/icub/appendix_c/archIV_caseA.yaml");
  auto plant = x.make_plant();
  plant->reset(3);
  control::CerebellarController c(x.controller, x.reference);
  Eigen::VectorXd tau(3);
  int k = 0;
  for (; k < 1500; ++k) {  // 30 s: the ball is on, learning from 20 s, corrections from 28 s
    ASSERT_TRUE(control::succeeded(c.update(k * x.dt, plant->q(), plant->qdot(), tau)));
    plant->step(tau, x.dt);
  }
  const int drops_before = dynamic_cast<const plants::MujocoPlant&>(*plant).drops();
  g_allocations = 0;
  g_counting = true;
  bool all_ok = true;
  for (; k < 3000; ++k) {
    all_ok &= c.update(k * x.dt, plant->q(), plant->qdot(), tau) == control::ControllerStatus::ok;
    plant->step(tau, x.dt);
  }
  g_counting = false;
  EXPECT_TRUE(all_ok);
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(dynamic_cast<const plants::MujocoPlant&>(*plant).drops(),
            drops_before);  // the drop path ran while counting
}

/// Runs a suite file's controller on its plant: warm-up ticks, then counts allocations over `ticks`
/// (the suite's automatic settings and the computed-torque baseline: both on the hot path), leaving out
/// the ticks whose status reports that a granular layer grew its storage (the one allocation allowed).
int suite_allocations(const std::string& file, const std::string& controller_yaml, int warm_up, int ticks) {
  const std::string path = (mcnn::test::temp_dir() / "mcnn_alloc_suite.yaml").string();
  {
    std::ofstream out(path);
    out << "extends: ['" << MCNN_SOURCE_DIR << "/examples/suite/" << file << "']\ncontroller: " << controller_yaml
        << "\n";
  }
  const experiments::ExperimentConfig x = experiments::load_experiment(path);
  auto plant = x.make_plant();
  plant->reset(1);
  control::CerebellarController c(x.controller, x.reference);
  plants::Plant* model = plant.get();
  c.set_inverse_model([model](const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                              const Eigen::Ref<const Eigen::VectorXd>& a,
                              Eigen::Ref<Eigen::VectorXd> t) { return model->inverse_dynamics(q, v, a, t); });
  Eigen::VectorXd tau(x.joints);
  int k = 0;
  for (; k < warm_up; ++k) {
    EXPECT_TRUE(control::succeeded(c.update(k * x.dt, plant->q(), plant->qdot(), tau)));
    plant->step(tau, x.dt);
  }
  g_allocations = 0;
  g_counting = true;
  bool all_ok = true;
  long unreported = 0;  // allocations in ticks that did not report a granular layer's growth
  for (; k < warm_up + ticks; ++k) {
    const long before = g_allocations.load();
    const control::ControllerStatus status = c.update(k * x.dt, plant->q(), plant->qdot(), tau);
    all_ok &= control::succeeded(status);
    const long in_update = g_allocations.load() - before;
    if (status != control::ControllerStatus::granular_capacity_grown) unreported += in_update;
    const long before_step = g_allocations.load();
    plant->step(tau, x.dt);
    unreported += g_allocations.load() - before_step;
  }
  g_counting = false;
  EXPECT_TRUE(all_ok);
  return static_cast<int>(unreported);
}

TEST(ControllerRealTime, AutomaticSettingsAllocateNothingAcrossTheEndOfThePidOnlyPhase) {
  // Learning starts at 20 s (tick 1000): the scales are fixed inside the counted window.
  EXPECT_EQ(suite_allocations("chain5_coulomb.yaml", "{architecture: IV, mode: auto}", 900, 1100), 0);
}

TEST(ControllerRealTime, ComputedTorqueAllocatesNothingOnAnalyticAndMujocoPlants) {
  EXPECT_EQ(suite_allocations("arm2_heavy_payload.yaml", "{architecture: I, computed_torque: {bandwidth: 2}}", 10, 500),
            0);
  EXPECT_EQ(suite_allocations("mujoco_arm7.yaml", "{architecture: I, computed_torque: {bandwidth: 2}}", 10, 200), 0);
}

// Every suite plant (a new file in examples/suite is covered without editing this test): IV in
// automatic mode from tick 50 to past 400 s, the time of the suite's mid-run events (payload, mass and
// reference changes), so the counted window holds the end of the PID-only phase, the start of the
// corrections, the events, the sensors' noise and delay and the random torque; then the baselines.
TEST(ControllerRealTime, EverySuitePlantRunsItsEventsAndBaselinesWithoutAllocating) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(MCNN_SOURCE_DIR) + "/examples/suite")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string file = entry.path().filename().string();
    ++files;
    EXPECT_EQ(suite_allocations(file, "{architecture: IV, mode: auto}", 50, 20100), 0) << file << ", IV";
    EXPECT_EQ(suite_allocations(file, "{architecture: I, ilc: {gain: 0.05, lead: 1}}", 50, 1000), 0) << file << ", ILC";
    EXPECT_EQ(suite_allocations(file, "{architecture: I, position_pid: {phase_budget: 0.5}}", 50, 1000), 0)
        << file << ", tuned PID";
  }
  EXPECT_GE(files, 8);
}

}  // namespace
}  // namespace mcnn::learning
