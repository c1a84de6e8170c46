// What the kernels' runtime asks of the compiler, where it can ask: branch hints and forced
// inlining. Elsewhere the macros are the plain forms.
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define MECHGEN_LIKELY(x) __builtin_expect(!!(x), 1)
#else
#define MECHGEN_LIKELY(x) (x)
#endif

// For the helpers that take many of a kernel's values at once (finite over its results,
// pivot_acceptable over a column): they must become the few instructions they stand for in
// every kernel. At -Os GCC inlines such an instantiation only where a translation unit calls it
// once, and every kernel has two forms (Params and prepared) calling the same one: a Cortex-M4F
// build then called finite() on the gough_stewart Jacobians' 72 values out of line, every value
// passed on the stack (1687 -> 2036 cycles). Not for the small helpers (decide, store_if_ok,
// sqrt, ...), which GCC inlines anyway and where forcing it changed -Os scheduling for the worse
// (more instructions in planar_3rpr's mass_matrix, 301 -> 318).
#if defined(__GNUC__) || defined(__clang__)
#define MECHGEN_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define MECHGEN_ALWAYS_INLINE inline
#endif
