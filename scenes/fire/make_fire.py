#!/usr/bin/env python3
"""A small buoyant fire, simulated here, written as raw float32 grids for fire-sources.json.

What it simulates (Stam's "Stable Fluids", SIGGRAPH 1999, with the combustion model of
Nguyen, Fedkiw and Jensen's "Physically Based Modeling and Animation of Fire", SIGGRAPH 2002,
reduced to a fuel scalar): on a 48 x 80 x 48 lattice of unit cells, y up,
  - fuel is injected at 1500 K in a disc at the bottom, with a seeded random flicker;
  - fuel burns at a fixed rate while it is hot, releasing heat (temperature) and soot (smoke);
  - hot gas rises: buoyancy a (T - T_ambient)/T_ambient - b smoke on the vertical velocity,
    plus vorticity confinement, so that the flicker of the source grows into curls;
  - velocity, fuel, temperature and smoke are advected semi-Lagrangian (trilinear), the
    velocity made divergence-free by a Jacobi pressure solve, heat radiates away
    (Newtonian cooling towards 300 K), smoke thins, and both leave through an open top.
After 150 steps the density written is the smoke plus the burning fuel (what emits and
obscures) and the temperature is in kelvin. Deterministic (seed 7). numpy only; a minute or
so on two cores. Then:

    python3 scenes/fire/make_fire.py scenes/fire
    fieldray convert scenes/fire/fire-sources.json scenes/fire/fire.vdb --tolerance 1e-3

gives the two-grid VDB (grids "density" and "temperature") that scenes/fire.json renders.
"""
import json
import os
import sys

import numpy as np

NX, NY, NZ = 48, 80, 48
STEPS = 150
T_AMBIENT = 300.0
rng = np.random.default_rng(7)


def sample(field, x, y, z):
    """Trilinear samples of `field` (indexed [x, y, z]) at float positions, clamped."""
    x = np.clip(x, 0, NX - 1.001)
    y = np.clip(y, 0, NY - 1.001)
    z = np.clip(z, 0, NZ - 1.001)
    i, j, k = x.astype(int), y.astype(int), z.astype(int)
    fx, fy, fz = x - i, y - j, z - k
    out = 0
    for di in (0, 1):
        wx = fx if di else 1 - fx
        for dj in (0, 1):
            wy = fy if dj else 1 - fy
            for dk in (0, 1):
                wz = fz if dk else 1 - fz
                out = out + wx * wy * wz * field[i + di, j + dj, k + dk]
    return out


def main(folder):
    gx, gy, gz = np.meshgrid(np.arange(NX, dtype=np.float64), np.arange(NY, dtype=np.float64),
                             np.arange(NZ, dtype=np.float64), indexing="ij")
    u = np.zeros((NX, NY, NZ))
    v = np.zeros_like(u)
    w = np.zeros_like(u)
    fuel = np.zeros_like(u)
    temp = np.full_like(u, T_AMBIENT)
    smoke = np.zeros_like(u)
    source = ((gx - NX / 2) ** 2 + (gz - NZ / 2) ** 2 < 9.0 ** 2) & (gy >= 2) & (gy <= 4)
    for step in range(STEPS):
        flicker = 0.7 + 0.6 * rng.random(u.shape)
        fuel = np.where(source, np.maximum(fuel, flicker), fuel)
        temp = np.where(source, np.maximum(temp, 1500.0), temp)
        v = np.where(source, 2.0, v)
        # Combustion: hot fuel burns into heat and soot.
        burn = np.where(temp > 900, np.minimum(fuel, 0.09), 0.0)
        fuel -= burn
        temp += 4000.0 * burn
        smoke += 0.35 * burn
        # Buoyancy and vorticity confinement.
        v += 0.25 * (temp - T_AMBIENT) / T_AMBIENT - 0.05 * smoke
        cx = np.gradient(w, axis=1) - np.gradient(v, axis=2)
        cy = np.gradient(u, axis=2) - np.gradient(w, axis=0)
        cz = np.gradient(v, axis=0) - np.gradient(u, axis=1)
        mag = np.sqrt(cx * cx + cy * cy + cz * cz)
        nx, ny, nz = np.gradient(mag)
        norm = np.sqrt(nx * nx + ny * ny + nz * nz) + 1e-9
        nx, ny, nz = nx / norm, ny / norm, nz / norm
        eps = 0.4
        u += eps * (ny * cz - nz * cy)
        v += eps * (nz * cx - nx * cz)
        w += eps * (nx * cy - ny * cx)
        # Semi-Lagrangian advection of everything by the velocity.
        bx, by, bz = gx - u, gy - v, gz - w
        u, v, w, fuel, temp, smoke = (sample(f, bx, by, bz) for f in (u, v, w, fuel, temp, smoke))
        # Pressure projection (Jacobi), closed walls but an open top.
        div = (np.gradient(u, axis=0) + np.gradient(v, axis=1) + np.gradient(w, axis=2))
        p = np.zeros_like(u)
        for _ in range(30):
            p_new = (np.roll(p, 1, 0) + np.roll(p, -1, 0) + np.roll(p, 1, 1) + np.roll(p, -1, 1) +
                     np.roll(p, 1, 2) + np.roll(p, -1, 2) - div) / 6
            p_new[:, -1, :] = 0
            p = p_new
        u -= np.gradient(p, axis=0)
        v -= np.gradient(p, axis=1)
        w -= np.gradient(p, axis=2)
        for f in (u, v, w):
            f[0], f[-1], f[:, 0], f[:, :, 0], f[:, :, -1] = 0, 0, 0, 0, 0
        # Heat radiates away, smoke thins.
        temp = T_AMBIENT + (temp - T_AMBIENT) * 0.93
        smoke *= 0.99
        # An open top: what reaches the last rows leaves the box.
        smoke[:, -3:, :] = 0
        fuel[:, -3:, :] = 0
        temp[:, -3:, :] = T_AMBIENT
        if step % 25 == 0:
            print(f"step {step}: max T {temp.max():.0f} K, smoke {smoke.max():.3f}", flush=True)
    density = (smoke + 2.0 * fuel).astype(np.float32)
    density[density < 1e-4] = 0
    os.makedirs(folder, exist_ok=True)
    # x fastest on disk: the raw layout of docs/design.md §5.
    density.transpose(2, 1, 0).tofile(os.path.join(folder, "fire-density.raw"))
    temp.astype(np.float32).transpose(2, 1, 0).tofile(os.path.join(folder, "fire-temperature.raw"))
    block = {"type": "raw", "dims": [NX, NY, NZ], "dtype": "float32", "spacing": 0.05}
    scene = {"description": "sources of fire.vdb (make_fire.py); fieldray convert makes the VDB",
             "field": dict(block, file="fire-density.raw",
                           attributes={"temperature": dict(block, file="fire-temperature.raw")})}
    with open(os.path.join(folder, "fire-sources.json"), "w") as out:
        json.dump(scene, out, indent=2)
    print(f"density max {density.max():.3f}, temperature {temp.min():.0f}..{temp.max():.0f} K")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
