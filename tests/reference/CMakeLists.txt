# The compiled part of the independent references: the definitions of the two references most
# tests include. Their Eigen expressions took longer to compile than most test files did, in every
# file that included them; now they compile once. The tests (tests/) and the benchmark's reference
# rows (bench/) link this library. The other references stay header-only.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(mechgen_references STATIC capaman_reference.cpp prismatic_delta_reference.cpp)
target_include_directories(mechgen_references PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mechgen_references PUBLIC Eigen3::Eigen mechgen_runtime)
