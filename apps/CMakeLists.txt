add_executable(mcnn_cli mcnn/main.cpp mcnn/learn_command.cpp mcnn/dataset_command.cpp mcnn/cross_demo_command.cpp mcnn/replay_command.cpp mcnn/run_command.cpp
                        mcnn/compare_command.cpp mcnn/reproduce_command.cpp mcnn/progress.cpp mcnn/shared_files.cpp)
set_target_properties(mcnn_cli PROPERTIES OUTPUT_NAME mcnn)
target_link_libraries(mcnn_cli PRIVATE mcnn::mcnn CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json mcnn_warnings)
target_compile_definitions(mcnn_cli PRIVATE MCNN_VERSION_STRING="${PROJECT_VERSION}"
                           MCNN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           MCNN_INSTALLED_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/mcnn")
# Headless rendering (`mcnn render`) where EGL is available (Debian: libegl-dev; Mesa renders in software).
find_package(OpenGL COMPONENTS EGL)
if(OpenGL_EGL_FOUND)
  target_sources(mcnn_cli PRIVATE mcnn/render_command.cpp mcnn/offscreen_renderer.cpp)
  target_link_libraries(mcnn_cli PRIVATE OpenGL::EGL mujoco::mujoco)
  target_compile_definitions(mcnn_cli PRIVATE MCNN_HAS_RENDER)
  set(MCNN_HAS_RENDER ON PARENT_SCOPE)
else()
  message(STATUS "mcnn: EGL not found, building without `mcnn render`")
endif()
install(FILES ${PROJECT_SOURCE_DIR}/scripts/report.py ${PROJECT_SOURCE_DIR}/scripts/compare.py
              ${PROJECT_SOURCE_DIR}/scripts/reproduction_report.py ${PROJECT_SOURCE_DIR}/scripts/suite_report.py
              ${PROJECT_SOURCE_DIR}/scripts/frames_to_animation.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mcnn/scripts)
# The shipped iCub experiment files and the model they load (examples/icub/task.yaml refers to
# ../../models/), so that `mcnn reproduce` works from an installed tree too.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/icub ${PROJECT_SOURCE_DIR}/examples/suite DESTINATION ${CMAKE_INSTALL_DATADIR}/mcnn/examples)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models DESTINATION ${CMAKE_INSTALL_DATADIR}/mcnn)
install(TARGETS mcnn_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
