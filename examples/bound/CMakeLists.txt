# A program of your own that links MagDot's tracking library: the
# Cramér-Rao bound of a joint's angle along its range, from an installed
# MagDot's magdot::tracking (docs/sdk.md).
#
#   cmake -S examples/bound -B build-bound -DCMAKE_PREFIX_PATH=/usr/local
#   cmake --build build-bound && build-bound/magdot_bound /usr/local/share/magdot/rigs/elbow.yaml elbow
cmake_minimum_required(VERSION 3.22)
project(magdot_bound LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(magdot 0.1 REQUIRED COMPONENTS tracking)
add_executable(magdot_bound main.cpp)
target_link_libraries(magdot_bound PRIVATE magdot::tracking)
