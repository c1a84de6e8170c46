#!/usr/bin/env python3
"""The prismatic delta's workspace from Python: a 300 × 300 grid of nozzle positions on the bed in
two numpy calls to the compiled kernels.

Left: how far the rods lean from vertical (the largest of the three rod tilts; printers keep it
under about 60°), from the inverse kinematics. Right: how fast the carriages must move per unit
of nozzle speed in the worst direction (the largest singular value of J_q⁻¹ J_x, from the
`jacobians` kernel), which grows without bound towards the workspace's edge. White: out of reach.
The prismatic delta's reach does not depend on the height (its rails are unbounded in the model),
so one height stands for all.

    PYTHONPATH=python MECHGEN_KERNEL_PATH=build/kernels python3 examples/python/workspace_map.py -o map.png
"""
import argparse

import matplotlib.pyplot as plt
from matplotlib.colors import LogNorm
import numpy as np

import mechgen


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-o", "--output", default="workspace_map.png", help="the figure (PNG)")
    parser.add_argument("--grid", type=int, default=300, help="grid points per axis (default 300)")
    args = parser.parse_args()

    delta = mechgen.load("prismatic_delta")
    nozzle_offset = delta.parameters["PQ"]  # the nozzle is PQ below the platform centre
    side = np.linspace(-0.15, 0.15, args.grid)
    x, y = np.meshgrid(side, side)
    fig, (tilt, speed) = plt.subplots(1, 2, figsize=(12, 5.5), constrained_layout=True)
    poses = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, nozzle_offset)])
    carts, status = delta.inverse_kinematics(poses)
    ok = status == 0
    coordinates = {"x": poses[:, 0], "y": poses[:, 1], "z": poses[:, 2],
                   "q1": carts[:, 0], "q2": carts[:, 1], "q3": carts[:, 2]}
    jacobians, jacobian_status = delta.jacobians(
        np.column_stack([coordinates[name] for name in delta.jacobians.inputs]))
    ok &= jacobian_status == 0
    rod_tilt = np.full(x.size, np.nan)
    rod = delta.parameters["l"]
    rod_tilt[ok] = np.degrees(np.arccos(np.clip((carts[ok] - poses[ok, 2:3]) / rod, -1, 1))).max(axis=1)
    image = tilt.pcolormesh(x * 1e3, y * 1e3, rod_tilt.reshape(x.shape), shading="auto", cmap="magma_r")
    fig.colorbar(image, ax=tilt, label="largest rod tilt from vertical (degrees)")
    lines = tilt.contour(x * 1e3, y * 1e3, rod_tilt.reshape(x.shape), levels=[30, 45, 60], colors="white")
    tilt.clabel(lines, fmt="%d°")
    tilt.set(title="Rod tilt with the nozzle on the bed", xlabel="x (mm)", ylabel="y (mm)", aspect="equal")
    entries = dict(zip(delta.jacobians.outputs, jacobians.T))
    J_x = np.stack([[entries["J_x_%d_%d" % (i, j)] for j in (1, 2, 3)] for i in (1, 2, 3)]).transpose(2, 0, 1)
    J_q = np.stack([[entries["J_q_%d_%d" % (i, j)] for j in (1, 2, 3)] for i in (1, 2, 3)]).transpose(2, 0, 1)
    amplification = np.full(x.size, np.nan)
    # J_x ẋ = J_q q̇ (paper 001, eq. 3): q̇ = J_q⁻¹ J_x ẋ; its largest singular value
    amplification[ok] = np.linalg.norm(np.linalg.solve(J_q[ok], J_x[ok]), ord=2, axis=(1, 2))
    image = speed.pcolormesh(x * 1e3, y * 1e3, amplification.reshape(x.shape), shading="auto", cmap="viridis",
                             norm=LogNorm(vmin=np.nanmin(amplification), vmax=np.nanpercentile(amplification, 99.5)))
    bar = fig.colorbar(image, ax=speed, label="carriage speed per unit nozzle speed (worst direction)")
    bar.set_ticks([2, 3, 5, 10, 20])
    bar.set_ticklabels(["2", "3", "5", "10", "20"])
    lines = speed.contour(x * 1e3, y * 1e3, amplification.reshape(x.shape), levels=[2, 3, 5], colors="white")
    speed.clabel(lines, fmt="%g×")
    speed.set(title="Carriage speed amplification with the nozzle on the bed", xlabel="x (mm)",
              ylabel="y (mm)", aspect="equal")
    fig.suptitle("Prismatic delta (models/prismatic_delta.yaml, default geometry): %d nozzle positions; white: "
                 "out of reach" % x.size)
    fig.savefig(args.output, dpi=110)
    print("%d of %d bed-height poses reachable; amplification %.2f to %.2f; wrote %s" % (
        ok.sum(), ok.size, np.nanmin(amplification), np.nanmax(amplification), args.output))


if __name__ == "__main__":
    main()
