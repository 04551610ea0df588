# A program of your own that reads MagDot's live joint angles: build it
# against an installed MagDot (docs/sdk.md).
#
#   cmake -S examples/subscriber -B build-subscriber -DCMAKE_PREFIX_PATH=/usr/local
#   cmake --build build-subscriber && build-subscriber/magdot_subscriber
cmake_minimum_required(VERSION 3.22)
project(magdot_subscriber LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(magdot 0.1 REQUIRED)
add_executable(magdot_subscriber main.cpp)
target_link_libraries(magdot_subscriber PRIVATE magdot::client)
