# Builds play_traj against an installed libfranka (0.10 or newer: Robot::setEE, setLoad).
#   cmake -S docs/clients/libfranka -B build/play_traj -DCMAKE_PREFIX_PATH=/path/to/libfranka
#   cmake --build build/play_traj
cmake_minimum_required(VERSION 3.11)
project(carvec_play_traj CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Franka 0.10.0 REQUIRED)

add_executable(play_traj play_traj.cpp)
target_link_libraries(play_traj Franka::Franka)
