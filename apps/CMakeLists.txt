add_executable(mcnn_cli mcnn/main.cpp mcnn/learn_command.cpp mcnn/cross_demo_command.cpp)
set_target_properties(mcnn_cli PROPERTIES OUTPUT_NAME mcnn)
target_link_libraries(mcnn_cli PRIVATE mcnn::mcnn CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json mcnn_warnings)
install(TARGETS mcnn_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
