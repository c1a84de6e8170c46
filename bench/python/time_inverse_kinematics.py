#!/usr/bin/env python3
"""How long the Python package takes for 10⁶ states of the delta's inverse kinematics (double and
float), the median of 5 runs, with the CPU it ran on. Not a test: a figure for the README.

    PYTHONPATH=python MECHGEN_KERNEL_PATH=build/kernels python3 bench/python/time_inverse_kinematics.py
"""
import time

import numpy as np

import mechgen


def cpu_model():
    with open("/proc/cpuinfo") as info:
        for line in info:
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    return "unknown CPU"


def main():
    delta = mechgen.load("prismatic_delta")
    poses = np.random.default_rng(1).uniform([-0.08, -0.08, 0.0], [0.08, 0.08, 0.1], (10**6, 3))
    print("CPU: %s; %s" % (cpu_model(), delta.library))
    for dtype in (np.float64, np.float32):
        rows = poses.astype(dtype)
        times = []
        for _ in range(5):
            start = time.perf_counter()
            q, status = delta.inverse_kinematics(rows, dtype=dtype)
            times.append(time.perf_counter() - start)
        print("inverse_kinematics, 10^6 states, %s: %.1f ms (median of 5; %d ok)" % (
            np.dtype(dtype).name, 1e3 * sorted(times)[2], int((status == 0).sum())))


if __name__ == "__main__":
    main()
