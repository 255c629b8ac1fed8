"""Depth images and camera intrinsics -> metres; a 2D box + depth image -> a 3D point and box (pure numpy).

Depth images (:func:`depth_of_image`, :func:`depth_of_compressed`) come out as float32 metres, NaN where
there is no return:
- ``sensor_msgs/Image`` ``16UC1`` (or ``mono16``) in millimetres, 0 = no return;
- ``sensor_msgs/Image`` ``32FC1`` in metres, 0, NaN or inf = no return;
- ``sensor_msgs/CompressedImage`` in the ``compressedDepth`` form of ROS image transport: a 12-byte header
  (int32 compression format, float32 depth-quantisation parameters a, b) followed by a PNG holding a
  16-bit grayscale image: for a ``16UC1`` source the millimetres themselves, for a ``32FC1`` source the
  quantised inverse depth ``q = a / z + b`` (z = a / (q - b); q = 0 is no return). The format string
  (``"16UC1; compressedDepth png"``, older ``"16UC1; compressedDepth"``) names the source encoding.
The PNG is decoded here (zlib + the five standard scanline filters), so no image library is needed.

The box's depth (:func:`box_points`) is the **20th percentile of the valid depths in the box**: a low
percentile prefers the foreground, since the object is the nearest large surface in its own box while the
background shows behind it (through the gaps under desks, tables and chairs, around lamps and plants,
where a median of the box, or of its centre, lands on the wall behind); a percentile rather than the
minimum, so noise, specks and thin occluders covering under a fifth of the box do not capture it. (On the
simulated small apartment of seed 3, the median of the box's central half gave 21 % more fused objects
than the 3D recording of the same run, this statistic 7.5 %; on seed 5, 13 %.)
That depth is the visible surface; the object's centre lies half its depth extent behind it. The depth
extent is twice the inter-quartile range of the box's valid depths (the whole span of a uniform spread),
clipped to ``[min_extent_m, max(width, height)]`` (an object is rarely deeper than it is wide). (The
inter-quartile range itself made 2D boxes about 8 cm thinner than the 3D detector's boxes of the same views,
and views from different sides then overlapped too little to fuse: 8.6 % more fused objects than the 3D
recording on the small apartment of seed 3, 5.9 % with twice it; keeping only the depths no farther behind
the surface than the box is wide, 8.1 %.) Width and height are
the box's pixel size × depth / focal length. Pixel (u, v) looks along ``((u - cx)/fx, (v - cy)/fy, 1)``
(the ROS convention: integer coordinates are pixel centres), so a point lands in the camera's optical
frame (x right, y down, z forward). An in-image rotation ``theta`` of the 2D box becomes a rotation of
the 3D box about the optical axis; the pixels used are those of the axis-aligned box.

A box of more than ``MAX_BOX_SAMPLES`` pixels is read on a regular grid (every ``s``-th row and column,
``s = ceil(sqrt(pixels / MAX_BOX_SAMPLES))``): percentiles of about a thousand evenly spread pixels differ
from those of all of them by well under a percent of rank, while a near object's box holds tens of
thousands. The three percentiles come from one partition of the sampled valid depths.
"""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import BagError
from ..perception.pointcloud import CameraIntrinsics  # one camera model for ROS input and simulation

__all__ = [
    "MAX_BOX_SAMPLES",
    "CameraIntrinsics",
    "DepthBoxes",
    "box_points",
    "decode_png16",
    "decode_png16_numpy",
    "depth_of_compressed",
    "depth_of_image",
    "depth_units_of_compressed",
    "depth_units_of_image",
    "encode_png16",
    "metres",
]

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
COMPRESSED_DEPTH_HEADER = struct.Struct("<iff")


