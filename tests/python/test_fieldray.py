"""The Python module against the command line (run by ctest: tests/CMakeLists.txt).

The truth for every render is `fieldray render` of the same data written as a file by the
test itself: the module must give the same channels bit for bit. FIELDRAY_BINARY names the
CLI, FIELDRAY_SOURCE_DIR the repository (for ../shared/data and scenes/).
"""

import json
import os
import tempfile
import sys
import re
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest

import fieldray

BINARY = os.environ["FIELDRAY_BINARY"]
SOURCE = Path(os.environ["FIELDRAY_SOURCE_DIR"])
SHARED = SOURCE.parent / "shared" / "data"
CHANNELS = ("M", "D", "I", "C", "A")


def blobs(nx=40, ny=32, nz=24):
    """Two Gaussian blobs, a[i, j, k] at (x, y, z) = (i, j, k) · 0.1."""
    x, y, z = np.meshgrid(np.arange(nx) * 0.1, np.arange(ny) * 0.1, np.arange(nz) * 0.1,
                          indexing="ij")
    a = np.exp(-((x - 1.5) ** 2 + (y - 1.6) ** 2 + (z - 1.2) ** 2) / 0.3)
    a += 0.6 * np.exp(-((x - 2.6) ** 2 + (y - 1.0) ** 2 + (z - 1.0) ** 2) / 0.1)
    return a  # float64, C order


VIEW = {"image": {"width": 48, "height": 40},
        "color": {"hue": "M", "saturation": "D", "value": "I"}}


def run_cli(*args, check=True):
    # Under the sanitizer build the interpreter has the module's runtime preloaded; the CLI
    # links its own, and two runtimes in one process refuse to start.
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    done = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True,
                          timeout=120, env=env)
    if check:
        assert done.returncode == 0, done.stderr
    return done


def cli_render(tmp_path, scene, *extra, name="cli"):
    """`fieldray render` of a scene dict; the property image read back."""
    scene_file = tmp_path / f"{name}.json"
    scene_file.write_text(json.dumps(scene))
    out = tmp_path / f"{name}.exr"
    run_cli("render", scene_file, "-o", out, "-q", *extra)
    return fieldray.open_image(out)


def as_raw_file(props, tmp_path, array_xyz):
    """The scene a render of an array used, with the array written as the raw file its field
    block describes (float32, x fastest)."""
    raw = tmp_path / "field.raw"
    np.ascontiguousarray(array_xyz.transpose(2, 1, 0), dtype="<f4").tofile(raw)
    scene = props.scene
    assert scene["field"]["type"] == "raw" and scene["field"]["file"] == "<numpy array>"
    scene["field"]["file"] = str(raw)
    return scene


def assert_same_channels(a, b, names=CHANNELS):
    for c in names:
        assert np.array_equal(a[c], b[c]), c
    assert np.array_equal(a.rgb, b.rgb)


def test_numpy_field_equals_cli_render_of_the_same_raw_file(tmp_path):
    a = blobs()
    props = fieldray.Scene.from_array(a, spacing=0.1, **VIEW).render()
    assert props.channels == CHANNELS and props.M.shape == (40, 48)
    assert props.A.max() > 0.1, "the blobs are in view"
    assert_same_channels(props, cli_render(tmp_path, as_raw_file(props, tmp_path, a)))


def test_both_axis_orders_and_any_dtype_give_the_same_render():
    a = blobs()
    base = fieldray.Scene.from_array(a.astype(np.float32), spacing=0.1, **VIEW).render()
    zyx = fieldray.Scene.from_array(np.ascontiguousarray(a.transpose(2, 1, 0)), axes="zyx",
                                    spacing=0.1, **VIEW).render()
    fortran = fieldray.Scene.from_array(np.asfortranarray(a, dtype=np.float32), spacing=0.1,
                                        **VIEW).render()
    assert_same_channels(base, zyx)
    assert_same_channels(base, fortran)
    u8 = (a / a.max() * 255).astype(np.uint8)
    as_u8 = fieldray.Scene.from_array(u8, spacing=0.1, **VIEW).render()
    as_f32 = fieldray.Scene.from_array(u8.astype(np.float32), spacing=0.1, **VIEW).render()
    assert_same_channels(as_u8, as_f32)


