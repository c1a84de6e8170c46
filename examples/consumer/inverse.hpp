#pragma once
#include <array>

/// The leg lengths of consumer_3rpr at the platform pose (x, y, phi), through the C++ kernel.
bool leg_lengths(double x, double y, double phi, std::array<double, 3>& lengths);
