#!/usr/bin/env python3
"""Seed corpora for the fuzz targets (README "Fuzzing"): small files of every format written
here, plus the real data sets of ../shared/data that are small enough to mutate quickly, and
property images and VDBs made by the fieldray binary itself.

usage: make_corpus.py FIELDRAY_BINARY SHARED_DATA_DIR SCENES_DIR OUT_DIR
"""
import base64
import os
import shutil
import struct
import subprocess
import sys
import zlib

fieldray, shared, scenes, out = sys.argv[1:5]
N = 4  # the generated lattices are N³
values = [0.1 * ((i * 7 + 3) % 11) for i in range(N ** 3)]
floats = struct.pack("<%df" % len(values), *values)


def put(target, name, data):
    folder = os.path.join(out, target)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def real(target, relative):
    path = os.path.join(shared, relative)
    if os.path.exists(path):
        os.makedirs(os.path.join(out, target), exist_ok=True)
        shutil.copy(path, os.path.join(out, target, os.path.basename(path)))


# NRRD with the samples attached (raw and gzip), MetaImage with LOCAL data.
nrrd = "NRRD0004\ntype: float\ndimension: 3\nsizes: %d %d %d\nspacings: 1 1 2\nendian: little\n" % (N, N, N)
put("nrrd", "raw.nrrd", nrrd.encode() + b"encoding: raw\n\n" + floats)
put("nrrd", "gzip.nrrd", nrrd.encode() + b"encoding: gzip\n\n" + zlib.compress(floats))
mha = "NDims = 3\nDimSize = %d %d %d\nElementSpacing = 1 1 1\nElementType = MET_FLOAT\n" % (N, N, N)
put("mha", "raw.mha", mha.encode() + b"ElementDataFile = LOCAL\n" + floats)
put("mha", "zlib.mha", mha.encode() + b"CompressedData = True\nElementDataFile = LOCAL\n" + zlib.compress(floats))
uchar = bytes(int(v * 20) for v in values)
put("mha", "uchar.mha", mha.replace("MET_FLOAT", "MET_UCHAR").encode() + b"ElementDataFile = LOCAL\n" + uchar)

# Legacy VTK: a structured-points grid (ASCII and binary) and an unstructured tet mesh.
head = "# vtk DataFile Version 3.0\nfuzz\n%s\nDATASET STRUCTURED_POINTS\nDIMENSIONS %d %d %d\nORIGIN 0 0 0\nSPACING 1 1 1\nPOINT_DATA %d\n"
text = " ".join("%g" % v for v in values)
put("vtk_grid", "ascii.vtk", head % ("ASCII", N, N, N, N ** 3) + "SCALARS density float 1\nLOOKUP_TABLE default\n" + text + "\n")
put("vtk_grid", "field.vtk", head % ("ASCII", N, N, N, N ** 3) + "FIELD fields 2\na 1 %d float\n%s\nb 1 %d float\n%s\n" % (N ** 3, text, N ** 3, text))
put("vtk_grid", "binary.vtk", (head % ("BINARY", N, N, N, N ** 3) + "SCALARS density float 1\nLOOKUP_TABLE default\n").encode()
    + struct.pack(">%df" % len(values), *values) + b"\n")
real("vtk_grid", "dense/ironProt.vtk")

points = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)]
tets = [(0, 1, 2, 3), (1, 2, 3, 4)]
mesh = "# vtk DataFile Version 3.0\nfuzz\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS %d double\n" % len(points)
mesh += "\n".join("%g %g %g" % p for p in points) + "\nCELLS %d %d\n" % (len(tets), 5 * len(tets))
mesh += "\n".join("4 %d %d %d %d" % t for t in tets) + "\nCELL_TYPES %d\n10\n10\n" % len(tets)
mesh += "POINT_DATA %d\nSCALARS v double 1\nLOOKUP_TABLE default\n0 1 2 3 4\n" % len(points)
put("vtk_mesh", "tets.vtk", mesh)
real("vtk_mesh", "fem/post.vtk")

# VTK XML: an image (ASCII, base64 and zlib-compressed) and an unstructured grid.
def data_array(name, kind, numbers, fmt, components=1):
    tag = '<DataArray type="%s" Name="%s" NumberOfComponents="%d" format="%s">' % (kind, name, components, "ascii" if fmt == "ascii" else "binary")
    code = {"Float32": "f", "Float64": "d", "Int64": "q", "UInt8": "B"}[kind]
    raw = struct.pack("<%d%s" % (len(numbers), code), *numbers)
    if fmt == "ascii":
        body = " ".join(str(x) for x in numbers)
    elif fmt == "base64":
        body = base64.b64encode(struct.pack("<I", len(raw)) + raw).decode()
    else:
        z = zlib.compress(raw)
        body = base64.b64encode(struct.pack("<IIII", 1, len(raw), len(raw), len(z))).decode() + base64.b64encode(z).decode()
    return tag + body + "</DataArray>\n"


