# pav_core: the header-only vocabulary every module may use, and which includes no other folder of the project:
# the one parameter thrower (check.hpp), a parameter's description (param_info.hpp), pi and degrees (units.hpp),
# enum names by table (names.hpp), the seeded random numbers (random.hpp) and the list splitter (text.hpp).
add_library(pav_core INTERFACE)
target_include_directories(pav_core INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_core INTERFACE Eigen3::Eigen)
