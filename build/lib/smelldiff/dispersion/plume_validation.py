"""Filament model vs its own analytical spreading in uniform wind without obstacles.

A neutral gas released at a point in uniform wind U along x. At downwind distance x the age is
t = x / U, and the time-averaged crosswind profile is a Gaussian whose variance is the sum of
the puff variance sigma0^2 + gamma t, the accumulated position-noise variance s^2 t / dt, and the
release-cube variance (2 r)^2 / 12 (r = one cell). Both the width (std) and centre of the
measured profile at the source height are compared with that prediction.
"""

from __future__ import annotations

import math

import numpy as np

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.dispersion.scene import AveragingConfig, time_averaged_plane
from smelldiff.flow.backends import UniformFlow
from smelldiff.world.room import room_from_dict

DISTANCES = (1.0, 2.0, 3.0, 4.0)  # m downwind of the source


def validation_room(length: float = 12.0, width: float = 8.0, height: float = 4.0):
    return room_from_dict({
        "name": "plume_validation", "size": [length, width, height], "resolution": 0.1,
        "inlets": [{"wall": "west", "span": [0.0, width], "z": [0.0, height]}],
        "outlets": [{"wall": "east", "span": [0.0, width], "z": [0.0, height]}],
    })


MIN_WIND, MAX_WIND = 0.05, 10.0  # m/s
MAX_GAMMA = 1.0  # m^2/s


def plume_widths(wind: float, gamma: float = 1e-3, distances=DISTANCES, noise_std: float = 0.02,
                 duration: float = 400.0, seed: int = 0) -> dict:
    """Measured and predicted crosswind std (m) and centres at ``distances`` m downwind.

    Returns {"wind", "gamma", "distances", "measured_width", "predicted_width", "measured_centre",
    "predicted_centre", "width_error" (relative), "centre_error" (m)}.
    """
    if not (math.isfinite(wind) and MIN_WIND <= wind <= MAX_WIND):
        raise ValueError(f"wind must be between {MIN_WIND} and {MAX_WIND} m/s, got {wind} (below {MIN_WIND} m/s the "
                         "plume takes too long to reach the last distance)")
    if not (math.isfinite(gamma) and 0 <= gamma <= MAX_GAMMA):
        raise ValueError(f"gamma must be between 0 and {MAX_GAMMA} m^2/s, got {gamma}")
    room = validation_room()
    flow = UniformFlow((wind, 0.0)).solve(room)
    domain = DispersionDomain.build(room, flow)
    dt = min(0.1, 0.9 * room.resolution / wind)
    config = FilamentConfig(dt=dt, gamma=gamma, noise_std=noise_std, buoyancy=False)
    source = np.array([1.5, room.size[1] / 2, room.size[2] / 2])
    spin_up = (max(distances) + 2.0) / wind
    averaging = AveragingConfig(duration=spin_up + duration, spin_up=spin_up, sample_every=0.5, z=source[2])
    plane = time_averaged_plane(domain, "ethanol", source, config, averaging, seed, cache=False).values
    grid = domain.grid.planar()
    y = grid.axis_centres("y")
    measured_w, measured_c, predicted_w = [], [], []
    r = room.resolution
    for d in distances:
        ix = int(grid.cell_of(np.array([source[0] + d, source[1]]))[1])
        profile = plane[:, ix]
        mean = float((profile * y).sum() / profile.sum())
        measured_c.append(mean)
        measured_w.append(float(np.sqrt((profile * (y - mean) ** 2).sum() / profile.sum())))
        x_cell = (ix + 0.5) * r - source[0]
        t = x_cell / wind
        var = config.sigma0**2 + gamma * t + noise_std**2 * t / dt + (2 * r) ** 2 / 12
        predicted_w.append(float(np.sqrt(var)))
    mw, pw = np.array(measured_w), np.array(predicted_w)
    return {"wind": wind, "gamma": gamma, "distances": list(distances), "measured_width": mw.round(5).tolist(),
            "predicted_width": pw.round(5).tolist(), "measured_centre": np.round(measured_c, 5).tolist(),
            "predicted_centre": [float(source[1])] * len(distances),
            "width_error": (np.abs(mw - pw) / pw).round(4).tolist(),
            "centre_error": np.abs(np.array(measured_c) - source[1]).round(4).tolist()}
