# A separate project that uses an installed mcnn, as a user's project would (run by scripts/test in CI).
cmake_minimum_required(VERSION 3.25)
project(mcnn_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(mcnn REQUIRED)
add_executable(mcnn_consumer consumer.cpp)
target_link_libraries(mcnn_consumer PRIVATE mcnn::mcnn)
