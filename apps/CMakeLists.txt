add_executable(mcnn_cli mcnn/main.cpp mcnn/learn_command.cpp mcnn/cross_demo_command.cpp mcnn/replay_command.cpp mcnn/run_command.cpp mcnn/compare_command.cpp)
set_target_properties(mcnn_cli PROPERTIES OUTPUT_NAME mcnn)
target_link_libraries(mcnn_cli PRIVATE mcnn::mcnn CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json mcnn_warnings)
target_compile_definitions(mcnn_cli PRIVATE MCNN_VERSION_STRING="${PROJECT_VERSION}"
                           MCNN_SOURCE_SCRIPTS="${PROJECT_SOURCE_DIR}/scripts"
                           MCNN_INSTALLED_SCRIPTS="${CMAKE_INSTALL_FULL_DATADIR}/mcnn/scripts")
install(FILES ${PROJECT_SOURCE_DIR}/scripts/report.py ${PROJECT_SOURCE_DIR}/scripts/compare.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mcnn/scripts)
install(TARGETS mcnn_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
