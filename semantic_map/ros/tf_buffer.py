"""A TF buffer: a tree of frames with time-stamped transforms, interpolated in time (lerp + slerp).

It follows tf2's semantics: every child frame has one parent; ``/tf_static`` transforms hold for all
time; dynamic transforms are kept for ``cache_time_s`` behind the newest sample of their edge and are
interpolated between the two samples around the requested time — never extrapolated. A lookup reports
*why* it failed (:class:`TfStatus`): the data may still arrive (``WAIT``: the time lies after the newest
sample, or the frames are not connected yet) or never will (``PAST``: before the oldest sample kept).

Conventions: ``T_parent_from_child`` maps child-frame coordinates into the parent frame; quaternions are
``quat_xyzw`` (the ROS order). Frame names lose a leading ``/`` (tf2 does the same). Non-finite or
zero-norm transforms are rejected and counted in :attr:`TfBuffer.rejected`.
"""

from __future__ import annotations

import bisect
import logging
import math
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

import numpy as np

from ..errors import InputError

__all__ = ["RigidTransform", "TfBuffer", "TfLookup", "TfStatus", "Transform", "normalise_frame", "slerp_xyzw",
           "transforms_of"]

log = logging.getLogger("semantic_map.ros")

Quat = tuple[float, float, float, float]  # x, y, z, w
Vec = tuple[float, float, float]


def normalise_frame(frame_id: str) -> str:
    """tf2 frame name: without a leading ``/``."""
    return frame_id.lstrip("/")


def _qmul(a: Quat, b: Quat) -> Quat:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def _qconj(q: Quat) -> Quat:
    return (-q[0], -q[1], -q[2], q[3])


def _qrot(q: Quat, v: Vec) -> Vec:
    x, y, z = _qmul(_qmul(q, (v[0], v[1], v[2], 0.0)), _qconj(q))[:3]
    return (x, y, z)


def slerp_xyzw(q0: Quat, q1: Quat, alpha: float) -> Quat:
    """Spherical linear interpolation of unit quaternions (xyzw), shortest path, ``alpha`` in [0, 1]."""
    dot = q0[0] * q1[0] + q0[1] * q1[1] + q0[2] * q1[2] + q0[3] * q1[3]
    if dot < 0.0:
        q1 = (-q1[0], -q1[1], -q1[2], -q1[3])
        dot = -dot
    if dot > 0.9995:  # nearly parallel: normalised lerp is exact to rounding
        q = tuple(a + alpha * (b - a) for a, b in zip(q0, q1, strict=True))
    else:
        theta = math.acos(min(dot, 1.0))
        s = math.sin(theta)
        w0 = math.sin((1.0 - alpha) * theta) / s
        w1 = math.sin(alpha * theta) / s
        q = tuple(w0 * a + w1 * b for a, b in zip(q0, q1, strict=True))
    n = math.sqrt(sum(c * c for c in q))
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


