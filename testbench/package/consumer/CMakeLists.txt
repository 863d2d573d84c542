# A project outside hfgrid's tree that uses the installed package the way a user would
# (docs/packaging.md): only the planner component, found by find_package in CONFIG mode.
cmake_minimum_required(VERSION 3.25)
project(hfgrid_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The components asked for (the package test also asks for one that does not exist, and expects
# the configure to fail saying so).
set(HFGRID_COMPONENTS planner CACHE STRING "hfgrid components to find")
find_package(hfgrid 0.1 CONFIG REQUIRED COMPONENTS ${HFGRID_COMPONENTS})
add_executable(plan_berlin plan_berlin.cpp)
target_link_libraries(plan_berlin PRIVATE hfgrid::planner)
