# A program built against an installed mien, as a user's project would be (test_install.sh).
cmake_minimum_required(VERSION 3.18)
project(mien_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(mien 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mien::fap)
target_compile_definitions(consumer PRIVATE MIEN_SHARE="${mien_SHARE_DIR}")