def _image_array(data: Any, height: int, width: int, step: int, dtype: str, big_endian: bool) -> np.ndarray:
    """The (height, width) pixels of an image buffer of row ``step`` bytes: a view of ``data`` (no copy)."""
    buf = np.frombuffer(memoryview(data), dtype=np.uint8)
    itemsize = np.dtype(dtype).itemsize
    if step < width * itemsize or buf.size < step * height:
        raise BagError(
            f"depth image data of {buf.size} bytes does not hold {height} rows of step {step} "
            f"({width} pixels of {itemsize} bytes)"
        )
    order = np.dtype(dtype).newbyteorder(">" if big_endian else "<")
    if step % itemsize == 0:  # rows are whole pixels apart: a strided view
        return np.frombuffer(memoryview(data), dtype=order, count=(step // itemsize) * height).reshape(
            height, step // itemsize
        )[:, :width]
    rows = buf[: step * height].reshape(height, step)[:, : width * itemsize]
    return rows.copy().view(order).reshape(height, width)


def depth_units_of_image(msg: Any) -> tuple[np.ndarray, float]:
    """A ``sensor_msgs/Image`` as it is stored, with its unit: ``16UC1`` / ``mono16`` -> (the uint16 pixels, a
    view of the message's data, 0.001 m), 0 = no return; ``32FC1`` -> (the float32 pixels, 1.0 m), NaN, inf or
    <= 0 = no return. :func:`box_points` reads either; converting the whole image would cost more than the
    few thousand pixels the boxes read."""
    enc = str(getattr(msg, "encoding", "")).strip()
    h, w, step = int(msg.height), int(msg.width), int(msg.step)
    big = bool(getattr(msg, "is_bigendian", 0))
    if enc.upper() in ("16UC1", "MONO16"):
        return _image_array(msg.data, h, w, step, "u2", big), 0.001
    if enc.upper() == "32FC1":
        return _image_array(msg.data, h, w, step, "f4", big), 1.0
    raise BagError(f"depth image encoding {enc!r} is not supported; expected 16UC1 (mm) or 32FC1 (m)")


def metres(values: np.ndarray, unit_m: float) -> np.ndarray:
    """Depth pixels of ``unit_m`` metres each (0, NaN, inf or < 0 = no return) as float32 metres, NaN = no
    return."""
    z = np.multiply(values, np.float32(unit_m), dtype=np.float32)
    z[~(np.isfinite(z) & (z > 0))] = np.nan
    return z


def depth_of_image(msg: Any) -> np.ndarray:
    """A ``sensor_msgs/Image`` (16UC1 / mono16 mm, or 32FC1 m) as (H, W) float32 metres, NaN = no return."""
    return metres(*depth_units_of_image(msg))


def depth_units_of_compressed(msg: Any) -> tuple[np.ndarray, float]:
    """A ``sensor_msgs/CompressedImage`` in ``compressedDepth`` form as (pixels, metres per unit), as
    :func:`depth_units_of_image`: the PNG's uint16 millimetres for a 16UC1 source, float32 metres for 32FC1."""
    fmt = str(getattr(msg, "format", ""))
    if "compresseddepth" not in fmt.lower().replace(" ", ""):
        raise BagError(f"compressed image format {fmt!r} is not a depth image; expected '... compressedDepth'")
    data = bytes(memoryview(msg.data))
    if len(data) < COMPRESSED_DEPTH_HEADER.size:
        raise BagError(f"compressedDepth data of {len(data)} bytes is shorter than its 12-byte header")
    _kind, qa, qb = COMPRESSED_DEPTH_HEADER.unpack_from(data, 0)
    q = decode_png16(data[COMPRESSED_DEPTH_HEADER.size :])
    source = fmt.split(";")[0].strip().upper()
    if source == "32FC1":
        qf = q.astype(np.float32)
        with np.errstate(divide="ignore", invalid="ignore"):
            z = np.float32(qa) / (qf - np.float32(qb))
        z[(q == 0) | ~np.isfinite(z) | (z <= 0)] = np.nan
        return z.astype(np.float32), 1.0
    if source in ("16UC1", "MONO16", ""):
        return q, 0.001
    raise BagError(f"compressedDepth source encoding {source!r} is not supported; expected 16UC1 or 32FC1")


def depth_of_compressed(msg: Any) -> np.ndarray:
    """A ``sensor_msgs/CompressedImage`` in ``compressedDepth`` form as (H, W) float32 metres, NaN = no return."""
    return metres(*depth_units_of_compressed(msg))


# --------------------------------------------------------------------------------------------- PNG
def _chunks(png: bytes) -> list[tuple[bytes, bytes]]:
    if not png.startswith(_PNG_SIGNATURE):
        raise BagError("compressedDepth payload is not a PNG (bad signature)")
    out: list[tuple[bytes, bytes]] = []
    pos = len(_PNG_SIGNATURE)
    while pos + 8 <= len(png):
        (n,) = struct.unpack_from(">I", png, pos)
        kind = png[pos + 4 : pos + 8]
        out.append((kind, png[pos + 8 : pos + 8 + n]))
        pos += 12 + n
        if kind == b"IEND":
            break
    return out


def _unfilter(raw: np.ndarray, height: int, stride: int, bpp: int) -> np.ndarray:
    """Undo the PNG scanline filters (None, Sub, Up, Average, Paeth) row by row."""
    rows = raw.reshape(height, stride + 1)
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.int32)
    for r in range(height):
        kind = int(rows[r, 0])
        line = rows[r, 1:].astype(np.int32)
        if kind == 0:
            cur = line
        elif kind == 2:
            cur = (line + prev) & 0xFF
        elif kind in (1, 3, 4):
            cur = line.copy()
            if kind == 1 and bpp == 1:
                cur = np.cumsum(line) & 0xFF
            elif kind == 1:  # Sub: a running sum per byte lane
                lanes = cur[: (stride // bpp) * bpp].reshape(-1, bpp)
                cur[: lanes.size] = (np.cumsum(lanes, axis=0) & 0xFF).reshape(-1)
            else:
                for i in range(stride):  # Average and Paeth depend on the left neighbour: sequential
                    a = int(cur[i - bpp]) if i >= bpp else 0
                    b = int(prev[i])
                    if kind == 3:
                        cur[i] = (line[i] + ((a + b) >> 1)) & 0xFF
                    else:
                        c = int(prev[i - bpp]) if i >= bpp else 0
                        p = a + b - c
                        pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                        pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                        cur[i] = (line[i] + pred) & 0xFF
        else:
            raise BagError(f"PNG row {r} has filter type {kind}; expected 0..4")
        out[r] = cur
        prev = cur.astype(np.int32)
    return out


def decode_png16(png: bytes) -> np.ndarray:
    """A 16-bit (or 8-bit) grayscale PNG as an (H, W) uint16 array: through Pillow (a dependency of
    matplotlib, fast for every filter) when it imports, else :func:`decode_png16_numpy`."""
    try:
        import io

        from PIL import Image
    except ImportError:  # pragma: no cover - matplotlib brings Pillow
        return decode_png16_numpy(png)
    if not png.startswith(_PNG_SIGNATURE):
        raise BagError("compressedDepth payload is not a PNG (bad signature)")
    try:
        with Image.open(io.BytesIO(png)) as im:
            if im.mode not in ("I;16", "I;16B", "I;16L", "L", "I"):
                raise BagError(f"PNG of mode {im.mode!r}; expected 8- or 16-bit grayscale")
            arr = np.asarray(im)
    except BagError:
        raise
    except Exception as exc:  # Pillow raises many kinds on corrupt data
        raise BagError(f"PNG does not decode: {exc}") from None
    if arr.ndim != 2:
        raise BagError(f"PNG of shape {arr.shape}; expected one channel")
    return arr.astype(np.uint16)


def decode_png16_numpy(png: bytes) -> np.ndarray:
    """A 16-bit (or 8-bit) grayscale, non-interlaced PNG as an (H, W) uint16 array, with numpy and zlib only
    (Average and Paeth rows are undone pixel by pixel: slow on big images)."""
    chunks = _chunks(png)
    if not chunks or chunks[0][0] != b"IHDR" or len(chunks[0][1]) != 13:
        raise BagError("PNG without a valid IHDR chunk")
    w, h, depth, colour, _comp, _filt, interlace = struct.unpack(">IIBBBBB", chunks[0][1])
    if colour != 0 or depth not in (8, 16) or interlace != 0:
        raise BagError(
            f"PNG of colour type {colour}, bit depth {depth}, interlace {interlace}; expected non-interlaced "
            "8- or 16-bit grayscale (colour type 0)"
        )
    try:
        raw = zlib.decompress(b"".join(d for k, d in chunks if k == b"IDAT"))
    except zlib.error as exc:
        raise BagError(f"PNG image data does not decompress: {exc}") from None
    bpp = depth // 8
    stride = w * bpp
    if len(raw) != h * (stride + 1):
        raise BagError(f"PNG image data holds {len(raw)} bytes; a {w}x{h} image needs {h * (stride + 1)}")
    pix = _unfilter(np.frombuffer(raw, dtype=np.uint8), h, stride, bpp)
    if bpp == 1:
        return pix.astype(np.uint16)
    return pix.view(">u2").reshape(h, w).astype(np.uint16)


def encode_png16(img: np.ndarray) -> bytes:
    """An (H, W) uint16 array as a 16-bit grayscale PNG (filter None): the writer side of compressedDepth."""
    a = np.ascontiguousarray(img, dtype=">u2")
    h, w = a.shape
    rows = np.concatenate([np.zeros((h, 1), dtype=np.uint8), a.view(np.uint8).reshape(h, 2 * w)], axis=1)

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", w, h, 16, 0, 0, 0, 0)
    idat = chunk(b"IDAT", zlib.compress(rows.tobytes(), 6))
    return _PNG_SIGNATURE + chunk(b"IHDR", ihdr) + idat + chunk(b"IEND", b"")


# --------------------------------------------------------------------------------------------- boxes
MAX_BOX_SAMPLES = 1024  # a box of more pixels is read on a regular grid of about this many (see module doc)


@dataclass(frozen=True)
class DepthBoxes:
    """Per 2D box: ``ok`` (it had valid depth pixels), centre (N, 3) and size (N, 3) in the optical frame."""

    ok: np.ndarray
    centre_m: np.ndarray
    size_m: np.ndarray


def _quantiles(z: np.ndarray, fractions: tuple[float, float, float]) -> tuple[float, float, float]:
    """The percentiles ``100 * fractions`` of the 1-D array ``z`` (numpy's default linear interpolation), by
    one partition of ``z`` in place."""
    last = z.size - 1
    f0, f1, f2 = fractions
    p0, p1, p2 = f0 * last, f1 * last, f2 * last
    lo0, lo1, lo2 = int(p0), int(p1), int(p2)
    hi0, hi1, hi2 = min(lo0 + 1, last), min(lo1 + 1, last), min(lo2 + 1, last)
    z.partition((lo0, hi0, lo1, hi1, lo2, hi2))  # the order statistics at these ranks, whatever their order
    a0, b0, a1, b1, a2, b2 = float(z[lo0]), float(z[hi0]), float(z[lo1]), float(z[hi1]), float(z[lo2]), float(z[hi2])
    return a0 + (b0 - a0) * (p0 - lo0), a1 + (b1 - a1) * (p1 - lo1), a2 + (b2 - a2) * (p2 - lo2)


def box_points(
    depth_m: np.ndarray,
    cam: CameraIntrinsics,
    boxes_px: np.ndarray,
    *,
    central_fraction: float = 1.0,
    percentile: float = 20.0,
    min_extent_m: float = 0.05,
    max_samples: int = MAX_BOX_SAMPLES,
    unit_m: float = 1.0,
) -> DepthBoxes:
    """3D points and boxes of 2D boxes ``(N, 4)`` = (centre u, centre v, width, height) in pixels.

    ``depth_m``: the depth image in units of ``unit_m`` metres (float metres with the default 1, or the
    uint16 millimetres of a 16UC1 image with 0.001); 0, NaN, inf and negative values are no return.

    See the module doc for the statistic: the ``percentile`` of the valid depths in the middle
    ``central_fraction`` of the box's width and height, over at most about ``max_samples`` of its pixels
    (every ``s``-th row and column, ``s = ceil(sqrt(pixels / max_samples))``). A box with no valid depth
    there is not ``ok``.
    """
    n = len(boxes_px)
    ok = np.zeros(n, dtype=bool)
    centre = np.full((n, 3), np.nan)
    size = np.full((n, 3), np.nan)
    if n == 0:
        return DepthBoxes(ok, centre, size)
    H, W = depth_m.shape
    b = np.asarray(boxes_px, dtype=float)
    half_w = 0.5 * central_fraction * np.maximum(b[:, 2], 1.0)
    half_h = 0.5 * central_fraction * np.maximum(b[:, 3], 1.0)
    with np.errstate(invalid="ignore"):
        u0 = np.clip(np.ceil(b[:, 0] - half_w), 0, W - 1)
        u1 = np.clip(np.floor(b[:, 0] + half_w), 0, W - 1)
        v0 = np.clip(np.ceil(b[:, 1] - half_h), 0, H - 1)
        v1 = np.clip(np.floor(b[:, 1] + half_h), 0, H - 1)
    u0 = np.minimum(u0, u1)
    v0 = np.minimum(v0, v1)
    inside = np.isfinite(b).all(axis=1) & (b[:, 0] + half_w >= 0) & (b[:, 0] - half_w <= W - 1)
    inside &= (b[:, 1] + half_h >= 0) & (b[:, 1] - half_h <= H - 1)
    stats = np.full((n, 3), np.nan)  # q25, the depth percentile, q75
    fractions = (25.0 / 100.0, float(percentile) / 100.0, 75.0 / 100.0)
    integer = depth_m.dtype.kind in "ui"
    idx = np.flatnonzero(inside)
    col0, row0 = u0[idx].astype(np.int64), v0[idx].astype(np.int64)
    col1, row1 = u1[idx].astype(np.int64) + 1, v1[idx].astype(np.int64) + 1  # past the last
    area = (col1 - col0) * (row1 - row0)
    step = np.where(area <= max_samples, 1, np.ceil(np.sqrt(area / max_samples))).astype(np.int64)
    done: list[int] = []
    rows: list[tuple[float, float, float]] = []
    # one slice per box (Python ints: cheap to index); the statistics are vectorised over its pixels
    for i, ca, cb, ra, rb, s in zip(idx.tolist(), col0.tolist(), col1.tolist(), row0.tolist(), row1.tolist(),
                                    step.tolist(), strict=True):  # fmt: skip
        patch = depth_m[ra:rb:s, ca:cb:s]
        # the valid depths, a copy (the partition reorders it)
        z = patch[patch > 0] if integer else patch[(patch > 0) & (patch < np.inf)]
        if z.size:
            done.append(i)
            rows.append(_quantiles(z, fractions))
    if done:
        stats[done] = rows
    stats *= unit_m
    ok = np.isfinite(stats[:, 1]) & (stats[:, 1] > 0)
    z = stats[:, 1]
    w_m = b[:, 2] * z / cam.fx
    h_m = b[:, 3] * z / cam.fy
    d_m = np.clip(2.0 * (stats[:, 2] - stats[:, 0]), min_extent_m, np.maximum(np.maximum(w_m, h_m), min_extent_m))
    zc = z + d_m / 2  # the centre: on the ray through the box centre, half the depth extent behind the surface
    centre = np.stack([(b[:, 0] - cam.cx) * zc / cam.fx, (b[:, 1] - cam.cy) * zc / cam.fy, zc], axis=1)
    size = np.stack([w_m, h_m, d_m], axis=1)
    centre[~ok] = np.nan
    size[~ok] = np.nan
    return DepthBoxes(ok, centre, size)