def test_the_array_is_not_copied():
    a = np.asfortranarray(blobs(256, 256, 128), dtype=np.float32)  # 32 MiB, x fastest

    def rss():
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")

    before = rss()
    scene = fieldray.Scene.from_array(a, spacing=0.01, image={"width": 16, "height": 16})
    scene.render()
    assert scene._h.samples_borrowed()
    assert scene._h.samples_address() == a.ctypes.data
    assert rss() - before < a.nbytes / 4, "the scene holds no second copy"
    # C order with axes="xyz" is y/z fastest: one converted copy, same render.
    c_order = np.ascontiguousarray(a)
    copied = fieldray.Scene.from_array(c_order, spacing=0.01, image={"width": 16, "height": 16})
    assert copied._h.samples_address() != c_order.ctypes.data
    assert_same_channels(scene.render(), copied.render())


def test_non_finite_samples_are_read_as_a_raw_file_reads_them_and_the_array_is_kept(tmp_path):
    a = np.asfortranarray(blobs(), dtype=np.float32)
    a[3, 4, 5] = np.nan
    a[10, 10, 10] = np.inf
    scene = fieldray.Scene.from_array(a, spacing=0.1, **VIEW)
    assert not scene._h.samples_borrowed(), "copied to replace the non-finite samples"
    assert np.isnan(a[3, 4, 5]) and np.isinf(a[10, 10, 10]), "the caller's array is unchanged"
    props = scene.render()
    assert_same_channels(props, cli_render(tmp_path, as_raw_file(props, tmp_path, a)))


def test_overrides_equal_set(tmp_path):
    a = blobs()
    scene = fieldray.Scene.from_array(a, spacing=0.1, **VIEW)
    camera = {"eye": [0.4, 0.3, 1.6], "target": [0, 0, 0], "fov": 35}
    props = scene.render(model={"tau": 3, "gamma": 2}, camera=camera)
    sets = ["model.tau=3", "model.gamma=2", "camera=" + json.dumps(camera)]
    truth = cli_render(tmp_path, as_raw_file(scene.render(), tmp_path, a),
                       *[arg for s in sets for arg in ("--set", s)])
    assert_same_channels(props, truth)
    assert_same_channels(scene.render(*sets), truth)
    assert not np.array_equal(props.I, scene.render().I)
    assert props.scene["model"] == {"tau": 3, "gamma": 2}


def test_a_scene_file_on_real_data_equals_the_cli(tmp_path):
    smoke = SOURCE / "scenes" / "smoke.json"
    if not (SHARED / "vdb" / "smoke.vdb").exists():
        pytest.skip("../shared/data not present")
    scene = fieldray.Scene(smoke)
    small = {"image": {"width": 64, "height": 64}}
    props = scene.render(**small)
    out = tmp_path / "smoke.exr"
    run_cli("render", smoke, "-o", out, "-q", "--set", "image.width=64", "--set",
            "image.height=64")
    assert_same_channels(props, fieldray.open_image(out))
    assert props.M.max() > 0.5 and props.A.max() > 0.1


def test_a_mesh_from_arrays_equals_the_cli_render_of_the_mesh_file(tmp_path):
    # The unit cube as 6 tets around its diagonal, v = x + 2y - z at the nodes; half of the
    # tets given in negative orientation (from_mesh turns them).
    corners = np.array([[i, j, k] for k in (0, 1) for j in (0, 1) for i in (0, 1)], float)
    values = corners @ np.array([1.0, 2.0, -1.0]) + 1
    tets = np.array([[0, 1, 3, 7], [0, 3, 2, 7], [0, 2, 6, 7], [0, 6, 4, 7], [0, 4, 5, 7],
                     [0, 5, 1, 7]])
    signed = [np.linalg.det(corners[t[1:]] - corners[t[0]]) for t in tets]
    positive = np.array([t if s > 0 else t[[0, 1, 3, 2]] for t, s in zip(tets, signed)])
    given = positive.copy()
    given[::2] = given[::2][:, [0, 1, 3, 2]]  # every other tet inverted
    view = {"image": {"width": 40, "height": 40}, "model": {"tau": 1.5},
            "color": {"hue": "M", "saturation": "D", "value": "I"}}
    props = fieldray.Scene.from_mesh(corners, given, values, **view).render()
    vtk = tmp_path / "cube.vtk"
    lines = ["# vtk DataFile Version 3.0", "cube", "ASCII", "DATASET UNSTRUCTURED_GRID",
             f"POINTS {len(corners)} double"]
    lines += [" ".join(map(str, p)) for p in corners]
    lines += [f"CELLS {len(positive)} {5 * len(positive)}"]
    lines += ["4 " + " ".join(map(str, t)) for t in positive]
    lines += [f"CELL_TYPES {len(positive)}"] + ["10"] * len(positive)
    lines += [f"POINT_DATA {len(corners)}", "SCALARS v double 1", "LOOKUP_TABLE default"]
    lines += [repr(v) for v in values]
    vtk.write_text("\n".join(lines) + "\n")
    truth = cli_render(tmp_path, {**view, "field": {"type": "mesh", "file": str(vtk)}})
    assert_same_channels(props, truth)
    assert props.A.max() > 0.3


