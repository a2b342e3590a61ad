"""fieldray from Python: Sabella's varying-density emitter for 3-D scalar fields.

A :class:`Scene` is loaded once and rendered any number of times; each render returns
:class:`Properties`, the per-pixel ray properties (peak M, its distance D, intensity I,
centroid C, opacity A, or the channels of the threshold and slice modes) as numpy arrays,
with the colour image the scene's ``color`` block maps them to.

    >>> import numpy as np, fieldray
    >>> x, y, z = np.mgrid[-1:1:32j, -1:1:32j, -1:1:32j]
    >>> scene = fieldray.Scene.from_array(np.exp(-4 * (x*x + y*y + z*z)), axes="xyz",
    ...                                   image={"width": 64, "height": 64})
    >>> props = scene.render(model={"tau": 2})
    >>> round(float(props.M.max()), 2), props.colorize(hue={"property": "D"}).shape
    (1.0, (64, 64, 3))

Scenes use the JSON format of ``fieldray render`` (see the README), as a dict or a file, and
raise ``ValueError`` (``FileNotFoundError`` for a missing file) with the command line's
message, which names the file and the JSON path. Rendering releases the GIL; its threads are
TBB's, so renders from several Python threads run side by side.
"""

from __future__ import annotations

import json
import os
import warnings
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

from . import _core

__all__ = ["Scene", "Properties", "open_image"]
__version__ = _core.__version__

PathLike = Union[str, "os.PathLike[str]"]


def _to_json(value: Any) -> str:
    """JSON text of a scene value; numpy scalars and arrays become numbers and lists."""

    def plain(o: Any) -> Any:
        if hasattr(o, "tolist"):
            return o.tolist()
        if isinstance(o, os.PathLike):
            return os.fspath(o)
        raise TypeError(f"{type(o).__name__} is not a scene value")

    return json.dumps(value, default=plain, allow_nan=False)


def _attributes(attributes: Optional[Dict[str, Any]]) -> Dict[str, Any]:
    """Attribute arrays by name, in name order (the order a scene's JSON object keeps).

    >>> _attributes([1, 2])
    Traceback (most recent call last):
    TypeError: attributes: a dict of name to array ({"T": t}), not list
    """
    if attributes is None:
        return {}
    if not isinstance(attributes, Mapping):
        raise TypeError('attributes: a dict of name to array ({"T": t}), not '
                        + type(attributes).__name__)
    return {str(k): attributes[k] for k in sorted(attributes, key=str)}


def _three(name: str, value: Any) -> List[float]:
    """One number for all three axes, or three.

    >>> _three("spacing", 2)
    [2.0, 2.0, 2.0]
    >>> _three("spacing", (1, 1))
    Traceback (most recent call last):
    ValueError: spacing: one number or three, not 2
    """
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return [float(value)] * 3
    try:
        values = [float(v) for v in value]
    except TypeError:
        raise TypeError(f"{name}: one number or three, not {type(value).__name__}") from None
    if len(values) != 3:
        raise ValueError(f"{name}: one number or three, not {len(values)}")
    return values


def _real_array(name: str, value: Any):
    """``value`` as a numpy array of real numbers (the same object when it is one already, so
    that an array can be borrowed without a copy); a TypeError naming the argument otherwise.

    >>> _real_array("array", "x")
    Traceback (most recent call last):
    ...
    TypeError: array: expected an array of real numbers, got str
    """
    import numpy as np
    try:
        array = np.asarray(value)
    except Exception:  # a ragged list and the like
        raise TypeError(f"{name}: expected an array of real numbers, got {type(value).__name__}") from None
    if array.dtype.kind not in "biufc":  # complex: the core says "a real dtype"
        raise TypeError(f"{name}: expected an array of real numbers, got "
                        + (type(value).__name__ if array.ndim == 0 else f"dtype {array.dtype}"))
    return array


def _folder(folder: Optional[PathLike]) -> str:
    return "" if folder is None else os.fspath(folder)


