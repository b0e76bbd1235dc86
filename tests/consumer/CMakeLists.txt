# A program built on an installed scarasim, as a user's project would be: find_package and the targets.
cmake_minimum_required(VERSION 3.22)
project(scarasim_consumer LANGUAGES CXX)
find_package(scarasim 0.1 REQUIRED)

add_executable(kinematics_only kinematics_only.cpp)  # the model layer alone: no CLI11, no Boost headers
target_link_libraries(kinematics_only PRIVATE scarasim::model)
add_executable(plan_a_task plan_a_task.cpp)          # the whole library: read a task, plan and check it
target_link_libraries(plan_a_task PRIVATE scarasim::scarasim)
