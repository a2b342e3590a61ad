"""A file's own world (docs/design.md §2 "A file's own frame"): NIfTI written by nibabel, DICOM
series written by pydicom, MetaImage and NRRD headers written by hand, each rendered against a
raw twin whose samples the test lays out by hand in the same world, and quick looks checked for
the anatomical orientation with markers at known positions (the patient's left and superior).
"""

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import fieldray

nibabel = pytest.importorskip("nibabel")
pydicom = pytest.importorskip("pydicom")

BINARY = os.environ["FIELDRAY_BINARY"]
CHANNELS = ("M", "D", "I", "C", "A")


def run_cli(*args):
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    done = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True,
                          timeout=120, env=env)
    assert done.returncode == 0, done.stderr
    return done


def volume(nx=12, ny=10, nz=8):
    """A smooth, asymmetric field a[i, j, k]: every flip or swap of axes changes it."""
    i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    return (np.exp(-((i - 3.0) ** 2 / 8 + (j - 6.0) ** 2 / 6 + (k - 2.5) ** 2 / 5))
            + 0.5 * np.exp(-((i - 8.0) ** 2 / 4 + (j - 2.0) ** 2 / 3 + (k - 5.0) ** 2 / 3))
            + 0.01 * i)


def write_raw(path, a):
    """float32, x fastest, as a raw field block reads it."""
    np.asarray(a, dtype="<f4").ravel(order="F").tofile(path)


# One placed camera (oblique, so every axis shows) and a fixed range: the renders compare
# fields, not framings.
VIEW = {
    "camera": {"eye": [1.3, -0.9, 1.6], "target": [0, 0, 0], "up": [0, 0, 1], "fov": 40},
    "image": {"width": 40, "height": 32},
    "model": {"tau": 4, "gamma": 1, "step": 0.25},
}


def render(tmp_path, name, field, **view):
    scene = dict(VIEW, field=field, **view)
    scene_file = tmp_path / f"{name}.json"
    scene_file.write_text(json.dumps(scene))
    out = tmp_path / f"{name}.exr"
    run_cli("render", scene_file, "-o", out, "-q")
    return fieldray.open_image(out)


def expect_same_render(a, b):
    for c in CHANNELS:
        x, y = np.asarray(a[c]), np.asarray(b[c])
        assert np.isfinite(x).all()
        scale = max(1e-6, float(np.abs(y).max()))
        assert np.abs(x - y).max() <= 2e-4 * scale, c
    assert np.asarray(a["A"]).max() > 0.1  # the camera sees the field


def raw_field(path, a, spacing, origin, lo=0.0, hi=1.6):
    return {"type": "raw", "file": str(path), "dims": list(a.shape), "dtype": "float32",
            "spacing": list(spacing), "origin": list(origin), "range": [lo, hi]}


# The file's map: i → +y·2, j → −x·1.5, k → +z·3 (a rotation with a flip), origin o.
ORIGIN = np.array([10.0, -4.0, 7.0])
AFFINE = np.array([[0, -1.5, 0, ORIGIN[0]],
                   [2.0, 0, 0, ORIGIN[1]],
                   [0, 0, 3.0, ORIGIN[2]],
                   [0, 0, 0, 1]])


def twin_of(a):
    """The same samples on a lattice along world x, y, z: twin[p, q, r] = a[q, ny−1−p, r]."""
    ny = a.shape[1]
    twin = a.transpose(1, 0, 2)[::-1, :, :]
    origin = ORIGIN - np.array([1.5 * (ny - 1), 0, 0])
    return twin, (1.5, 2.0, 3.0), origin


@pytest.mark.parametrize("form", ["sform", "qform"])
@pytest.mark.parametrize("suffix", [".nii", ".nii.gz"])
def test_nifti_geometry_and_scaling_match_a_raw_twin(tmp_path, form, suffix):
    a = volume()
    # Stored as int16 with scl_slope/scl_inter: the physical values are a (to 1/20000).
    stored = np.round((a - 0.1) * 20000).astype(np.int16)
    physical = stored.astype(np.float64) / 20000 + 0.1
    image = nibabel.Nifti1Image(stored, None)
    if form == "sform":
        image.set_sform(AFFINE, code=1)
        image.set_qform(np.diag([9.0, 9, 9, 1]), code=0)  # ignored: the sform wins
    else:
        image.set_qform(AFFINE, code=1)
        image.set_sform(np.eye(4), code=0)
    image.header.set_slope_inter(1 / 20000, 0.1)
    nii = tmp_path / f"a{suffix}"
    nibabel.save(image, str(nii))
    twin, spacing, origin = twin_of(physical)
    write_raw(tmp_path / "twin.raw", twin)
    got = render(tmp_path, "nifti", {"type": "nifti", "file": str(nii), "range": [0, 1.6]})
    want = render(tmp_path, "twin", raw_field(tmp_path / "twin.raw", twin, spacing, origin))
    expect_same_render(got, want)