class Properties:
    """The result of one render: property channels and their colour image.

    Channels are read-only float32 arrays of shape (height, width), row 0 at the top, that
    share memory with the image (no copy): ``M``, ``D``, ``I``, ``C``, ``A`` in the emitter and
    x-ray modes (``D`` and ``C`` in world units, ``M`` normalised density), and the mode's own
    channels otherwise (``props["Z"]``, ``props["N.x"]``; see ``channels``).
    """

    def __init__(self, rendered: "_core.Rendered") -> None:
        self._r = rendered

    @property
    def width(self) -> int:
        return self._r.width

    @property
    def height(self) -> int:
        return self._r.height

    @property
    def mode(self) -> str:
        """"emitter", "xray", "threshold" or "slice"."""
        return self._r.mode

    @property
    def channels(self) -> Tuple[str, ...]:
        """The channel names, in the order an ``.exr`` holds them after R, G, B."""
        return tuple(self._r.channel_names)

    @property
    def scene(self) -> Dict[str, Any]:
        """The scene as rendered (overrides applied): ``fieldray render`` of it reproduces it."""
        return json.loads(self._r.scene_json)

    @property
    def metadata(self) -> Dict[str, str]:
        """The metadata an ``.exr`` of this image carries (scene, ranges, model)."""
        return dict(self._r.metadata)

    def __getitem__(self, name: str):
        return self._r.channel(name)

    @property
    def M(self):
        return self._r.channel("M")

    @property
    def D(self):
        return self._r.channel("D")

    @property
    def I(self):  # noqa: E743 (the paper's name)
        return self._r.channel("I")

    @property
    def C(self):
        return self._r.channel("C")

    @property
    def A(self):
        return self._r.channel("A")

    @property
    def rgb(self):
        """The colour image as rendered: float32 (height, width, 3) in [0, 1]; with
        ``color={"legend": True}`` it has the legend's rows below the data."""
        return self._r.rgb()

    def recolor(self, **color: Any) -> "Properties":
        """The same properties under a changed ``color`` block, without re-tracing.

        Keyword arguments are merged into the block (``hue={"property": "D"}``,
        ``value={"property": "I", "percentile": [1, 99]}``, ``legend=True``; a value of None
        removes a key), exactly as ``fieldray color --set color.KEY=...`` does. Emitter and
        x-ray images only.

        >>> import numpy as np
        >>> x, y, z = np.mgrid[-1:1:8j, -1:1:8j, -1:1:8j]
        >>> blob = Scene.from_array(np.exp(-4 * (x*x + y*y + z*z)), image={"width": 16, "height": 16})
        >>> props = blob.render()
        >>> again = props.recolor(hue={"property": "D"}, value={"property": "I", "percentile": [1, 99]})
        >>> again.scene["color"]["value"]["percentile"]
        [1, 99]
        """
        return Properties(self._r.recolor(_to_json(color)))

    def colorize(self, **color: Any):
        """The colour image as uint8 (height, width, 3), as a PNG of it holds it.

        With keyword arguments, under a changed ``color`` block (see :meth:`recolor`).
        """
        return (self.recolor(**color) if color else self)._r.rgb8()

    def save(self, path: PathLike, *more: PathLike, **color: Any) -> None:
        """Writes the image as ``fieldray render -o`` does: ``.exr`` (colour and every channel,
        with metadata), ``.png``, ``.tif``, ``.jpg``. All paths or none are written. Keyword
        arguments recolour first (see :meth:`recolor`)."""
        target = self.recolor(**color) if color else self
        target._r.save([os.fspath(p) for p in (path, *more)])

    def _repr_png_(self) -> bytes:
        return self._r.png()

    def __repr__(self) -> str:
        """The mode, the size and every channel's range:

        >>> import numpy as np
        >>> x, y, z = np.mgrid[-1:1:8j, -1:1:8j, -1:1:8j]
        >>> blob = Scene.from_array(np.exp(-4 * (x*x + y*y + z*z)), image={"width": 16, "height": 16})
        >>> blob.render()  # doctest: +ELLIPSIS
        <fieldray.Properties emitter 16x16: M ..., D ..., I ..., C ..., A ...>
        """
        def span(name: str) -> str:
            values = self[name]
            return f"{name} {float(values.min()):.3g}…{float(values.max()):.3g}"
        return (f"<fieldray.Properties {self.mode} {self.width}x{self.height}: "
                + ", ".join(span(c) for c in self.channels) + ">")