def test_bad_input_raises_the_cli_message_and_writes_nothing(tmp_path):
    a = blobs()
    scene_file = tmp_path / "scene.json"
    scene = fieldray.Scene.from_array(a, spacing=0.1, **VIEW)
    scene_file.write_text(json.dumps(as_raw_file(scene.render(), tmp_path, a)))
    from_file = fieldray.Scene(scene_file)
    with pytest.raises(ValueError) as raised:
        from_file.render(model={"tau": -1})
    cli = run_cli("render", scene_file, "-o", tmp_path / "x.png", "--set", "model.tau=-1",
                  check=False)
    assert cli.returncode == 2
    # The same message; the command line also names the assignment that gave the key.
    assert cli.stderr.strip() == ("fieldray: error: " + str(raised.value) +
                                  " (from --set model.tau=-1)")
    assert "model.tau" in str(raised.value) and str(scene_file) in str(raised.value)
    with pytest.raises(ValueError, match=r"<scene>: image.width"):
        fieldray.Scene({"field": {"type": "charges", "charges": [{"position": [0, 0, 0]}]},
                        "image": {"width": 0}})
    with pytest.raises(FileNotFoundError, match="no-such.vdb"):
        fieldray.Scene({"field": {"type": "vdb", "file": str(tmp_path / "no-such.vdb")}}).render()
    with pytest.raises(FileNotFoundError):
        fieldray.Scene(tmp_path / "no-such.json")
    with pytest.raises(ValueError, match="3-D array"):
        fieldray.Scene.from_array(np.zeros((4, 4)))
    with pytest.raises(ValueError, match="real dtype"):
        fieldray.Scene.from_array(np.zeros((4, 4, 4), complex))
    with pytest.raises(ValueError, match="only field.range and field.transfer"):
        scene.render(field={"type": "vdb"})
    # Arguments of the wrong shape or kind say which, not pybind11's signature and the array.
    with pytest.raises(ValueError, match=r"^spacing: one number or three, not 2$"):
        fieldray.Scene.from_array(a, spacing=(1, 1))
    with pytest.raises(ValueError, match=r"^origin: one number or three, not 4$"):
        fieldray.Scene.from_array(a, origin=(0, 0, 0, 0))
    with pytest.raises(TypeError, match=r"^attributes: a dict of name to array"):
        fieldray.Scene.from_array(a, attributes=[a])
    with pytest.raises(TypeError, match=r"^attributes: a dict"):
        fieldray.Scene.from_mesh(np.zeros((4, 3)), np.array([[0, 1, 2, 3]]), np.zeros(4),
                                 attributes=[np.zeros(4)])
    props = scene.render()
    good = tmp_path / "good.png"
    with pytest.raises(OSError, match="does not exist"):
        props.save(good, tmp_path / "missing" / "bad.png")
    assert not good.exists(), "all outputs or none"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["field.raw", "scene.json"]


def test_rendering_from_two_threads_at_once():
    scene = fieldray.Scene.from_array(blobs(), spacing=0.1, image={"width": 96, "height": 80})
    taus = [0.5, 4.0]
    expected = [scene.render(model={"tau": t}) for t in taus]
    got = [None, None]

    def work(i):
        for _ in range(3):
            got[i] = scene.render(model={"tau": taus[i]})

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for e, g in zip(expected, got):
        assert_same_channels(e, g)
    assert not np.array_equal(expected[0].I, expected[1].I)