def test_nifti2_reads_like_nifti1(tmp_path):
    a = volume().astype(np.float32)
    one = nibabel.Nifti1Image(a, AFFINE)
    two = nibabel.Nifti2Image(a, AFFINE)
    nibabel.save(one, str(tmp_path / "one.nii"))
    nibabel.save(two, str(tmp_path / "two.nii"))
    got = render(tmp_path, "two", {"type": "auto", "file": str(tmp_path / "two.nii"),
                                   "range": [0, 1.6]})
    want = render(tmp_path, "one", {"type": "auto", "file": str(tmp_path / "one.nii"),
                                    "range": [0, 1.6]})
    expect_same_render(got, want)
    info = run_cli("info", tmp_path / "two.nii").stdout
    assert "RAS" in info and "12 x 10 x 8" in info, info


def test_metaimage_transform_matrix_is_its_axes_directions(tmp_path):
    """ITK's MetaImage: TransformMatrix's first three numbers are where i points."""
    a = volume()
    write_raw(tmp_path / "a.raw", a)
    nx, ny, nz = a.shape
    (tmp_path / "a.mhd").write_text(
        "ObjectType = Image\nNDims = 3\n"
        "TransformMatrix = 0 1 0 -1 0 0 0 0 1\n"
        f"Offset = {ORIGIN[0]} {ORIGIN[1]} {ORIGIN[2]}\nCenterOfRotation = 0 0 0\n"
        "AnatomicalOrientation = RAI\n"
        f"ElementSpacing = 2 1.5 3\nDimSize = {nx} {ny} {nz}\nElementType = MET_FLOAT\n"
        "ElementDataFile = a.raw\n")
    twin, spacing, origin = twin_of(a)
    write_raw(tmp_path / "twin.raw", twin)
    got = render(tmp_path, "mhd", {"type": "mhd", "file": str(tmp_path / "a.mhd"),
                                   "range": [0, 1.6]})
    want = render(tmp_path, "twin", raw_field(tmp_path / "twin.raw", twin, spacing, origin))
    expect_same_render(got, want)
    # The identity matrix renders differently: the header is not ignored.
    (tmp_path / "b.mhd").write_text(
        (tmp_path / "a.mhd").read_text().replace("0 1 0 -1 0 0 0 0 1", "1 0 0 0 1 0 0 0 1"))
    other = render(tmp_path, "identity", {"type": "mhd", "file": str(tmp_path / "b.mhd"),
                                          "range": [0, 1.6]})
    assert np.abs(np.asarray(other["I"]) - np.asarray(want["I"])).max() > 1e-2


def write_dicom_series(folder, a, row_dir, col_dir, spacing, origin, slope=1.0, inter=0.0,
                       order=None, series_uid="1.2.826.0.1.3680043.8.498.1"):
    """One CT slice per k: stored uint16 values (a − inter) / slope, in `order` of file names
    and instance numbers (neither is the geometric order)."""
    from pydicom.dataset import Dataset, FileDataset, FileMetaDataset
    from pydicom.uid import ExplicitVRLittleEndian, generate_uid

    folder.mkdir(exist_ok=True)
    nx, ny, nz = a.shape
    normal = np.cross(row_dir, col_dir)
    order = order or list(range(nz))
    for n, k in enumerate(order):
        meta = FileMetaDataset()
        meta.MediaStorageSOPClassUID = "1.2.840.10008.5.1.4.1.1.2"
        meta.MediaStorageSOPInstanceUID = generate_uid()
        meta.TransferSyntaxUID = ExplicitVRLittleEndian
        ds = FileDataset(str(folder / f"s{n:03d}"), {}, file_meta=meta, preamble=b"\0" * 128)
        ds.is_little_endian, ds.is_implicit_VR = True, False
        ds.SOPClassUID = meta.MediaStorageSOPClassUID
        ds.SOPInstanceUID = meta.MediaStorageSOPInstanceUID
        ds.Modality = "CT"
        ds.SeriesInstanceUID = series_uid
        ds.StudyInstanceUID = "1.2.826.0.1.3680043.8.498.2"
        ds.SeriesNumber = 3
        ds.InstanceNumber = n + 1
        position = np.asarray(origin) + k * spacing[2] * normal
        ds.ImagePositionPatient = [f"{v:.6f}" for v in position]
        ds.ImageOrientationPatient = [f"{v:.6f}" for v in (*row_dir, *col_dir)]
        ds.PixelSpacing = [f"{spacing[1]:.6f}", f"{spacing[0]:.6f}"]  # row spacing \ column
        ds.SliceThickness = f"{spacing[2]:.6f}"
        ds.Rows, ds.Columns = ny, nx
        ds.SamplesPerPixel = 1
        ds.PhotometricInterpretation = "MONOCHROME2"
        ds.BitsAllocated, ds.BitsStored, ds.HighBit, ds.PixelRepresentation = 16, 16, 15, 0
        ds.RescaleSlope, ds.RescaleIntercept = f"{slope:g}", f"{inter:g}"
        stored = np.round((a[:, :, k] - inter) / slope).astype(np.uint16)
        ds.PixelData = stored.T.copy().tobytes()  # rows of nx columns
        ds.save_as(str(folder / f"s{n:03d}"), write_like_original=False)


