# `mechgen calibrate`'s pieces that need no GiNaC, unit-tested alone: the Levenberg–Marquardt
# fit, the probe table reader and the calibrated delta's firmware lines (the one unit that knows
# that model's parameter names; the generator stays free of them).
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(mechgen_calibration STATIC levenberg_marquardt.cpp probe_table.cpp delta_firmware.cpp)
target_include_directories(mechgen_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mechgen_calibration PUBLIC Eigen3::Eigen)