class Scene:
    """A scene loaded once and rendered many times.

    ``Scene("scenes/smoke.json")`` reads a scene file; ``Scene({...})`` takes the same format
    as a dict, whose relative paths resolve against ``folder`` (default: the current
    directory at load). The data is loaded here, once, and errors are raised here, as
    ``fieldray render`` would report them (a missing file as ``FileNotFoundError``):

    >>> Scene("no-such-scene.json")
    Traceback (most recent call last):
    ...
    FileNotFoundError: no-such-scene.json: cannot open file
    """

    def __init__(self, scene: Union[PathLike, Dict[str, Any]], *,
                 folder: Optional[PathLike] = None) -> None:
        if isinstance(scene, dict):
            self._h = _core.SceneHandle.from_json(_to_json(scene), _folder(folder))
        elif isinstance(scene, (str, os.PathLike)):
            if folder is not None:
                raise TypeError("folder applies to dict scenes only")
            self._h = _core.SceneHandle.from_file(os.fspath(scene))
        else:
            raise TypeError("a scene is a dict or the path of a scene file, not "
                            + type(scene).__name__)
        self._load()

    def _load(self) -> None:
        for w in self._h.load():
            warnings.warn(w, RuntimeWarning, stacklevel=3)

    @classmethod
    def _wrap(cls, handle: "_core.SceneHandle") -> "Scene":
        scene = cls.__new__(cls)
        scene._h = handle
        scene._load()
        return scene

    @classmethod
    def from_array(cls, array, *, spacing: Union[float, Sequence[float]] = 1.0,
                   origin: Sequence[float] = (0.0, 0.0, 0.0), axes: str = "xyz",
                   folder: Optional[PathLike] = None,
                   attributes: Optional[Dict[str, Any]] = None, **scene: Any) -> "Scene":
        """A scene of a 3-D numpy array sampled on a lattice (trilinear between samples).

        ``axes="xyz"``: ``array[i, j, k]`` is the sample at x = origin + i·spacing (and j, k
        along y, z), as yt, PyVista and VTK hold volumes; ``axes="zyx"``: ``array[k, j, i]``,
        as ``np.fromfile(raw).reshape(nz, ny, nx)`` gives. Any real dtype. The array is used
        in place, without a copy, when it already is float32 with x varying fastest in memory
        (``axes="xyz"`` and Fortran order, or ``axes="zyx"`` and C order) and every sample is
        finite; then later changes to it show in later renders, while the default
        normalisation keeps the range it had here. Otherwise one float32 copy is made, with
        NaN and -inf read as the finite minimum and +inf as the maximum, as raw files are.
        ``attributes={"T": t, …}``: further arrays of the same shape on the same lattice, each
        an attribute (its properties ``"T.peak"`` and ``"T.mean"`` are channels of every render
        and can drive a colour channel, ``color={"hue": "T.peak"}``). Other keyword arguments
        are scene blocks (``image=``, ``camera=``, ``model=``, ``field={"range": [lo, hi]}`` …).
        """
        array = _real_array("array", array)
        return cls._wrap(_core.SceneHandle.from_array(
            array, axes, _three("spacing", spacing), _three("origin", origin), _to_json(scene),
            _folder(folder), _attributes(attributes)))

    @classmethod
    def from_mesh(cls, points, tets, values, *, folder: Optional[PathLike] = None,
                  attributes: Optional[Dict[str, Any]] = None, **scene: Any) -> "Scene":
        """A scene of a linear tetrahedral mesh: ``points`` (N, 3) node coordinates, ``tets``
        (M, 4) node indices (either orientation), ``values`` (N,) one scalar per node. The
        field is exact on every tet, as for mesh files. ``attributes``: further (N,) arrays of
        node values, as for :meth:`from_array`. Other keyword arguments as for
        :meth:`from_array`."""
        points, tets, values = (_real_array(n, v) for n, v in
                                (("points", points), ("tets", tets), ("values", values)))
        return cls._wrap(_core.SceneHandle.from_mesh(points, tets, values, _to_json(scene),
                                                     _folder(folder), _attributes(attributes)))

    @property
    def scene(self) -> Dict[str, Any]:
        """The scene as given (for arrays, the field block describes them as a raw file)."""
        return json.loads(self._h.scene_json())

    def render(self, *assignments: str, **overrides: Any) -> Properties:
        """Renders the scene once.

        ``overrides`` are merged into the scene's blocks (JSON merge patch: ``model={"tau":
        2}`` changes only τ; None removes a key); ``assignments`` are ``--set`` strings
        (``"camera.zoom=2"``). A change of a data-bearing key (``field`` but its range,
        ``fit``, ``bounds``) reloads; any other reuses the loaded data.

        >>> import numpy as np
        >>> x, y, z = np.mgrid[-1:1:8j, -1:1:8j, -1:1:8j]
        >>> scene = Scene.from_array(np.exp(-4 * (x*x + y*y + z*z)), image={"width": 16, "height": 16})
        >>> scene.render("camera.zoom=2", model={"tau": 2}).scene["model"]["tau"]
        2
        """
        rendered, loaded_warnings = self._h.render(_to_json(overrides), list(assignments))
        for w in loaded_warnings:
            warnings.warn(w, RuntimeWarning, stacklevel=2)
        return Properties(rendered)

    def __repr__(self) -> str:
        """The scene's file and what it holds: the field's kind, size, name, units, range.

        >>> import numpy as np
        >>> Scene.from_array(np.arange(24.0).reshape(2, 3, 4))
        <fieldray.Scene <scene>: grid 2x3x4, values 0…23>
        """
        d = self._h.describe()
        what = d["kind"] + (" " + d["size"] if d["size"] else "")
        if d["name"]:
            what += f" {d['name']!r}"
        units = f" {d['units']}" if d["units"] else ""
        return (f"<fieldray.Scene {os.path.basename(self._h.file())}: {what}, "
                f"values {d['lo']:.4g}…{d['hi']:.4g}{units}>")


def open_image(path: PathLike) -> Properties:
    """A property image written by ``fieldray render`` (an ``.exr``), for re-mapping its
    colour without re-tracing (:meth:`Properties.recolor`), as ``fieldray color`` does.

    >>> open_image("no-such-image.exr")
    Traceback (most recent call last):
    ...
    FileNotFoundError: no-such-image.exr: no such file
    """
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError("open_image takes the path of an .exr file, not " + type(path).__name__)
    if not os.path.exists(path):
        raise FileNotFoundError(f"{os.fspath(path)}: no such file")
    return Properties(_core.Rendered.read(os.fspath(path)))
