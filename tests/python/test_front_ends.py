"""The four front ends over one session (docs/design.md §5b): `fieldray render`, the Python
module, the viewer's server and `fieldray-mpi` each open a bare data file the same way (the
quick look) and give the same M, D, I, C, A, and the same warnings for a view that shows
nothing. The data file is written by the test (a MetaImage of two blobs).
"""

import json
import os
import re
import shutil
import signal
import socket
import struct
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pytest

import fieldray

BINARY = os.environ["FIELDRAY_BINARY"]
MPI_BINARY = os.environ.get("FIELDRAY_MPI", "")
CHANNELS = ("M", "D", "I", "C", "A")
EMPTY = "no pixel sees any density"


def clean_env():
    # Under the sanitizer build the interpreter has the module's runtime preloaded; the
    # binaries link their own.
    return {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}


def write_mha(path, nx=20, ny=16, nz=12):
    x, y, z = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    a = np.exp(-((x - 8) ** 2 + (y - 7) ** 2 + (z - 6) ** 2) / 20.0)
    a += 0.5 * np.exp(-((x - 14) ** 2 + (y - 5) ** 2 + (z - 4) ** 2) / 6.0)
    header = (f"ObjectType = Image\nNDims = 3\nDimSize = {nx} {ny} {nz}\n"
              "ElementSpacing = 1 1 1.5\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n")
    path.write_bytes(header.encode() + a.astype("<f4").ravel(order="F").tobytes())
    return path


def cli(*args):
    done = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True,
                          timeout=120, env=clean_env())
    assert done.returncode == 0, done.stderr
    return done.stderr


def warnings_of(stderr):
    return [line[len("fieldray: warning: "):] for line in stderr.splitlines()
            if line.startswith("fieldray: warning: ")]


def channels_of(props):
    return {c: np.asarray(props[c]) for c in CHANNELS}


def viewer_frame(data_file, patch):
    """The channels and warnings of one /api/render of `fieldray view DATA_FILE`."""
    proc = subprocess.Popen([BINARY, "view", str(data_file), "--port", "0", "-q"],
                            stderr=subprocess.PIPE, text=True, env=clean_env())
    try:
        m = re.search(r"http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]+)", proc.stderr.readline())
        assert m, "the viewer did not start"
        port, token = int(m.group(1)), m.group(2)
        body = json.dumps({"patch": patch}).encode()
        with socket.create_connection(("127.0.0.1", port), timeout=60) as s:
            s.sendall((f"POST /api/render HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
                       f"X-Fieldray-Token: {token}\r\nContent-Length: {len(body)}\r\n"
                       "Connection: close\r\n\r\n").encode() + body)
            reply = b""
            while chunk := s.recv(1 << 20):
                reply += chunk
    finally:
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=10)
    head, _, frame = reply.partition(b"\r\n\r\n")
    assert head.split()[1] == b"200", reply[:300]
    # FRF1, u32 header length, header, mask (1 bit a pixel, 4-byte padded), then channels:
    # the sparse ones hold only the masked pixels.
    assert frame[:4] == b"FRF1"
    (length,) = struct.unpack("<I", frame[4:8])
    header = json.loads(frame[8:8 + length])
    n = header["width"] * header["height"]
    mask_bytes = (n + 7) // 8
    mask_bytes += (4 - mask_bytes % 4) % 4
    at = 8 + length
    mask = np.unpackbits(np.frombuffer(frame[at:at + mask_bytes], np.uint8), bitorder="little")[:n].astype(bool)
    at += mask_bytes
    out = {}
    for name in header["channels"]:
        if name in header["sparse"]:
            values = np.zeros(n, np.float32)
            count = int(mask.sum())
            values[mask] = np.frombuffer(frame[at:at + 4 * count], "<f4")
            at += 4 * count
        else:
            values = np.frombuffer(frame[at:at + 4 * n], "<f4").copy()
            at += 4 * n
        out[name] = values.reshape(header["height"], header["width"])
    return out, header["warnings"]