def test_recolor_equals_fieldray_color_and_colorize_is_the_png_quantisation(tmp_path):
    props = fieldray.Scene.from_array(blobs(), spacing=0.1, **VIEW).render()
    saved = tmp_path / "p.exr"
    props.save(saved)
    recolored = props.recolor(hue={"property": "C"}, legend=True)
    out = tmp_path / "c.exr"
    run_cli("color", saved, "-o", out, "--set", 'color.hue={"property": "C"}', "--set",
            "color.legend=true")
    assert np.array_equal(recolored.rgb, fieldray.open_image(out).rgb)
    assert not np.array_equal(recolored.rgb, props.rgb)
    assert np.array_equal(recolored.M, props.M), "channels are shared, not re-traced"
    rgb8 = props.colorize()
    assert rgb8.dtype == np.uint8 and rgb8.shape == (40, 48, 3)
    assert np.array_equal(rgb8, np.round(np.clip(props.rgb, 0, 1) * 255).astype(np.uint8))
    png = props._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert int.from_bytes(png[16:20], "big") == 48 and int.from_bytes(png[20:24], "big") == 40


def test_channels_are_read_only_views():
    props = fieldray.Scene.from_array(blobs(), spacing=0.1, **VIEW).render()
    m = props.M
    with pytest.raises(ValueError):
        m[0, 0] = 1
    assert props["M"].ctypes.data == m.ctypes.data, "no copy per access"
    with pytest.raises(KeyError):
        props["Z"]
    threshold = fieldray.Scene.from_array(blobs(), spacing=0.1, **VIEW).render(
        mode="threshold", threshold={"value": 0.5})
    assert "Z" in threshold.channels and threshold["Z"].shape == (40, 48)
    with pytest.raises(ValueError, match="re-map"):
        threshold.recolor(hue="D")


def test_a_legend_sits_below_the_data_and_survives_a_recolour(tmp_path):
    scene = fieldray.Scene.from_array(blobs(), spacing=0.1, **VIEW)
    plain = scene.render()
    legend = scene.render(color={"legend": True, "map": "viridis"})
    assert legend.M.shape == (40, 48), "the channels hold the data only"
    rows = legend.rgb.shape[0]
    assert rows > 40
    no_legend = scene.render(color={"map": "viridis"})
    assert np.array_equal(legend.rgb[:40], no_legend.rgb), "never drawn over the data"
    saved = tmp_path / "l.exr"
    legend.save(saved)
    back = fieldray.open_image(saved)
    assert back.M.shape == (40, 48) and np.array_equal(back.M, legend.M)
    out = tmp_path / "again.exr"
    run_cli("color", saved, "-o", out)
    assert np.array_equal(fieldray.open_image(out).rgb, legend.rgb)
    assert np.array_equal(plain.M, legend.M)


# ---- hostile input (docs/design.md §13) ----------------------------------------------------

def test_a_huge_broadcast_array_is_refused_before_numpy_copies_it():
    # A 1200³ view of one float: the 6.9 GB copy was made first, then refused.
    view = np.broadcast_to(np.float32(1), (1200,) * 3)
    with pytest.raises(ValueError, match=r"1728000000 samples exceeds the limit of 1.5e9"):
        fieldray.Scene.from_array(view)
    with pytest.raises(ValueError, match=r"samples exceeds the limit"):
        fieldray.Scene.from_array(np.broadcast_to(np.float32(1), (4096,) * 3))


def test_wrong_argument_types_are_errors_not_silence():
    a = blobs().astype(np.float32)
    with pytest.raises(ValueError, match="field"):
        fieldray.Scene.from_array(a, field=5)
    points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    values = np.array([0.0, 1.0, 0.5, 0.2])
    with pytest.raises(TypeError, match="integer node indices"):
        fieldray.Scene.from_mesh(points, np.array([[0.0, 1.0, 2.0, 3.9]]), values)
    fieldray.Scene.from_mesh(points, np.array([[0, 1, 2, 3]], dtype=np.int32), values)
    props = fieldray.Scene.from_array(a, **VIEW).render()
    with pytest.raises(ValueError, match="extension"):
        props.save("noext")