def test_dicom_series_sorted_by_position_matches_a_raw_twin(tmp_path):
    a = volume()
    # Rows run along −x, columns along +y: i → −x·1.5, j → +y·2, slices along −z (normal).
    row_dir, col_dir = np.array([-1.0, 0, 0]), np.array([0, 1.0, 0])
    spacing = (1.5, 2.0, 3.0)
    nx, ny, nz = a.shape
    values = np.round(a * 20000) / 20000  # what uint16 with slope 1/20000 can hold
    write_dicom_series(tmp_path / "ct", values, row_dir, col_dir, spacing, ORIGIN,
                       slope=1 / 20000, order=[3, 0, 7, 5, 1, 6, 2, 4])
    # World: x = ox − 1.5 i, y = oy + 2 j, z = oz − 3 k; the twin runs along +x, +y, +z.
    twin = values[::-1, :, ::-1]
    origin = ORIGIN - np.array([1.5 * (nx - 1), 0, 3.0 * (nz - 1)])
    write_raw(tmp_path / "twin.raw", twin)
    want = render(tmp_path, "twin", raw_field(tmp_path / "twin.raw", twin, spacing, origin))
    for file in (tmp_path / "ct", tmp_path / "ct" / "s005"):  # the folder, or any one file
        got = render(tmp_path, "dicom", {"type": "dicom", "file": str(file), "range": [0, 1.6]})
        expect_same_render(got, want)
    info = run_cli("info", tmp_path / "ct").stdout
    assert "LPS" in info and "12 x 10 x 8" in info, info


def test_a_folder_of_two_series_names_both_and_series_picks_one(tmp_path):
    a = volume()
    kwargs = dict(row_dir=np.array([1.0, 0, 0]), col_dir=np.array([0, 1.0, 0]),
                  spacing=(1, 1, 1), origin=(0, 0, 0), slope=1 / 1000)
    write_dicom_series(tmp_path / "mix", np.round(a * 1000) / 1000, **kwargs)
    for f in (tmp_path / "mix").iterdir():
        f.rename(f.with_name("a" + f.name))
    write_dicom_series(tmp_path / "mix", np.round(a * 500) / 1000, series_uid="1.2.3.4", **kwargs)
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    scene = tmp_path / "mix.json"
    scene.write_text(json.dumps(dict(VIEW, field={"type": "dicom", "file": str(tmp_path / "mix")})))
    done = subprocess.run([BINARY, "render", scene, "-o", tmp_path / "x.png", "-q"],
                          capture_output=True, text=True, timeout=60, env=env)
    assert done.returncode == 2
    assert "field.series" in done.stderr and "1.2.3.4" in done.stderr, done.stderr
    assert done.stderr.count("\n") == 1
    picked = render(tmp_path, "picked", {"type": "dicom", "file": str(tmp_path / "mix"),
                                         "series": "1.2.3.4", "range": [0, 1.6]})
    # The same as naming one file of that series, and not the other series.
    expect_same_render(picked, render(tmp_path, "one", {"type": "dicom", "range": [0, 1.6],
                                                        "file": str(tmp_path / "mix" / "s003")}))
    half = run_cli("info", tmp_path / "mix" / "s003").stdout
    whole = run_cli("info", tmp_path / "mix" / "as003").stdout
    top = lambda text: float(text.split("value range")[1].split()[1])
    assert abs(top(half) - 0.5 * top(whole)) < 2e-3, (half, whole)


