"""Issue #14's figure: 20 renders of one loaded 256^3 float32 field from Python (a numpy array,
and the same data as a scene file) against 20 `fieldray render` processes of that file.
Usage (from tests/bench/run.sh, or by hand after cmake/bootstrap.sh --tests):
  PYTHONPATH=build/python /usr/bin/python3 tests/bench/python_bench.py build/fieldray
"""

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import fieldray

N, FRAMES, SIZE = 256, 20, 128


def field():
    x = np.linspace(-1, 1, N, dtype=np.float32)
    r2 = x[:, None, None] ** 2 + x[None, :, None] ** 2 + (x[None, None, :] * 1.3) ** 2
    return np.asfortranarray(np.exp(-4 * r2) * (1 + 0.3 * np.sin(9 * x)[:, None, None]))


def main(binary):
    a = field()
    view = {"image": {"width": SIZE, "height": SIZE}, "model": {"tau": 2, "gamma": 2, "step": 1}}
    with tempfile.TemporaryDirectory() as tmp:
        raw = Path(tmp) / "v.raw"
        np.ascontiguousarray(a.transpose(2, 1, 0)).tofile(raw)
        scene = {**view, "field": {"type": "raw", "file": str(raw), "dims": [N, N, N],
                                   "dtype": "float32"}}
        scene_file = Path(tmp) / "v.json"
        scene_file.write_text(json.dumps(scene))
        taus = [1 + 3 * k / (FRAMES - 1) for k in range(FRAMES)]

        t0 = time.perf_counter()
        for tau in taus:
            subprocess.run([binary, "render", str(scene_file), "-q", "-o", f"{tmp}/c.exr",
                            "--set", f"model.tau={tau}"], check=True)
        cli = time.perf_counter() - t0

        t0 = time.perf_counter()
        s = fieldray.Scene(scene_file)
        for tau in taus:
            s.render(model={"tau": tau})
        from_file = time.perf_counter() - t0

        t0 = time.perf_counter()
        s = fieldray.Scene.from_array(a, **view)
        for tau in taus:
            s.render(model={"tau": tau})
        from_array = time.perf_counter() - t0
    print(f"{FRAMES} renders of a {N}^3 float32 field at {SIZE}^2:")
    print(f"  {FRAMES} fieldray render processes  {cli:6.2f} s")
    print(f"  Python, Scene(file) + {FRAMES} renders {from_file:6.2f} s   ({cli / from_file:.1f}x faster)")
    print(f"  Python, from_array + {FRAMES} renders {from_array:6.2f} s   ({cli / from_array:.1f}x faster)")


if __name__ == "__main__":
    main(sys.argv[1])