for fmt in ("ascii", "base64", "zlib"):
    comp = ' compressor="vtkZLibDataCompressor"' if fmt == "zlib" else ""
    vti = '<?xml version="1.0"?>\n<VTKFile type="ImageData" version="0.1" byte_order="LittleEndian" header_type="UInt32"%s>\n' % comp
    vti += '<ImageData WholeExtent="0 %d 0 %d 0 %d" Origin="0 0 0" Spacing="1 1 1">\n<Piece Extent="0 %d 0 %d 0 %d">\n<PointData>\n' % ((N - 1,) * 6)
    vti += data_array("density", "Float32", values, fmt) + "</PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n"
    put("vti", fmt + ".vti", vti)
    vtu = '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian" header_type="UInt32"%s>\n' % comp
    vtu += '<UnstructuredGrid>\n<Piece NumberOfPoints="%d" NumberOfCells="%d">\n' % (len(points), len(tets))
    vtu += "<Points>" + data_array("Points", "Float64", [c for p in points for c in p], fmt, 3) + "</Points>\n<Cells>"
    vtu += data_array("connectivity", "Int64", [i for t in tets for i in t], fmt)
    vtu += data_array("offsets", "Int64", [4, 8], fmt) + data_array("types", "UInt8", [10, 10], fmt) + "</Cells>\n"
    vtu += "<PointData>" + data_array("v", "Float64", [0, 1, 2, 3, 4], fmt) + "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n"
    put("vtu", fmt + ".vtu", vtu)
# Found by fuzz_vtu under UBSan: a cell offset of 8.9e27 before a decrease was converted to
# int64 before the offsets were checked.
put("vtu", "huge-offset.vtu", base64.b64decode(
    "dHlwZT0iVW5zdHJ1Y3R1cmVkR3JpZCIgdmVyc2lvbj0iMC4xIiBieXRlX29yZGWkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKQ8P3htbCB2ZXJzaW9uPSIxLjAiPz4KPFZUS0ZpbGUgdHlwZT0iVW5zdHJ1Y3R1cmVkR3JpZCIgdmVyc2lvbj0iMC4xIiBieXRlX29yZGWkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkpKSkcj0iTGl0dGxlRW5kaWFuIiBoZWFkZXJfdHlwZT0iVUludDMyIj4KPFVuc3RydWN0dXJlZEdyaWQ+CjxQaWVjZSBOdW1iZXJPZlBvaW50cz0iNCIgTnVtYmVyT2ZDZWxscz0iMiI+CjxQb2ludHM+PERhdGFBcnJheSB0eXBlPSJGbG9hdDY0IiBOYW1lPSJ3UG9pbnRzIiBOdW1iZXJPZkNvbXBvbmVudHM9IjMiIGZvcm1hdD0iYXNjaWkiPjAgMCAwIDEgMCAwIDAgMSAwIDAgMCAxIDEgMSAxPC9EYXRhQXJyYXk+CjwvUG9pbnRzPgo8Q2VsbHM+PERhdGFBcnJheSB0eXBlPSJJbnQ2NCIgTmFtZT0iY29ubmVjdGl2aXR5IiBOdW1iZXJPZkNvbXBvbmVudHM9IjEiIGZvcm1hdD0iYXNjaWkiPjAgMSAyIDMgMSAyIDMgNDwvRGF0YUFycmF5Pgo8RGF0YUFycmF5IHR5cGU9IkludDY0IiBOYW1lPSJvZmZzZXRzIiBOdW1iZXJPZkNvbXBvbmVudHM9IjEiIGZvcm1hdC52dHU9ImFzY2lpIj44ODg4ODg4ODg4ODg4ODg4ODg4ODg4ODg4ODg0IDg8L0RhdGFBcnJheT4KPERhdGFBcnJheSB0eXBlPSJVSW50OCIgTmFtZT0idHlwZXMiIE51bWJlck9mQ29tcG9uZW50cz0iMSIgZm9ybWF0PSJhc2NpaSI+MTAgMTA8L0RhdGFBcnJheT4KPC9DZWxscz4KPFBvaW50RGF0YT48RGF0YUFycmF5IHR5cGU9IkZsb2F0NjQiIE5hbWU9InYiIE51bWZDb21wb25lbnRzPSIxIiBmb3JtYXQ9ImFzY2lpIj4wIDEgMiAzIDQ8L0RhdGFBcnJheT4KPC9Qb2ludERhdGE+CjwvUGllY2U+CjwvVW5zdHJ1Y3R1cmVkR3JpZD4KPC9WVEtGaWxlPgo="))