# Anatomical markers: one bright marker in a faint body that fills the box, at the patient's
# left or at the top of the head. Seen from the front with superior up, as a person facing you,
# the left marker is on the image's right and the superior one in its upper half. The looks
# frame the extent (camera.frame), so the image's centre is the box's.
def body_with_marker(where, n=24):
    """In patient axes: a[l, p, s] with l towards the patient's left, p posterior, s superior."""
    l, p, s = np.meshgrid(*(np.arange(n),) * 3, indexing="ij")
    centre = {"left": (0.85 * n, n / 2, n / 2), "superior": (n / 2, n / 2, 0.85 * n),
              "anterior": (n / 2, 0.15 * n, n / 2)}[where]
    return 0.05 + np.exp(-((l - centre[0]) ** 2 + (p - centre[1]) ** 2 + (s - centre[2]) ** 2) / 4)


def marker_position(props):
    """Where the marker shows (x right, y down, in [0, 1]): the pixel of the largest peak."""
    m = np.asarray(props["M"])
    y, x = np.unravel_index(np.argmax(m), m.shape)
    return (x + 0.5) / m.shape[1], (y + 0.5) / m.shape[0]


def quick_look(tmp_path, data_file, *extra):
    out = tmp_path / (Path(data_file).name.split(".")[0] + "-look.exr")
    run_cli("render", data_file, "-o", out, "-q", "--size", "48x48",
            "--set", 'camera.frame="extent"', *extra)
    return fieldray.open_image(out)


def expect_seen_from_the_front(look_at):
    """look_at(where, *options) renders the quick look of a file with that marker."""
    x, y = marker_position(look_at("left"))
    assert x > 0.6 and abs(y - 0.5) < 0.1, f"the patient's left shows at ({x:.2f}, {y:.2f})"
    x, y = marker_position(look_at("superior"))
    assert y < 0.4 and abs(x - 0.5) < 0.1, f"the patient's top shows at ({x:.2f}, {y:.2f})"


def test_quick_look_of_a_nifti_faces_the_patient(tmp_path):
    # RAS+ with the voxel axes stored reversed on x and y: i runs towards the patient's right
    # (+x), j anterior (+y), k superior, so l = n−1−i and p = n−1−j.
    def look_at(where, *extra):
        a = body_with_marker(where)
        image = nibabel.Nifti1Image(a[::-1, ::-1, :].astype(np.float32),
                                    np.diag([1.0, 1, 1, 1]) + np.array([[0, 0, 0, -12]] * 3 + [[0] * 4]))
        nibabel.save(image, str(tmp_path / f"{where}.nii.gz"))
        return quick_look(tmp_path, tmp_path / f"{where}.nii.gz", *extra)
    expect_seen_from_the_front(look_at)


def test_quick_look_of_a_dicom_series_faces_the_patient(tmp_path):
    # Axial slices: rows along +x (L), columns along +y (P), slices along +z (S), written
    # from the top down.
    def look_at(where, *extra):
        a = body_with_marker(where)
        write_dicom_series(tmp_path / where, np.round(a * 1000) / 1000, np.array([1.0, 0, 0]),
                           np.array([0, 1.0, 0]), (1, 1, 1), (-12, -12, -12), slope=1 / 1000,
                           order=list(range(a.shape[2]))[::-1])
        return quick_look(tmp_path, tmp_path / where, *extra)
    expect_seen_from_the_front(look_at)