@dataclass(frozen=True, slots=True)
class RigidTransform:
    """``T_target_from_source``: p_target = R(quat_xyzw) p_source + translation_m."""

    translation_m: Vec = (0.0, 0.0, 0.0)
    quat_xyzw: Quat = (0.0, 0.0, 0.0, 1.0)

    def compose(self, other: RigidTransform) -> RigidTransform:
        """``self ∘ other``: first ``other``, then ``self`` (T_a_from_b ∘ T_b_from_c = T_a_from_c)."""
        rt = _qrot(self.quat_xyzw, other.translation_m)
        t = (rt[0] + self.translation_m[0], rt[1] + self.translation_m[1], rt[2] + self.translation_m[2])
        return RigidTransform(t, _qmul(self.quat_xyzw, other.quat_xyzw))

    def rotate_quat(self, quat_xyzw: Quat) -> Quat:
        """An orientation given in the source frame (a unit ``quat_xyzw``), in the target frame."""
        return _qmul(self.quat_xyzw, quat_xyzw)

    def inverse(self) -> RigidTransform:
        qi = _qconj(self.quat_xyzw)
        t = _qrot(qi, self.translation_m)
        return RigidTransform((-t[0], -t[1], -t[2]), qi)

    @property
    def rotation_matrix(self) -> np.ndarray:
        x, y, z, w = self.quat_xyzw
        return np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )

    def apply(self, points: np.ndarray) -> np.ndarray:
        """Map an (N, 3) array of source-frame points into the target frame."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        return pts @ self.rotation_matrix.T + np.asarray(self.translation_m)


Transform = tuple[str, str, int, tuple[float, float, float], tuple[float, float, float, float]]


def transforms_of(msg: Any) -> list[Transform]:
    """(parent, child, stamp ns, translation, quat_xyzw) of each transform of a TFMessage object."""
    out: list[Transform] = []
    for tr in msg.transforms:
        stamp = tr.header.stamp
        t, r = tr.transform.translation, tr.transform.rotation
        stamp_ns = int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)
        out.append((tr.header.frame_id, tr.child_frame_id, stamp_ns, (float(t.x), float(t.y), float(t.z)),
                    (float(r.x), float(r.y), float(r.z), float(r.w))))  # fmt: skip
    return out


class TfStatus(StrEnum):
    """Outcome of a lookup."""

    OK = "ok"
    WAIT = "wait"  # later data may answer it: time after the newest sample, or frames not connected yet
    PAST = "past"  # time before the oldest sample kept: never answerable


@dataclass(frozen=True, slots=True)
class TfLookup:
    status: TfStatus
    transform: RigidTransform | None = None
    detail: str = ""


@dataclass
class _Edge:
    parent: str
    static: bool
    stamps_ns: list[int] = field(default_factory=list)
    values: list[RigidTransform] = field(default_factory=list)

    def at(self, stamp_ns: int) -> tuple[TfStatus, RigidTransform | None]:
        if self.static:
            return TfStatus.OK, self.values[0]
        stamps = self.stamps_ns
        if stamp_ns > stamps[-1]:
            return TfStatus.WAIT, None
        if stamp_ns < stamps[0]:
            return TfStatus.PAST, None
        i = bisect.bisect_left(stamps, stamp_ns)
        if stamps[i] == stamp_ns:
            return TfStatus.OK, self.values[i]
        t0, t1 = stamps[i - 1], stamps[i]
        a, b = self.values[i - 1], self.values[i]
        alpha = (stamp_ns - t0) / (t1 - t0)
        ta, tb = a.translation_m, b.translation_m
        t = (ta[0] + alpha * (tb[0] - ta[0]), ta[1] + alpha * (tb[1] - ta[1]), ta[2] + alpha * (tb[2] - ta[2]))
        return TfStatus.OK, RigidTransform(t, slerp_xyzw(a.quat_xyzw, b.quat_xyzw, alpha))


class TfBuffer:
    """Frames and transforms; ``cache_time_s`` of dynamic history per edge (tf2's default is 10 s)."""

    def __init__(self, cache_time_s: float = 10.0) -> None:
        if not (cache_time_s > 0 and math.isfinite(cache_time_s)):
            raise InputError(f"cache_time_s must be a positive number of seconds, got {cache_time_s!r}")
        self.cache_time_s = float(cache_time_s)
        self._cache_ns = int(cache_time_s * 1e9)
        self._edges: dict[str, _Edge] = {}
        self.rejected = 0

    @property
    def frames(self) -> set[str]:
        """Every frame named as a parent or a child."""
        return set(self._edges) | {e.parent for e in self._edges.values()}

    def parent_of(self, frame: str) -> str | None:
        edge = self._edges.get(normalise_frame(frame))
        return edge.parent if edge else None

    def newest_ns(self, child: str) -> int | None:
        """Stamp of the newest sample of the edge above ``child`` (None: unknown or static)."""
        edge = self._edges.get(normalise_frame(child))
        if edge is None or edge.static:
            return None
        return edge.stamps_ns[-1]

    def set_transform(
        self,
        parent: str,
        child: str,
        stamp_ns: int,
        translation_m: tuple[float, float, float],
        quat_xyzw: tuple[float, float, float, float],
        *,
        static: bool = False,
    ) -> bool:
        """Insert one sample of ``T_parent_from_child``; False (and counted) if it is rejected."""
        parent, child = normalise_frame(parent), normalise_frame(child)
        vals = (*translation_m, *quat_xyzw)
        if not parent or not child or parent == child or not all(math.isfinite(v) for v in vals):
            self.rejected += 1
            return False
        n = math.sqrt(sum(q * q for q in quat_xyzw))
        if n < 1e-9:
            self.rejected += 1
            return False
        q = (quat_xyzw[0] / n, quat_xyzw[1] / n, quat_xyzw[2] / n, quat_xyzw[3] / n)
        value = RigidTransform((float(translation_m[0]), float(translation_m[1]), float(translation_m[2])), q)
        edge = self._edges.get(child)
        if edge is None or edge.parent != parent or edge.static != static:
            if edge is not None and edge.parent != parent:
                log.warning("TF frame %s changes parent from %s to %s", child, edge.parent, parent)
            edge = _Edge(parent, static)
            self._edges[child] = edge
        if static:
            edge.stamps_ns[:] = [int(stamp_ns)]
            edge.values[:] = [value]
            return True
        stamps = edge.stamps_ns
        stamp_ns = int(stamp_ns)
        if not stamps or stamp_ns > stamps[-1]:
            stamps.append(stamp_ns)
            edge.values.append(value)
        else:
            i = bisect.bisect_left(stamps, stamp_ns)
            if i < len(stamps) and stamps[i] == stamp_ns:
                edge.values[i] = value
            else:
                stamps.insert(i, stamp_ns)
                edge.values.insert(i, value)
        cutoff = stamps[-1] - self._cache_ns
        if len(stamps) > 1 and stamps[1] <= cutoff:  # keep one sample at or before the cutoff
            k = bisect.bisect_right(stamps, cutoff) - 1
            del stamps[:k]
            del edge.values[:k]
        return True

    def add_tf_message(self, msg: Any, *, static: bool) -> int:
        """Load a ``tf2_msgs/TFMessage`` (or ROS 1 ``tf/tfMessage``) object; returns how many were kept."""
        return self.add_transforms(transforms_of(msg), static=static)

    def add_transforms(self, transforms: list[Transform], *, static: bool) -> int:
        """Load (parent, child, stamp ns, translation, quat_xyzw) entries; returns how many were kept."""
        kept = 0
        for parent, child, stamp_ns, t, q in transforms:
            kept += self.set_transform(parent, child, stamp_ns, t, q, static=static)
        return kept

    def _chain(self, frame: str) -> list[str]:
        chain = [frame]
        seen = {frame}
        while (edge := self._edges.get(chain[-1])) is not None:
            if edge.parent in seen:
                log.warning("TF tree has a loop through %s", edge.parent)
                break
            chain.append(edge.parent)
            seen.add(edge.parent)
        return chain

    def _to_ancestor(self, chain: list[str], stamp_ns: int) -> tuple[TfStatus, RigidTransform, str]:
        total = RigidTransform()
        for child in chain:
            status, value = self._edges[child].at(stamp_ns)
            if status is not TfStatus.OK or value is None:
                return status, total, f"{self._edges[child].parent} <- {child}"
            total = value.compose(total)
        return TfStatus.OK, total, ""

    def lookup(self, target: str, source: str, stamp_ns: int) -> TfLookup:
        """``T_target_from_source`` at ``stamp_ns``."""
        target, source = normalise_frame(target), normalise_frame(source)
        if target == source:
            return TfLookup(TfStatus.OK, RigidTransform())
        up_s = self._chain(source)
        up_t = self._chain(target)
        common = next((f for f in up_s if f in set(up_t)), None)
        if common is None:
            return TfLookup(TfStatus.WAIT, None, f"frames {target!r} and {source!r} are not connected")
        s_edges = up_s[: up_s.index(common)]
        t_edges = up_t[: up_t.index(common)]
        st, T_anc_from_source, where = self._to_ancestor(s_edges, stamp_ns)
        if st is not TfStatus.OK:
            return TfLookup(st, None, where)
        st, T_anc_from_target, where = self._to_ancestor(t_edges, stamp_ns)
        if st is not TfStatus.OK:
            return TfLookup(st, None, where)
        return TfLookup(TfStatus.OK, T_anc_from_target.inverse().compose(T_anc_from_source))
