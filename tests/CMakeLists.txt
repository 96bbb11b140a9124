include(GoogleTest)

# Unit tests of the library (white-box tests may include the private headers under src/).
add_executable(mcnn_unit_tests
  learning/lwpr_local_model_test.cpp
  learning/lwpr_structure_test.cpp
  learning/lwpr_prediction_test.cpp
  learning/lwpr_accuracy_test.cpp
  learning/lwpr_numerics_test.cpp
  learning/lwpr_serialization_test.cpp
  learning/lwpr_config_yaml_test.cpp
  learning/ard_marginal_likelihood_test.cpp
  learning/rff_rls_test.cpp
  io/numeric_table_test.cpp
  io/column_selection_test.cpp
  io/atomic_file_test.cpp
  io/field_table_test.cpp
  io/yaml_reader_test.cpp
  io/per_joint_limit_test.cpp
  io/state_record_test.cpp
  cerebellum/plasticity_rules_test.cpp
  cerebellum/circuit_test.cpp
  cerebellum/circuit_config_yaml_test.cpp
  cerebellum/user_granular_layer_test.cpp
  cerebellum/per_joint_granular_layer_test.cpp
  control/pid_test.cpp
  control/planner_test.cpp
  control/cerebellar_controller_test.cpp
  control/inverse_position_test.cpp
  control/controller_lifecycle_test.cpp
  control/closed_loop_test.cpp
  control/auto_scaling_test.cpp
  control/dead_time_predictor_test.cpp
  control/pid_ring_guard_test.cpp
  control/position_pid_test.cpp
  plants/plants_test.cpp
  plants/sensing_and_disturbance_test.cpp
  plants/mujoco_plant_test.cpp
  plants/icub_model_test.cpp
  experiments/experiment_test.cpp
  experiments/inverse_dynamics_dataset_test.cpp
  extending/extending_test.cpp
)
target_include_directories(mcnn_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
target_link_libraries(mcnn_unit_tests PRIVATE mcnn::mcnn GTest::gtest_main yaml-cpp nlohmann_json::nlohmann_json mujoco::mujoco mcnn_warnings)
target_compile_definitions(mcnn_unit_tests PRIVATE MCNN_DATA_DIR="${PROJECT_SOURCE_DIR}/data" MCNN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           MCNN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(mcnn_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Allocation tests (LWPR update/predict, circuit tick): their own program, because it replaces the global operator new to count allocations.
add_executable(mcnn_allocation_tests learning/lwpr_allocation_test.cpp)
target_include_directories(mcnn_allocation_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/examples)
target_link_libraries(mcnn_allocation_tests PRIVATE mcnn::mcnn GTest::gtest_main mcnn_warnings)
target_compile_definitions(mcnn_allocation_tests PRIVATE MCNN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(mcnn_allocation_tests DISCOVERY_TIMEOUT 60)

# The command-line front end, run as a user would.
if(TARGET mcnn_cli)
  set(ICUB ${PROJECT_SOURCE_DIR}/data/icubdyn)
  add_test(NAME cli.learn_json_keys
           COMMAND mcnn_cli learn --train ${ICUB}/icubdyn_hyper.dat --test ${ICUB}/icubdyn_hyper.dat --inputs 1-12
                   --outputs 13-15 --config ${PROJECT_SOURCE_DIR}/examples/lwpr/icubdyn.yaml --json)
  set_tests_properties(cli.learn_json_keys PROPERTIES PASS_REGULAR_EXPRESSION
    "\"online_nmse\":\\[[^]]+\\].*\"predict_us\":[0-9.e-]+.*\"receptive_fields\":\\[[0-9]+,[0-9]+,[0-9]+\\].*\"test_nmse\":\\[[^]]+\\].*\"update_us\":")
  add_test(NAME cli.learn_saves_model
           COMMAND mcnn_cli learn --train ${ICUB}/icubdyn_hyper.dat --inputs 1,2,3-4 --outputs 13
                   --save ${CMAKE_CURRENT_BINARY_DIR}/cli_model.json)
  set_tests_properties(cli.learn_saves_model PROPERTIES PASS_REGULAR_EXPRESSION "model saved to")
  add_test(NAME cli.learn_rejects_bad_column COMMAND mcnn_cli learn --train ${ICUB}/icubdyn_hyper.dat --inputs 1-19 --outputs 13)
  set_tests_properties(cli.learn_rejects_bad_column PROPERTIES PASS_REGULAR_EXPRESSION "column 19 does not exist")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/ragged.txt "1 2 3\n4 5 6\n7 8\n")
  add_test(NAME cli.learn_rejects_ragged_file COMMAND mcnn_cli learn --train ${CMAKE_CURRENT_BINARY_DIR}/ragged.txt --inputs 1-2 --outputs 3)
  set_tests_properties(cli.learn_rejects_ragged_file PROPERTIES PASS_REGULAR_EXPRESSION "ragged.txt:3: row has 2 columns, expected 3")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_config.yaml "init_D: 2\nw_gen: 0.2\nwgen: 0.3\n")
  add_test(NAME cli.learn_rejects_unknown_config_key
           COMMAND mcnn_cli learn --train ${ICUB}/icubdyn_hyper.dat --inputs 1-2 --outputs 13 --config ${CMAKE_CURRENT_BINARY_DIR}/bad_config.yaml)
  set_tests_properties(cli.learn_rejects_unknown_config_key PROPERTIES PASS_REGULAR_EXPRESSION "bad_config.yaml:3: key 'wgen': unknown key")
  # The random-feature layer through `mcnn learn`, and the inverse-dynamics data set generator.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/rff.yaml "features: 100\ncalibration: 100\nnoise: 0.1\n")
  add_test(NAME cli.learn_rff_rls_json
           COMMAND mcnn_cli learn --model rff_rls --train ${ICUB}/icubdyn_hyper.dat --test ${ICUB}/icubdyn_hyper.dat
                   --inputs 1-12 --outputs 13-15 --config ${CMAKE_CURRENT_BINARY_DIR}/rff.yaml --json)
  set_tests_properties(cli.learn_rff_rls_json PROPERTIES PASS_REGULAR_EXPRESSION
    "\"features\":100,\"length_scale\":\\[[0-9.e+-]+,[0-9.e+-]+,[^]]+\\].*\"model\":\"rff_rls\".*\"test_nmse\":\\[0\\.[0-9]+,0\\.[0-9]+,0\\.[0-9]+\\]")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/rff_bad.yaml "features: 101\n")
  add_test(NAME cli.learn_rff_rls_rejects_odd_features
           COMMAND mcnn_cli learn --model rff_rls --train ${ICUB}/icubdyn_hyper.dat --inputs 1-12 --outputs 13
                   --config ${CMAKE_CURRENT_BINARY_DIR}/rff_bad.yaml)
  set_tests_properties(cli.learn_rff_rls_rejects_odd_features PROPERTIES PASS_REGULAR_EXPRESSION
    "rff_bad.yaml: rff_rls features must be even")
  add_test(NAME cli.learn_rff_rls_calibration_longer_than_the_file
           COMMAND mcnn_cli learn --model rff_rls --train ${ICUB}/icubdyn_hyper.dat --inputs 1-12 --outputs 13)
  set_tests_properties(cli.learn_rff_rls_calibration_longer_than_the_file PROPERTIES PASS_REGULAR_EXPRESSION
    "calibration: 500 samples asked, but .*icubdyn_hyper.dat' has 500 rows; the model learns from the rows after them")
  add_test(NAME cli.run_30_joints_per_joint_layout
           COMMAND mcnn_cli run ${PROJECT_SOURCE_DIR}/examples/granular/chain30_IV_per_joint.yaml
                   --out ${CMAKE_CURRENT_BINARY_DIR}/chain30 --csv none)
  set_tests_properties(cli.run_30_joints_per_joint_layout PROPERTIES PASS_REGULAR_EXPRESSION
    "chain30_IV_per_joint: 1 of 1 repetitions completed .*x real time per thread")
  add_test(NAME cli.run_30_joint_mujoco_humanoid
           COMMAND mcnn_cli run ${PROJECT_SOURCE_DIR}/examples/granular/humanoid30_IV_per_joint.yaml
                   --out ${CMAKE_CURRENT_BINARY_DIR}/humanoid30 --csv none --no-report)
  set_tests_properties(cli.run_30_joint_mujoco_humanoid PROPERTIES PASS_REGULAR_EXPRESSION
    "humanoid30_IV_per_joint: 1 of 1 repetitions completed .*x real time per thread")
  add_test(NAME cli.dataset_inverse_dynamics
           COMMAND mcnn_cli dataset inverse-dynamics --out ${CMAKE_CURRENT_BINARY_DIR}/id_small --train-rows 300
                   --test-rows 40 --seed 3)
  set_tests_properties(cli.dataset_inverse_dynamics PROPERTIES PASS_REGULAR_EXPRESSION
    "train.dat \\(300 rows\\) and .*test.dat \\(40 rows\\): 21 inputs .* and 7 torques")
  add_test(NAME cli.dataset_rejects_a_frequency_above_nyquist
           COMMAND mcnn_cli dataset inverse-dynamics --out ${CMAKE_CURRENT_BINARY_DIR}/id_bad --max-frequency 70)
  set_tests_properties(cli.dataset_rejects_a_frequency_above_nyquist PROPERTIES PASS_REGULAR_EXPRESSION
    "frequencies must satisfy 0 < min <= max < Nyquist 50 Hz")
  set(CEREB ${CMAKE_CURRENT_SOURCE_DIR}/data/cerebellum)
  add_test(NAME cli.replay COMMAND mcnn_cli replay --config ${CEREB}/circuit_2x2_external.yaml --input ${CEREB}/stream_2x2.csv
                                   --output ${CMAKE_CURRENT_BINARY_DIR}/replay_out.csv)
  set_tests_properties(cli.replay PROPERTIES PASS_REGULAR_EXPRESSION "replayed 50 ticks")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/stream_missing.csv "mf1,mf2,teach1,teach2,e1_1,e1_2,e2_1,e2_2,pf1\n0,0,0,0,0,0,0,0,0\n")
  add_test(NAME cli.replay_missing_column COMMAND mcnn_cli replay --config ${CEREB}/circuit_2x2_external.yaml
           --input ${CMAKE_CURRENT_BINARY_DIR}/stream_missing.csv --output ${CMAKE_CURRENT_BINARY_DIR}/x.csv)
  set_tests_properties(cli.replay_missing_column PROPERTIES PASS_REGULAR_EXPRESSION "stream_missing.csv: missing column 'pf2'")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/stream_bad.csv "mf1,mf2,teach1,teach2,e1_1,e1_2,e2_1,e2_2,pf1,pf2\n0,0,0,0,0,0,0,0,0,0\n0,0,0,x,0,0,0,0,0,0\n")
  add_test(NAME cli.replay_bad_value COMMAND mcnn_cli replay --config ${CEREB}/circuit_2x2_external.yaml
           --input ${CMAKE_CURRENT_BINARY_DIR}/stream_bad.csv --output ${CMAKE_CURRENT_BINARY_DIR}/x.csv)
  set_tests_properties(cli.replay_bad_value PROPERTIES PASS_REGULAR_EXPRESSION "stream_bad.csv:3: column 4 \\('teach2'\\): 'x' is not a number")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/stream_nan.csv "mf1,mf2,teach1,teach2,e1_1,e1_2,e2_1,e2_2,pf1,pf2\n0,0,0,0,0,nan,0,0,0,0\n")
  add_test(NAME cli.replay_nan COMMAND mcnn_cli replay --config ${CEREB}/circuit_2x2_external.yaml
           --input ${CMAKE_CURRENT_BINARY_DIR}/stream_nan.csv --output ${CMAKE_CURRENT_BINARY_DIR}/x.csv)
  set_tests_properties(cli.replay_nan PROPERTIES PASS_REGULAR_EXPRESSION "stream_nan.csv:2: column 6 \\('e1_2'\\): 'nan' is not a finite number")
  file(READ ${PROJECT_SOURCE_DIR}/examples/arm2_IV.yaml ARM2)
  string(REPLACE "duration: 100" "duration: 8" ARM2 "${ARM2}")
  string(REPLACE "repetitions: 10" "repetitions: 2" ARM2 "${ARM2}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/arm2_short.yaml "${ARM2}")
  add_test(NAME cli.run COMMAND mcnn_cli run ${CMAKE_CURRENT_BINARY_DIR}/arm2_short.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/run_out --jobs 2)
  set_tests_properties(cli.run PROPERTIES PASS_REGULAR_EXPRESSION "2 of 2 repetitions completed.*report: .*report.html")
  # The weak PID alone on the gripper arm bangs between its effort limits every tick (docs/benchmarks.md
  # § Plant suite): `mcnn run` says which joints' applied torque chatters, and by how much.
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/gripper_pid_short.yaml
       "extends: ${PROJECT_SOURCE_DIR}/examples/suite/mujoco_arm4_gripper.yaml\nduration: 8\ncontroller: {architecture: I}\n")
  add_test(NAME cli.run_notes_a_chattering_torque COMMAND mcnn_cli run ${CMAKE_CURRENT_BINARY_DIR}/gripper_pid_short.yaml
           --reps 1 --csv none --no-report --out ${CMAKE_CURRENT_BINARY_DIR}/gripper_pid_out)
  set_tests_properties(cli.run_notes_a_chattering_torque PROPERTIES PASS_REGULAR_EXPRESSION
    "note: the torque the motors apply changes per tick, in the final period, by more than 5 % of the effort limit on joint\\(s\\) 1 \\([0-9]+ %\\), 2 \\([0-9]+ %\\)")
  add_test(NAME cli.compare COMMAND mcnn_cli compare ${CMAKE_CURRENT_BINARY_DIR}/run_out ${CMAKE_CURRENT_BINARY_DIR}/run_out
                                    --out ${CMAKE_CURRENT_BINARY_DIR}/compare_out)
  set_tests_properties(cli.compare PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*compare.html" DEPENDS cli.run)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_experiment.yaml "plant: {type: robot}\nreference: {type: sinusoid}\ncontroller: {}\n")
  # The whole Appendix-C pipeline, one repetition each: shipped files, MuJoCo iCub task, report.
  add_test(NAME cli.reproduce_appendix_c COMMAND mcnn_cli reproduce appendix-c --reps 1 --out ${CMAKE_CURRENT_BINARY_DIR}/reproduce_out)
  set_tests_properties(cli.reproduce_appendix_c PROPERTIES TIMEOUT 900
    PASS_REGULAR_EXPRESSION "archIV_caseB: 1 repetitions.*8 experiments in .*report: .*reproduce_out/report/report.md")
  # The plant suite, small: every shipped plant file loads (auto and thesis), two of them run I–IV
  # and the baselines (CT, ILC, tuned PID) for 30 s and the report lists them, with IV's internal
  # signals from its run_0.csv.
  add_test(NAME cli.reproduce_suite_small COMMAND mcnn_cli reproduce suite --plants pendulum_delay,mujoco_arm4_gripper
           --duration 30 --reps 1 --csv 1 --out ${CMAKE_CURRENT_BINARY_DIR}/suite_out)
  set_tests_properties(cli.reproduce_suite_small PROPERTIES TIMEOUT 300 FIXTURES_SETUP suite_small
                       PASS_REGULAR_EXPRESSION "14 experiments in .*report: .*suite_out/report/report.md")
  add_test(NAME cli.reproduce_suite_report_shows_iv_signals
           COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/suite_out/report/report.md)
  set_tests_properties(cli.reproduce_suite_report_shows_iv_signals PROPERTIES FIXTURES_REQUIRED suite_small
    PASS_REGULAR_EXPRESSION "more than 5% of the effort limit per tick.*mujoco_arm4_gripper_IV_signals.png.*torque-correction chatter.*% of T\\).*applied torque's change per tick \\(all repetitions.*% of the limit\\).*pendulum_delay IV signals\\]\\(pendulum_delay_IV_signals.png")
  add_test(NAME cli.reproduce_suite_thesis_mode COMMAND mcnn_cli reproduce suite --mode thesis --plants chain5_coulomb
           --duration 30 --reps 1 --csv none --no-report --out ${CMAKE_CURRENT_BINARY_DIR}/suite_thesis_out)
  set_tests_properties(cli.reproduce_suite_thesis_mode PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "7 experiments in")
  add_test(NAME cli.reproduce_suite_rejects_unknown_plant COMMAND mcnn_cli reproduce suite --plants moon_lander
           --out ${CMAKE_CURRENT_BINARY_DIR}/x)
  set_tests_properties(cli.reproduce_suite_rejects_unknown_plant PROPERTIES
                       PASS_REGULAR_EXPRESSION "no suite plant 'moon_lander' \\(known: arm2, arm2_heavy_payload")
  add_test(NAME cli.reproduce_rejects_unknown_appendix COMMAND mcnn_cli reproduce appendix-d --out ${CMAKE_CURRENT_BINARY_DIR}/x)
  set_tests_properties(cli.reproduce_rejects_unknown_appendix PROPERTIES PASS_REGULAR_EXPRESSION "expected appendix-b, appendix-c or suite \\(got 'appendix-d'\\)")
  # Messages (issue: reliability): an unknown command is named; a range is not 309 digits long.
  add_test(NAME cli.learn_refuses_outputs_among_the_inputs COMMAND mcnn_cli learn
           --train ${PROJECT_SOURCE_DIR}/data/icubdyn/icubdyn_test.dat --test ${PROJECT_SOURCE_DIR}/data/icubdyn/icubdyn_test.dat
           --inputs 1-12 --outputs 12-14)
  set_tests_properties(cli.learn_refuses_outputs_among_the_inputs PROPERTIES
    PASS_REGULAR_EXPRESSION "--outputs '12-14': column 12 is also an input \\(--inputs '1-12'\\)")
  add_test(NAME cli.unknown_command_is_named COMMAND mcnn_cli bogus)
  set_tests_properties(cli.unknown_command_is_named PROPERTIES
    PASS_REGULAR_EXPRESSION "mcnn: unknown command 'bogus' \\(known: learn, dataset, demo-cross, replay, run, compare, reproduce")
  add_test(NAME cli.bad_count_says_what_is_expected COMMAND mcnn_cli run ${PROJECT_SOURCE_DIR}/examples/arm2_IV.yaml
                                                    --out ${CMAKE_CURRENT_BINARY_DIR}/x --reps 0)
  set_tests_properties(cli.bad_count_says_what_is_expected PROPERTIES
    PASS_REGULAR_EXPRESSION "^--reps: must be a number >= 1 \\(got 0\\)\nRun with --help for more information.\n$")
  add_test(NAME cli.reproduce_rejects_unknown_preset COMMAND mcnn_cli reproduce appendix-b --preset narrow --out ${CMAKE_CURRENT_BINARY_DIR}/x)
  set_tests_properties(cli.reproduce_rejects_unknown_preset PROPERTIES PASS_REGULAR_EXPRESSION "no preset 'narrow'")
  # Headless rendering, frames at 5, 5.25, 5.5, 5.75 and 6 s. Not in the sanitizer build (Mesa's software renderer is third-party code whose
  # allocations LeakSanitizer reports).
  if(MCNN_HAS_RENDER AND NOT MCNN_SANITIZE)
    add_test(NAME cli.render COMMAND mcnn_cli render ${PROJECT_SOURCE_DIR}/examples/icub/appendix_c/archIV_caseA.yaml
                                     --out ${CMAKE_CURRENT_BINARY_DIR}/render_out --from 5 --until 6 --fps 4 --width 160 --height 120)
    set_tests_properties(cli.render PROPERTIES PASS_REGULAR_EXPRESSION "5 frames of archIV_caseA \\(160 x 120.*animation: .*render_out/scene.gif")
    # A model without cameras is framed as MuJoCo's viewer frames it; an unknown camera names the model's.
    add_test(NAME cli.render_frames_a_model_without_cameras
             COMMAND mcnn_cli render ${PROJECT_SOURCE_DIR}/examples/mujoco_scara_lift.yaml
                     --out ${CMAKE_CURRENT_BINARY_DIR}/render_scara --until 0.2 --fps 5 --width 160 --height 120)
    set_tests_properties(cli.render_frames_a_model_without_cameras PROPERTIES
      PASS_REGULAR_EXPRESSION "2 frames of mujoco_scara_lift \\(160 x 120")
    add_test(NAME cli.render_unknown_camera_names_the_models
             COMMAND mcnn_cli render ${PROJECT_SOURCE_DIR}/examples/icub/appendix_c/archIV_caseA.yaml
                     --out ${CMAKE_CURRENT_BINARY_DIR}/render_x --until 0.1 --camera top)
    set_tests_properties(cli.render_unknown_camera_names_the_models PROPERTIES
      PASS_REGULAR_EXPRESSION "no camera named 'top' \\(its cameras: 'tray_view'\\)")
  endif()
  # Figures recorded before the architecture change (tests/golden/recorded.json) must stay bit for bit:
  # demo-cross, learn on icubdyn, replay, reproduce appendix-c --reps 2. Release build only (the record is
  # the optimised build's floating point).
  if(NOT MCNN_SANITIZE AND CMAKE_BUILD_TYPE STREQUAL "Release")
    find_package(Python3 COMPONENTS Interpreter)
    if(Python3_Interpreter_FOUND)
      add_test(NAME invariance.recorded_figures
               COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/golden/check_invariance.py $<TARGET_FILE:mcnn_cli>
                       ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/invariance_out)
      set_tests_properties(invariance.recorded_figures PROPERTIES TIMEOUT 900 PASS_REGULAR_EXPRESSION "invariance check: 1 passed")
    endif()
  endif()
  # Checkpoints: pause at 50 s writing one state file per repetition, then resume from them.
  add_test(NAME cli.run_until_save_state
           COMMAND mcnn_cli run ${PROJECT_SOURCE_DIR}/examples/arm2_IV.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/ck_paused
                   --reps 2 --until 50 --save-state ${CMAKE_CURRENT_BINARY_DIR}/ck/arm.state --no-report)
  set_tests_properties(cli.run_until_save_state PROPERTIES PASS_REGULAR_EXPRESSION "paused at t = 50 s: state of repetition i in .*ck/arm.<i>.state")
  add_test(NAME cli.run_resume
           COMMAND mcnn_cli run ${PROJECT_SOURCE_DIR}/examples/arm2_IV.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/ck_resumed
                   --reps 2 --resume ${CMAKE_CURRENT_BINARY_DIR}/ck/arm.state --no-report)
  set_tests_properties(cli.run_resume PROPERTIES DEPENDS cli.run_until_save_state PASS_REGULAR_EXPRESSION "2 of 2 repetitions completed")
  add_test(NAME cli.run_rejects_bad_plant COMMAND mcnn_cli run ${CMAKE_CURRENT_BINARY_DIR}/bad_experiment.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/x)
  set_tests_properties(cli.run_rejects_bad_plant PROPERTIES PASS_REGULAR_EXPRESSION "bad_experiment.yaml:1: key 'plant.type': expected one of: joint_chain, mujoco, pendulum, two_link_arm \\(got robot\\)")
  add_test(NAME cli.demo_cross COMMAND mcnn_cli demo-cross --out ${CMAKE_CURRENT_BINARY_DIR}/cross_demo)
  set_tests_properties(cli.demo_cross PROPERTIES PASS_REGULAR_EXPRESSION "test MSE 0\\.00[0-3][0-9]+")
endif()

# The example programs, run as a user would: the iCub example's tandem scheme must bring the
# last-trial MAE of prosup and yaw below 0.05 rad (the PID alone leaves 0.75 and 0.39).
if(TARGET mcnn_example_icub)
  add_test(NAME example.icub_own_loop COMMAND mcnn_example_icub)
  set_tests_properties(example.icub_own_loop PROPERTIES
    PASS_REGULAR_EXPRESSION "archIV_caseA: last-trial MAE \\[rad\\] prosup 0\\.0[0-4][0-9]*, yaw 0\\.0[0-4][0-9]*, pitch [0-9.]+; ball dropped")
endif()

# The Python package (python/): pytest on the build tree's package, one ctest entry per file.
if(MCNN_PYTHON_BUILT)
  set(MCNN_PYTEST_ENV "PYTHONPATH=${MCNN_PYTHON_DIR}" "MCNN_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET mcnn_cli)
    list(APPEND MCNN_PYTEST_ENV "MCNN_CLI=$<TARGET_FILE:mcnn_cli>")
  endif()
  if(MCNN_SANITIZE)
    # An instrumented extension in a plain interpreter: the sanitizer runtime is preloaded, and leak
    # detection is off (the interpreter itself keeps memory until exit). The tests that need the stubs
    # or run the examples skip themselves (MCNN_SANITIZED).
    # libstdc++ is preloaded too, so that ASan's interceptor of __cxa_throw finds the real one.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE MCNN_LIBASAN
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE MCNN_LIBSTDCXX
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND MCNN_PYTEST_ENV "LD_PRELOAD=${MCNN_LIBASAN} ${MCNN_LIBSTDCXX}" "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1"
         "MCNN_SANITIZED=1")
  endif()
  file(GLOB MCNN_PYTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(file ${MCNN_PYTEST_FILES})
    get_filename_component(stem ${file} NAME_WE)
    string(REPLACE "test_" "" stem ${stem})
    add_test(NAME python.${stem} COMMAND ${MCNN_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file})
    set_tests_properties(python.${stem} PROPERTIES ENVIRONMENT "${MCNN_PYTEST_ENV}")
  endforeach()
endif()

# Report scripts start without a shell: any character in --out is passed as it is (issue: reliability).
if(MCNN_BUILD_APPS)
  set(MCNN_QUOTED_OUT "${CMAKE_CURRENT_BINARY_DIR}/Bob's results")
  add_test(NAME cli.run_out_with_a_quote COMMAND mcnn_cli run ${CMAKE_CURRENT_BINARY_DIR}/arm2_short.yaml
                                         --reps 1 --out "${MCNN_QUOTED_OUT}")
  set_tests_properties(cli.run_out_with_a_quote PROPERTIES PASS_REGULAR_EXPRESSION "report: .*Bob's results/report.html")
  set(MCNN_INJECTED_OUT "${CMAKE_CURRENT_BINARY_DIR}/inj'; touch ${CMAKE_CURRENT_BINARY_DIR}/PWNED; echo '")
  add_test(NAME cli.run_out_is_not_a_shell_command
           COMMAND sh -c "rm -f \"$1/PWNED\" && \"$2\" run \"$1/arm2_short.yaml\" --reps 1 --out \"$3\" && test ! -e \"$1/PWNED\""
                   sh ${CMAKE_CURRENT_BINARY_DIR} $<TARGET_FILE:mcnn_cli> "${MCNN_INJECTED_OUT}")
endif()
if(MCNN_BUILD_APPS)
  add_test(NAME cli.run_takes_the_largest_seed COMMAND mcnn_cli run ${CMAKE_CURRENT_BINARY_DIR}/arm2_short.yaml --reps 1
                                                --seed 18446744073709551615 --no-report --out ${CMAKE_CURRENT_BINARY_DIR}/seed_out)
  set_tests_properties(cli.run_takes_the_largest_seed PROPERTIES PASS_REGULAR_EXPRESSION "1 of 1 repetitions completed")
  add_test(NAME cli.run_rejects_a_negative_seed COMMAND mcnn_cli run ${CMAKE_CURRENT_BINARY_DIR}/arm2_short.yaml
                                                 --seed -1 --out ${CMAKE_CURRENT_BINARY_DIR}/x)
  set_tests_properties(cli.run_rejects_a_negative_seed PROPERTIES WILL_FAIL TRUE)
  add_test(NAME cli.run_rejects_a_seed_above_2_64 COMMAND mcnn_cli run ${CMAKE_CURRENT_BINARY_DIR}/arm2_short.yaml
                                                 --seed 18446744073709551616 --out ${CMAKE_CURRENT_BINARY_DIR}/x)
  set_tests_properties(cli.run_rejects_a_seed_above_2_64 PROPERTIES PASS_REGULAR_EXPRESSION "expected a seed")
endif()
if(MCNN_BUILD_APPS)
  add_test(NAME cli.reproduce_rejects_studies_for_appendix_b
           COMMAND mcnn_cli reproduce appendix-b --studies --out ${CMAKE_CURRENT_BINARY_DIR}/x)
  set_tests_properties(cli.reproduce_rejects_studies_for_appendix_b PROPERTIES
                       PASS_REGULAR_EXPRESSION "--studies applies to appendix-c only")
  # compare on a truncated summary: one line naming the file, no Python traceback
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/truncated_run)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/truncated_run/summary.json "{\"periods\": [0, 4], \"mae\": [[")
  add_test(NAME cli.compare_reports_a_truncated_summary_in_one_line
           COMMAND mcnn_cli compare ${CMAKE_CURRENT_BINARY_DIR}/truncated_run --out ${CMAKE_CURRENT_BINARY_DIR}/x)
  set_tests_properties(cli.compare_reports_a_truncated_summary_in_one_line PROPERTIES
                       PASS_REGULAR_EXPRESSION "compare: .*truncated_run/summary.json: not a complete summary"
                       FAIL_REGULAR_EXPRESSION "Traceback")
endif()
if(MCNN_BUILD_APPS)
  add_test(NAME cli.replay_refuses_to_overwrite_its_input
           COMMAND mcnn_cli replay --config ${CEREB}/circuit_2x2_external.yaml --input ${CEREB}/stream_2x2.csv
                   --output ${CEREB}/stream_2x2.csv)
  set_tests_properties(cli.replay_refuses_to_overwrite_its_input PROPERTIES
                       PASS_REGULAR_EXPRESSION "--output: .* is also the input")
endif()