def test_quick_look_of_an_lps_nrrd_faces_the_patient_and_names_its_views(tmp_path):
    # Sagittal storage: i anterior (−y in LPS), j superior, k left: stored[i, j, k] =
    # a[l=k, p=n−1−i, s=j].
    def look_at(where, *extra):
        a = body_with_marker(where)
        n = a.shape[0]
        write_raw(tmp_path / f"{where}.raw", a.transpose(1, 2, 0)[::-1, :, :])
        (tmp_path / f"{where}.nhdr").write_text(
            "NRRD0004\ndimension: 3\ntype: float\nendian: little\nencoding: raw\n"
            f"sizes: {n} {n} {n}\nspace: left-posterior-superior\n"
            "space directions: (0,-1,0) (0,0,1) (1,0,0)\nspace origin: (0,0,0)\n"
            f"data file: {where}.raw\n")
        return quick_look(tmp_path, tmp_path / f"{where}.nhdr", *extra)
    expect_seen_from_the_front(look_at)
    # From the patient's left the left marker faces the camera, at the centre.
    x, y = marker_position(look_at("left", "--view", "left"))
    assert abs(x - 0.5) < 0.1 and abs(y - 0.5) < 0.1
    # From the patient's left with superior up, the face (anterior) is on the image's left.
    x, y = marker_position(look_at("anterior", "--view", "left"))
    assert x < 0.4 and abs(y - 0.5) < 0.1
    # From above (superior) with the nose up, the patient's left is on the image's left; from
    # below (inferior, the radiological axial view) on its right.
    x, y = marker_position(look_at("left", "--view", "superior"))
    assert x < 0.4 and abs(y - 0.5) < 0.1
    x, y = marker_position(look_at("left", "--view", "inferior"))
    assert x > 0.6 and abs(y - 0.5) < 0.1
    x, y = marker_position(look_at("anterior", "--view", "superior"))
    assert y < 0.4 and abs(x - 0.5) < 0.1
    # The anatomical names need a patient frame.
    (tmp_path / "plain.nhdr").write_text(
        (tmp_path / "left.nhdr").read_text().replace("space: left-posterior-superior\n", "")
        .replace("space directions: (0,-1,0) (0,0,1) (1,0,0)\nspace origin: (0,0,0)\n", ""))
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    done = subprocess.run([BINARY, "render", tmp_path / "plain.nhdr", "-o", tmp_path / "p.png",
                           "-q", "--view", "anterior"], capture_output=True, text=True,
                          timeout=60, env=env)
    assert done.returncode == 2 and "camera.view" in done.stderr and "LPS or RAS" in done.stderr


def metadata_of(exr):
    """`fieldray info` of a property image: its metadata lines as key → value."""
    text = run_cli("info", exr).stdout
    out = {}
    for line in text.splitlines():
        parts = line.split(None, 1)
        if parts and parts[0].startswith("fieldray:"):
            out[parts[0]] = parts[1].strip() if len(parts) > 1 else ""
    return out


def test_names_and_units_travel_to_the_metadata_and_the_legend(tmp_path):
    a = volume()
    write_raw(tmp_path / "p.raw", a)
    nx, ny, nz = a.shape
    (tmp_path / "p.nhdr").write_text(
        "NRRD0004\ndimension: 3\ntype: float\nendian: little\nencoding: raw\n"
        f"sizes: {nx} {ny} {nz}\ncontent: pore pressure\nsample units: MPa\n"
        "data file: p.raw\n")
    props = render(tmp_path, "named", {"type": "nrrd", "file": str(tmp_path / "p.nhdr")},
                   color={"hue": "M", "value": "I", "legend": True})
    meta = metadata_of(tmp_path / "named.exr")
    assert meta.get("fieldray:field_name") == "pore pressure", meta
    assert meta.get("fieldray:field_units") == "MPa", meta
    assert meta.get("fieldray:frame") == "y-up", meta
    # A CT series' values are Hounsfield units; its frame is LPS.
    write_dicom_series(tmp_path / "ct", np.round(a * 1000) / 1000, np.array([1.0, 0, 0]),
                       np.array([0, 1.0, 0]), (1, 1, 1), (0, 0, 0), slope=1 / 1000)
    render(tmp_path, "ct", {"type": "dicom", "file": str(tmp_path / "ct")})
    meta = metadata_of(tmp_path / "ct.exr")
    assert meta.get("fieldray:field_units") == "HU" and meta.get("fieldray:frame") == "LPS", meta


def test_convert_keeps_the_geometry_and_the_frame(tmp_path):
    """A NIfTI converted to a VDB renders like its source and is seen in its source's frame."""
    a = volume().astype(np.float32)
    nibabel.save(nibabel.Nifti1Image(a, AFFINE), str(tmp_path / "a.nii"))
    run_cli("convert", tmp_path / "a.nii", tmp_path / "a.vdb")
    got = render(tmp_path, "vdb", {"type": "vdb", "file": str(tmp_path / "a.vdb"), "range": [0, 1.6]})
    want = render(tmp_path, "nii", {"type": "nifti", "file": str(tmp_path / "a.nii"), "range": [0, 1.6]})
    expect_same_render(got, want)
    assert "frame         RAS" in run_cli("info", tmp_path / "a.vdb").stdout
