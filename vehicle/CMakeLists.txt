# The simulated quadrotor: command limits, attitude controller, ODE world.
add_library(pav_vehicle command.cpp vehicle.cpp)
# Users include "vehicle/vehicle.hpp": the include root is the folder above.
# (${CMAKE_CURRENT_SOURCE_DIR}/.. is ${CMAKE_SOURCE_DIR} in this tree, and stays
# right when the folder is added from another project.)
target_include_directories(pav_vehicle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# Eigen types are in the public headers; ODE stays behind the pimpl.
target_link_libraries(pav_vehicle PUBLIC pav_core Eigen3::Eigen PRIVATE PkgConfig::ODE pav_warnings)