def test_cameras_that_cannot_be_traced_raise_value_error():
    scene = fieldray.Scene.from_array(blobs().astype(np.float32), **VIEW)
    with pytest.raises(ValueError, match="camera.height"):
        scene.render(camera={"projection": "orthographic", "eye": [0, 0, 3], "height": 1e300})
    with pytest.raises(ValueError, match="camera.eye"):
        scene.render(camera={"eye": [0, 0, 1e19], "target": [0, 0, 0]})


def test_ctrl_c_interrupts_a_render_promptly():
    # A notebook's "interrupt kernel" is SIGINT to the interpreter: the render must notice
    # within a tile, not when it returns.
    import _thread
    # Many short tiles (2048², 400 samples a ray: seconds in all, well under a millisecond a
    # tile), so the time to notice is the polling's, not a tile's, even under the sanitizers.
    scene = fieldray.Scene.from_array(blobs().astype(np.float32),
                                      image={"width": 2048, "height": 2048}, model={"step": 0.1})
    timer = threading.Timer(0.5, _thread.interrupt_main)
    timer.start()
    t0 = __import__("time").monotonic()
    with pytest.raises(KeyboardInterrupt):
        scene.render()
    elapsed = __import__("time").monotonic() - t0
    timer.join()
    assert elapsed < 3.0, f"the interrupt took {elapsed:.2f} s"
    scene.render(image={"width": 8, "height": 8})  # and the scene still renders


def test_ctrl_c_stops_a_render_within_a_tile_at_a_fine_step():
    # One 16×16 tile at step 0.001 takes about 3 s on one thread (here): the stop is checked
    # between a tile's rays, so it comes within one ray's time, not the tile's.
    import _thread
    import time
    x, y, z = np.mgrid[-1:1:128j, -1:1:128j, -1:1:128j]
    scene = fieldray.Scene.from_array(np.exp(-4 * (x * x + y * y + z * z)).astype(np.float32),
                                      image={"width": 16, "height": 16}, model={"step": 0.001})
    fired = []
    timer = threading.Timer(0.3, lambda: (fired.append(time.monotonic()), _thread.interrupt_main()))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        scene.render()
    stopped = time.monotonic()
    timer.join()
    # The bound is 2 s from the interrupt; a ray here takes ~12 ms (~0.1 s under the
    # sanitizers), a tile ~3 s, so 1.5 s tells the two designs apart on a loaded machine too.
    assert stopped - fired[0] < 1.5, f"the render stopped {stopped - fired[0]:.2f} s after Ctrl-C"


def test_attributes_from_arrays_equal_the_cli_and_leave_the_density_alone(tmp_path):
    # A density and a temperature on the same lattice; the temperature linear in x, so
    # T.peak is exactly 300 + 50·x at the density's peak (o + D·d, orthographic rays along z).
    a = blobs()
    x = np.arange(a.shape[0])[:, None, None] * 0.1 * np.ones_like(a)
    temperature = 300 + 50 * x
    view = {"image": {"width": 48, "height": 40}, "camera": {"view": "front"},
            "color": {"hue": "T.peak", "saturation": 1, "value": "I"}}
    scene = fieldray.Scene.from_array(a, spacing=0.1, attributes={"T": temperature}, **view)
    props = scene.render()
    assert {"T.peak", "T.mean"} <= set(props.channels)
    plain = fieldray.Scene.from_array(a, spacing=0.1, image=view["image"],
                                      camera=view["camera"]).render()
    for c in CHANNELS:  # the density's properties do not change
        assert np.array_equal(props[c], plain[c]), c
    covered = props.A > 0
    assert covered.sum() > 100
    # Where the density is seen, the temperature it carries lies in the data's range.
    assert props["T.peak"][covered].min() >= 300 - 1e-3
    assert props["T.peak"][covered].max() <= 300 + 50 * 3.9 + 1e-3
    assert np.all(props["T.peak"][~covered] == 0)
    # The CLI renders the same scene from raw files to the same channels.
    fields = as_raw_file(props, tmp_path, a)
    t_raw = tmp_path / "t.raw"
    np.ascontiguousarray(temperature.transpose(2, 1, 0), dtype="<f4").tofile(t_raw)
    fields["field"]["attributes"]["T"]["file"] = str(t_raw)
    truth = cli_render(tmp_path, fields)
    assert_same_channels(props, truth, CHANNELS + ("T.peak", "T.mean"))
    # Re-mapped by the attribute without re-tracing, from the saved image too.
    again = truth.recolor(hue="T.mean")
    assert again.rgb.shape == truth.rgb.shape


