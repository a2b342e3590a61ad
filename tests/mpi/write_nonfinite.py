"""Writes a raw float32 field with non-finite or signed values and a scene for it, for the
fieldray-mpi tests (tests/mpi/mpi_written_check.cmake): the ranks must agree on what depends
on the whole field (the substitutes for NaN and ±inf, field.value auto, the framing of a
threshold surface that lies in some slabs only), so the split render equals the single
process's. Standard library only.

    python3 write_nonfinite.py OUT CASE   # CASE: inf | nan-half | minus-inf | signed | surface
"""
import json
import math
import os
import struct
import sys

NX, NY, NZ = 16, 16, 48  # longest in z: the slabs cut across it


def value(case, i, j, k):
    x, y, z = (i + 0.5) / NX - 0.5, (j + 0.5) / NY - 0.5, (k + 0.5) / NZ - 0.5
    blob = math.exp(-(x * x + y * y) * 12) * (1.5 + math.sin(6 * z))
    if case == "inf":  # a ramp with scattered +inf: each slab's finite max differs
        return math.inf if (i * 7 + j * 3 + k * 5) % 53 == 0 else (k + 1) * (0.2 + blob)
    if case == "nan-half":  # half the field all NaN: a slab may hold no finite sample, and
        # the finite values rise along every axis, so each slab's own min differs
        return math.nan if k < NZ // 2 or i < NX // 2 else (k + 1) * blob + 0.1 * i + 0.05 * j
    if case == "minus-inf":  # −inf and NaN scattered in a field whose min varies by slab
        if (i + 2 * j + 3 * k) % 41 == 0:
            return -math.inf
        if (i * 5 + k) % 37 == 0:
            return math.nan
        return (k - 10) * 0.1 + blob
    if case == "signed":  # a signed amplitude whose positive lobe lies in the last slab
        return blob * (-1.0 if k < 2 * NZ // 3 else 2.0) * math.cos(0.3 * k)
    if case == "surface":  # a ball crossing 0.5 near one end, in a faint fog
        return 0.1 + math.exp(-((x + 0.2) ** 2 + y * y + (z - 0.3) ** 2) * 60)
    raise SystemExit("unknown case " + case)


def main():
    out, case = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, case + ".raw"), "wb") as f:
        for k in range(NZ):
            for j in range(NY):
                f.write(struct.pack("<%df" % NX, *(value(case, i, j, k) for i in range(NX))))
    field = {"type": "raw", "file": case + ".raw", "dims": [NX, NY, NZ], "dtype": "float32"}
    if case == "signed":
        field["value"] = "auto"
    if case == "nan-half":  # the substitute (the finite min) then has a density of its own
        field["range"] = [-1, 50]
    scene = {"field": field, "image": {"width": 64, "height": 48},
             "camera": {"view": "auto"}, "model": {"tau": 2, "step": 0.5}}
    if case == "surface":  # framed on the surface, which the ranks see in parts
        scene["mode"] = "threshold"
        scene["threshold"] = {"value": 0.5}
    with open(os.path.join(out, case + ".json"), "w") as f:
        json.dump(scene, f, indent=1)


if __name__ == "__main__":
    main()
