"""What the Gantt chart and the structure graph share: a private figure, SVG tags, files by suffix.

Pictures are drawn with matplotlib on a `Figure` of their own with the Agg
canvas, never through pyplot, so drawing one selects no backend, opens no
window and leaves no figure behind. The style (fonts, real SVG text) is set
with `rc_context` around drawing and saving only, so the caller's rcParams
are unchanged afterwards.

In the SVG, every artist a test or the web UI needs has an `id` (matplotlib's
`gid`); `tag_svg` adds a `class` and `data-*` attributes to those elements.
"""

from __future__ import annotations

import io
import math
import os
import re
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Any, cast
from xml.sax.saxutils import quoteattr

import matplotlib
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from rplanes.errors import PictureLimitError, RplanesError

FORMATS: Mapping[str, str] = {".svg": "svg", ".png": "png"}  # file suffix -> format
PNG_DPI = 120  # pixels per inch of a PNG; SVG coordinates are points, 72 per inch

# Real <text> in SVG (searchable, small), a font matplotlib ships for measuring,
# and a fixed hash salt so that the same picture is the same file every time.
STYLE: Mapping[str, object] = {
    "svg.fonttype": "none",
    "svg.hashsalt": "rplanes",
    "font.family": "sans-serif",
    "font.sans-serif": ["DejaVu Sans"],
    "font.size": 8.0,
}

Tags = dict[str, dict[str, str]]  # element id -> extra attributes


class PictureError(RplanesError):
    """A picture that cannot be made or written: a bad file name, folder or target."""


def picture_format(path: str | Path) -> str:
    """Return the format ("svg" or "png") that `path`'s suffix names; raise PictureError if none."""
    suffix = Path(path).suffix
    if suffix.lower() in FORMATS:
        return FORMATS[suffix.lower()]
    named = f"suffix '{suffix}'" if suffix else "no suffix"
    raise PictureError(
        f"{path}: {named}: cannot tell the picture format (name the file .svg or .png)"
    )


def path_problem(path: str | Path) -> str | None:
    """Return why a picture cannot be written to `path` (its suffix, its folder), or None.

    A cheap check before long work, such as a solve; writing can still fail.
    """
    try:
        picture_format(path)
    except PictureError as error:
        return str(error)
    folder = Path(path).parent
    if not folder.is_dir():
        return f"{path}: no folder {folder} to write into (create it, or give another path)"
    if not os.access(folder, os.W_OK):
        return f"{path}: folder {folder} is not writable (give a path in a writable folder)"
    if Path(path).is_dir():
        return f"{path}: is a folder (give a file name ending .svg or .png)"
    return None


@contextmanager
def picture_style() -> Iterator[None]:
    """Apply the pictures' rcParams for the duration of drawing and saving, then restore them."""
    with matplotlib.rc_context(cast(Any, dict(STYLE))):  # its keys are typed as Literals
        yield


# The largest side of a picture, inches: 12000 pixels at PNG_DPI, under 600 MB of
# RGBA at most; the charts of the 100-unit generated satellite are well within it.
MAX_INCHES = 100.0


def new_figure(width: float, height: float) -> Figure:
    """Return an empty figure of `width` x `height` inches on its own Agg canvas (no pyplot).

    Raises PictureLimitError beyond MAX_INCHES a side: such a picture is unreadable and
    its PNG would take gigabytes of memory.
    """
    if max(width, height) > MAX_INCHES or not math.isfinite(width * height):
        raise PictureLimitError(
            f"the picture would be {width:.0f} x {height:.0f} inches, over {MAX_INCHES:.0f} a "
            "side (too many units side by side, or names too long to read)"
        )
    figure = Figure(figsize=(width, height), dpi=PNG_DPI)
    FigureCanvasAgg(figure)
    return figure


def figure_bytes(figure: Figure, fmt: str, tags: Tags) -> bytes:
    """Return the figure as SVG (UTF-8, with `tags` added) or PNG bytes."""
    buffer = io.BytesIO()
    metadata = {"Date": None} if fmt == "svg" else {"Software": "rplanes"}
    figure.savefig(buffer, format=fmt, dpi=PNG_DPI, metadata=metadata)
    data = buffer.getvalue()
    if fmt == "svg":
        return tag_svg(data.decode("utf-8"), tags).encode("utf-8")
    return data


def tag_svg(svg: str, tags: Tags) -> str:
    """Return `svg` with the attributes of `tags` added to the element of each id.

    matplotlib writes an artist with a gid as `<g id="GID">`; each id in `tags`
    must be there exactly once.
    """
    for gid, attributes in tags.items():
        opening = f'<g id="{gid}">'
        if svg.count(opening) != 1:
            raise RuntimeError(f"SVG element {gid!r} found {svg.count(opening)} times, not once")
        extra = "".join(f" {name}={quoteattr(value)}" for name, value in attributes.items())
        svg = svg.replace(opening, f'<g id="{gid}"{extra}>')
    return svg


def write_picture(figure: Figure, path: str | Path, fmt: str, tags: Tags) -> None:
    """Write the figure to `path` in `fmt`; raise PictureError if the file cannot be written."""
    data = figure_bytes(figure, fmt, tags)
    try:
        Path(path).write_bytes(data)
    except OSError as error:
        reason = error.strerror or str(error)
        raise PictureError(
            f"{path}: cannot write: {reason} (give a path in an existing, writable folder)"
        ) from error


class Ids:
    """Hand out SVG ids made of safe characters, each unique, from names that may be any string."""

    def __init__(self) -> None:
        self.used: set[str] = set()

    def new(self, prefix: str, name: str) -> str:
        """Return `prefix-name` with unsafe characters replaced, made unique by a number."""
        base = f"{prefix}-{re.sub(r'[^A-Za-z0-9_.-]', '_', name)}"
        gid, n = base, 2
        while gid in self.used:
            gid, n = f"{base}~{n}", n + 1
        self.used.add(gid)
        return gid