def mpi_render(data_file, out, *sets):
    mpiexec = shutil.which("mpiexec")
    if not MPI_BINARY or not mpiexec:
        pytest.skip("fieldray-mpi or mpiexec is absent")
    env = clean_env()
    env.update(OMPI_MCA_btl_vader_single_copy_mechanism="none", OMPI_MCA_rmaps_base_oversubscribe="1")
    done = subprocess.run([mpiexec, "--oversubscribe", "--allow-run-as-root", "-np", "2", MPI_BINARY,
                           "render", str(data_file), "-q", "-o", str(out), *sets],
                          capture_output=True, text=True, timeout=300, env=env)
    assert done.returncode == 0, done.stderr
    return done.stderr


def test_every_front_end_gives_a_bare_data_file_the_same_picture(tmp_path):
    data = write_mha(tmp_path / "blobs.mha")
    cli("render", data, "-q", "-o", tmp_path / "cli.exr")
    truth = channels_of(fieldray.open_image(tmp_path / "cli.exr"))
    assert truth["A"].max() > 0.1, "the quick look shows the blobs"

    python = channels_of(fieldray.Scene(data).render())
    frame, _ = viewer_frame(data, {})
    for c in CHANNELS:
        assert np.array_equal(python[c], truth[c]), f"Python, {c}"
        assert np.array_equal(frame[c], truth[c]), f"viewer, {c}"
    mpi_render(data, tmp_path / "mpi.exr")
    mpi = channels_of(fieldray.open_image(tmp_path / "mpi.exr"))
    for c in CHANNELS:  # composited across 2 ranks: equal to float rounding (docs/design.md §12)
        assert np.allclose(mpi[c], truth[c], rtol=1e-6, atol=1e-7), f"fieldray-mpi, {c}"


def test_every_front_end_gives_the_same_warnings(tmp_path):
    data = write_mha(tmp_path / "blobs.mha")
    clip = [{"point": [100, 0, 0], "normal": [-1, 0, 0]}]  # removes the whole extent
    stderr = cli("render", data, "-o", tmp_path / "cli.png", "--set", "clip=" + json.dumps(clip))
    expected = warnings_of(stderr)
    assert len(expected) == 2 and "clip[0]" in expected[0] and EMPTY in expected[1], stderr

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fieldray.Scene(data).render(clip=clip)
    assert [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)] == expected

    _, frame_warnings = viewer_frame(data, {"clip": clip})
    assert frame_warnings == expected

    stderr = mpi_render(data, tmp_path / "mpi.exr", "--set", "clip=" + json.dumps(clip))
    assert warnings_of(stderr) == expected


def write_inward_box(path, lo, hi):
    """An OBJ box whose faces all point inward (each triangle wound clockwise from outside)."""
    corners = [(x, y, z) for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    lines = [f"v {x} {y} {z}" for x, y, z in corners]
    for a, b, c, d in quads:  # outward would be a, b, c; this is c, b, a
        lines += [f"f {c + 1} {b + 1} {a + 1}", f"f {d + 1} {c + 1} {a + 1}"]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_every_front_end_gives_a_loads_warnings_the_same_way(tmp_path):
    # A load's warning (a bounding mesh that faces inward, flipped) and a view's (a clip plane
    # that removes everything, so no pixel sees density): the CLI prints both, Python warns
    # the load's when the scene is opened and the view's at render, the viewer sends the
    # load's with every frame, fieldray-mpi prints them once.
    data = write_mha(tmp_path / "blobs.mha")
    write_inward_box(tmp_path / "box.obj", (2, 2, 2), (17, 13, 14))
    scene_file = tmp_path / "bounded.json"
    scene_file.write_text(json.dumps({"field": {"type": "auto", "file": "blobs.mha"}, "bounds": [{"mesh": "box.obj"}],
                                      "image": {"width": 64, "height": 48}}))
    clip = [{"point": [100, 0, 0], "normal": [-1, 0, 0]}]
    stderr = cli("render", scene_file, "-o", tmp_path / "cli.png", "--set", "clip=" + json.dumps(clip))
    expected = warnings_of(stderr)
    assert len(expected) == 3 and "faces inward" in expected[0] and EMPTY in expected[2], stderr

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scene = fieldray.Scene(scene_file)
        opened = [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)]
        scene.render(clip=clip)
    said = [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)]
    assert opened == expected[:1] and said == expected

    _, frame_warnings = viewer_frame(scene_file, {"clip": clip})
    assert frame_warnings == expected

    stderr = mpi_render(scene_file, tmp_path / "mpi.exr", "--set", "clip=" + json.dumps(clip))
    assert warnings_of(stderr) == expected
