#pragma once

/// Prints `what`, the value and the expected one; true when they agree to 1e-12 (absolute:
/// the values checked are lengths of order 0.1 m, or 0).
bool close(double got, double want, const char* what);
