# libFuzzer harnesses (MCNN_FUZZ=ON, clang only): every target of the build is compiled with
# -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt), the harnesses are linked with
# -fsanitize=fuzzer. Run them with scripts/fuzz; seed corpora in fuzz/corpus/<harness>/, inputs that
# once failed in fuzz/regressions/<harness>/ (each is run as a test by scripts/fuzz).
foreach(harness fuzz_experiment_yaml fuzz_circuit_yaml fuzz_tables fuzz_model_state)
  add_executable(${harness} ${harness}.cpp)
  target_link_libraries(${harness} PRIVATE mcnn::mcnn mcnn_warnings)
  target_compile_definitions(${harness} PRIVATE MCNN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${harness} PRIVATE -fsanitize=fuzzer)
endforeach()
