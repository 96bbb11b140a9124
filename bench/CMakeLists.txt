# Accuracy + speed of the LWPR benchmark problems (median of seeds): `mcnn_bench_lwpr`.
add_executable(mcnn_bench_lwpr lwpr_benchmarks_main.cpp)
target_link_libraries(mcnn_bench_lwpr PRIVATE mcnn::mcnn fmt::fmt mcnn_warnings)
# Per-call latency with Google Benchmark: `mcnn_bench_lwpr_micro`.
add_executable(mcnn_bench_lwpr_micro lwpr_micro.cpp)
target_link_libraries(mcnn_bench_lwpr_micro PRIVATE mcnn::mcnn benchmark::benchmark mcnn_warnings)
# Latency of one tick of the tandem cerebellar network: `mcnn_bench_cerebellum`.
add_executable(mcnn_bench_cerebellum cerebellum_tick_main.cpp)
target_link_libraries(mcnn_bench_cerebellum PRIVATE mcnn::mcnn fmt::fmt mcnn_warnings)
# Real-time factor of the closed loop (2-link arm, architectures I–IV): `mcnn_bench_closed_loop`.
add_executable(mcnn_bench_closed_loop closed_loop_main.cpp)
target_link_libraries(mcnn_bench_closed_loop PRIVATE mcnn::mcnn fmt::fmt mcnn_warnings)
# The MuJoCo iCub task: real-time factor and the controller / physics split per tick: `mcnn_bench_icub`.
add_executable(mcnn_bench_icub icub_closed_loop_main.cpp)
target_link_libraries(mcnn_bench_icub PRIVATE mcnn::mcnn fmt::fmt mcnn_warnings)
target_compile_definitions(mcnn_bench_icub PRIVATE MCNN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