# Gmsh 2.2 and 4.1, ASCII.
nodes22 = "\n".join("%d %g %g %g" % ((i + 1,) + p) for i, p in enumerate(points))
elems22 = "\n".join("%d 4 2 0 1 %d %d %d %d" % ((c + 1,) + tuple(i + 1 for i in t)) for c, t in enumerate(tets))
data = "$NodeData\n1\n\"v\"\n1\n0.0\n3\n0\n1\n%d\n" % len(points) + "\n".join("%d %d" % (i + 1, i) for i in range(len(points))) + "\n$EndNodeData\n"
put("msh", "v22.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%d\n%s\n$EndNodes\n$Elements\n%d\n%s\n$EndElements\n%s"
    % (len(points), nodes22, len(tets), elems22, data))
nodes41 = "1 %d 1 %d\n3 1 0 %d\n" % (len(points), len(points), len(points)) + "\n".join(str(i + 1) for i in range(len(points))) + "\n"
nodes41 += "\n".join("%g %g %g" % p for p in points)
elems41 = "1 %d 1 %d\n3 1 4 %d\n" % (len(tets), len(tets), len(tets)) + "\n".join("%d %d %d %d %d" % ((c + 1,) + tuple(i + 1 for i in t)) for c, t in enumerate(tets))
put("msh", "v41.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n%s\n$EndNodes\n$Elements\n%s\n$EndElements\n%s" % (nodes41, elems41, data))

# SEG-Y: a 3 × 2 cube of 4-sample IEEE-float traces (as tests/support/segy_util.h writes one,
# so the target has a seed without ../shared), and the two real cubes (small enough).
segy = bytearray(b" " * 3200 + bytes(400))
struct.pack_into(">H", segy, 3200 + 16, 4000)  # sample interval (µs)
struct.pack_into(">H", segy, 3200 + 20, N)  # samples per trace
struct.pack_into(">H", segy, 3200 + 24, 5)  # format 5: IEEE float
for il in range(3):
    for xl in range(2):
        trace = bytearray(240)
        struct.pack_into(">h", trace, 70, -10)  # coordinate scalar: divide by 10
        struct.pack_into(">H", trace, 114, N)
        struct.pack_into(">iiii", trace, 180, 1000 * il, 250 * xl, 100 + il, 500 + xl)
        segy += trace + struct.pack(">%df" % N, *values[N * (2 * il + xl):N * (2 * il + xl + 1)])
put("sgy", "cube.sgy", bytes(segy))
real("sgy", "seismic/f3.sgy")
real("sgy", "seismic/f3_Format5msb_ieeefloat.sgy")

# Bounding meshes: a unit cube as OBJ, ASCII and binary PLY and STL, and the real cow.
corners = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
tris = [t for q in quads for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]
put("obj", "cube.obj", "".join("v %d %d %d\n" % c for c in corners) + "".join("f %d %d %d %d\n" % tuple(i + 1 for i in q) for q in quads))
real("obj", "meshes/spot.obj")
ply = "ply\nformat %s 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n"
put("ply", "ascii.ply", ply % "ascii" + "".join("%d %d %d\n" % c for c in corners) + "".join("3 %d %d %d\n" % t for t in tris))
put("ply", "binary.ply", (ply % "binary_little_endian").encode() + b"".join(struct.pack("<3f", *c) for c in corners)
    + b"".join(struct.pack("<B3i", 3, *t) for t in tris))
stl = "solid cube\n" + "".join("facet normal 0 0 0\nouter loop\n" + "".join("vertex %d %d %d\n" % corners[i] for i in t) + "endloop\nendfacet\n" for t in tris) + "endsolid cube\n"
put("stl", "ascii.stl", stl)
put("stl", "binary.stl", b"\0" * 80 + struct.pack("<I", len(tris)) + b"".join(struct.pack("<12fH", 0, 0, 0, *[float(x) for i in t for x in corners[i]], 0) for t in tris))

# Scenes: every bundled one, and a few with overrides on their last line.
for name in sorted(os.listdir(scenes)):
    if name.endswith(".json"):
        put("scene", name, open(os.path.join(scenes, name), "rb").read())