def test_bad_attributes_raise_value_error_naming_their_path():
    a = blobs()
    with pytest.raises(ValueError, match=r"field\.attributes\.T.*shape"):
        fieldray.Scene.from_array(a, attributes={"T": a[:-1]})
    with pytest.raises(ValueError, match=r"field\.attributes\.a-b"):
        fieldray.Scene.from_array(a, attributes={"a-b": a})
    corners = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)
    with pytest.raises(ValueError, match=r"field\.attributes\.T.*one value per node"):
        fieldray.Scene.from_mesh(corners, np.array([[0, 1, 2, 3]]), np.ones(4),
                                 attributes={"T": np.ones(3)})
    scene = fieldray.Scene.from_array(a, attributes={"T": a})
    with pytest.raises(ValueError, match=r"color\.hue.*U\.peak"):
        scene.render(color={"hue": "U.peak"})


def test_every_docstring_example_runs():
    """Every example in the package's docstrings is a doctest, run here (so CI runs them)."""
    import doctest
    old = os.getcwd()
    try:
        os.chdir(tempfile.mkdtemp())  # examples that write files write them here
        failures, tested = doctest.testmod(fieldray, optionflags=doctest.ELLIPSIS)
    finally:
        os.chdir(old)
    assert tested >= 12 and failures == 0


def test_the_readmes_python_examples_run(tmp_path):
    """The README's ```python blocks run as written, with the bootstrap's packages only."""
    readme = (Path(os.environ["FIELDRAY_SOURCE_DIR"]) / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    assert blocks, "the README has Python examples"
    for block in blocks:
        package = os.path.dirname(os.path.dirname(fieldray.__file__))
        path = os.pathsep.join(p for p in (package, os.environ.get("PYTHONPATH", "")) if p)
        subprocess.run([sys.executable, "-c", block], cwd=tmp_path, check=True, timeout=120,
                       env={**os.environ, "PYTHONPATH": path})


def _stub_signatures():
    """(class, method) → the argument names the stub file gives (self excluded)."""
    import ast
    tree = ast.parse(Path(fieldray.__file__).with_name("_core.pyi").read_text())
    out = {}
    for cls in (n for n in tree.body if isinstance(n, ast.ClassDef)):
        for f in (n for n in cls.body if isinstance(n, ast.FunctionDef)):
            names = [a.arg for a in f.args.args]
            out[(cls.name, f.name)] = names[1:] if names[:1] == ["self"] else names
    return out


def test_the_stub_file_matches_the_module():
    """_core.pyi names every method of the compiled module with its number of arguments."""
    stubs = _stub_signatures()
    for cls_name in ("Rendered", "SceneHandle"):
        cls = getattr(fieldray._core, cls_name)
        for name, member in vars(cls).items():
            if name.startswith("_"):
                continue
            assert (cls_name, name) in stubs, f"_core.pyi lacks {cls_name}.{name}"
            if isinstance(member, property):
                continue
            function = getattr(cls, name)
            signature = (function.__doc__ or "").splitlines()[0]
            inside = signature[signature.index("(") + 1:signature.rindex(") ->")]
            depth, count = 0, 0 if not inside.strip() else 1
            for ch in inside:
                depth += ch in "[("
                depth -= ch in "])"
                count += ch == "," and depth == 0
            is_static = isinstance(member, staticmethod) or not inside.startswith("self")
            expected = count - (0 if is_static else 1)
            assert len(stubs[(cls_name, name)]) == expected, \
                f"{cls_name}.{name}: the stub has {stubs[(cls_name, name)]}, the module {signature}"
    for (cls_name, name) in stubs:
        assert hasattr(getattr(fieldray._core, cls_name), name), f"_core.pyi names {cls_name}.{name}"
