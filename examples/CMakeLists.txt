# Example programs that use the library as a user would.
add_executable(mcnn_example_arm2 cpp/arm2_own_loop.cpp)
target_link_libraries(mcnn_example_arm2 PRIVATE mcnn::mcnn mcnn_warnings)
add_executable(mcnn_example_icub cpp/icub_own_loop.cpp)
target_link_libraries(mcnn_example_icub PRIVATE mcnn::mcnn mcnn_warnings)
target_compile_definitions(mcnn_example_icub PRIVATE MCNN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
