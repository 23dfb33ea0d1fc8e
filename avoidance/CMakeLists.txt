# The field: pure Eigen, no I/O. On x86 the cloud kernel is built twice, for
# SSE2 (every x86-64) and AVX2 (chosen at run time); both give the same bits.
set(PAV_FIELD_SOURCES field.cpp converter.cpp improved.cpp filter.cpp qp3.cpp potential_grid.cpp perception_params.cpp)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|i.86")
  list(APPEND PAV_FIELD_SOURCES field_sse2.cpp field_avx2.cpp)
  set_source_files_properties(field_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mno-fma")
endif()
add_library(pav_avoidance ${PAV_FIELD_SOURCES})
target_include_directories(pav_avoidance PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_avoidance PUBLIC pav_core Eigen3::Eigen PRIVATE pav_warnings)

# Perception: stereo images or a depth image -> body-frame cloud. OpenCV and PCL stay inside its .cpp files
# (PRIVATE, imported targets, so their headers are SYSTEM and their warnings are not ours).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)
find_package(PCL 1.13 REQUIRED COMPONENTS common filters)
add_library(pav_perception perception.cpp)
target_include_directories(pav_perception PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pav_perception PUBLIC pav_avoidance Eigen3::Eigen
                                     PRIVATE opencv_core opencv_imgproc opencv_calib3d pcl_common pcl_filters pav_warnings)