charges = '{"field": {"type": "charges", "charges": [{"position": [0, 0, 0], "charge": 1}]}, "mode": "%s"}'
put("scene", "set.json", charges % "emitter" + '\n--set camera.view="iso"')
put("scene", "threshold.json", charges % "threshold" + '\n--set threshold.value=0.5')
put("scene", "xray.json", charges % "xray")
# Attributes (an analytic field of its own on the same rays) driving the hue.
put("scene", "attributes.json", '{"field": {"type": "charges", "charges": [{"position": [0, 0, 0]}], '
    '"attributes": {"q": {"type": "charges", "charges": [{"position": [0.5, 0, 0], "charge": -1}]}}}, '
    '"color": {"hue": "q.peak", "value": "q.mean"}}')

# Viewer requests: Host, Origin ("-": none), token, "METHOD PATH", then the body.
token = "0123456789abcdef0123456789abcdef"
for i, (path, body) in enumerate([
        ("/api/render", '{"patch": {"camera": {"view": "iso"}, "model": {"tau": 3}}}'),
        ("/api/render", '{"patch": {"mode": "threshold", "threshold": {"value": 0.4}}}'),
        ("/api/render", '{"patch": {"lights": [{"direction": [1, 1, 0]}], "field": {"range": [0, 2]}}}'),
        ("/api/export", '{"patch": {"color": {"map": "magma"}, "clip": [{"point": [0, 0, 0], "normal": [1, 0, 0]}]}}'),
        ("/api/render", '{"patch": {"camera": {"projection": "orthographic", "eye": [0, 0, 3], "height": 2}}}')]):
    put("viewer", f"request{i}.txt", f"127.0.0.1:8765\n-\n{token}\nPOST {path}\n{body}".encode())
put("viewer", "info.txt", f"localhost:8765\nhttp://localhost:8765\n{token}\nGET /api/info\n".encode())

# Edits of a parsed scene (fuzz_desc.cpp): an operation byte, then its numbers, each a flag
# byte (even: a small number (b − 128)/16 follows; odd: 8 bytes of a double).
def small(v):
    return bytes([0, int(round(v * 16)) + 128])
put("desc", "base.bin", b"")
put("desc", "threshold.bin", bytes([15, 1, 16, 0]) + small(0.5) + small(0) + small(1))
put("desc", "light.bin", bytes([13]) + small(0.6) + small(0) + small(0.8) + small(1))
put("desc", "orthographic.bin", bytes([8, 1]) + small(2) + bytes([7]) + small(2))
put("desc", "slice.bin", bytes([15, 2, 17, 3]) + small(0.5) + small(0) * 3 + small(1) * 3 + small(1))
# Found by fuzz_desc: field.range [-0.9375, 4.46e43] leaves a denormal A, covered on one
# thread and empty on a worker that flushes denormals (the automatic look took a percentile of
# nothing).
put("desc", "denormal-coverage.bin", base64.b64decode("csFycnJyP3JycnJycnJxJ0k="))
put("desc", "colour.bin", bytes([20, 0, 1]) + small(0.1) + small(0.9) + bytes([0, 21, 2]) + small(0.5) + small(0) + small(1))

# Real VDBs, a small one from `fieldray convert`, and property images from `fieldray render`.
real("vdb", "vdb/sphere.vdb")
real("vdb", "vdb/smoke.vdb")
work = os.path.join(out, ".work")
os.makedirs(work, exist_ok=True)
with open(os.path.join(work, "c.raw"), "wb") as f:
    f.write(floats)
with open(os.path.join(work, "c.json"), "w") as f:
    f.write('{"field": {"type": "raw", "file": "c.raw", "dims": [%d, %d, %d], "dtype": "float32"}}' % (N, N, N))
os.makedirs(os.path.join(out, "vdb"), exist_ok=True)
os.makedirs(os.path.join(out, "exr"), exist_ok=True)
subprocess.run([fieldray, "convert", os.path.join(work, "c.json"), os.path.join(out, "vdb", "small.vdb")], check=True)
for mode, extra in (("emitter", []), ("threshold", ["--set", "threshold.value=0.5"])):
    subprocess.run([fieldray, "render", os.path.join(work, "c.json"), "-q", "--size", "8x8", "--set", "mode=" + mode,
                    *extra, "-o", os.path.join(out, "exr", mode + ".exr")], check=True)
# A regression seed: the emitter image with its data window made 300000 x 1 (the pixels no
# longer match it). Asked for floats, OpenImageIO once allocated 256 such scanlines (2.3 GiB)
# before reading any; fieldray now reads the file's own pixel types.
with open(os.path.join(out, "exr", "emitter.exr"), "rb") as f:
    exr = bytearray(f.read())
window = exr.index(b"dataWindow\0box2i\0") + len(b"dataWindow\0box2i\0") + 4
exr[window:window + 16] = struct.pack("<4i", 0, 0, 299999, 0)
put("exr", "wide-short.exr", bytes(exr))
shutil.rmtree(work)
