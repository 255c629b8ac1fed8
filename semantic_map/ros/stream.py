"""The replay stream: one pass over a bag's TF and detection topics -> map-frame detections and robot poses.

Per message, in log-time order:
- ``/tf`` and ``/tf_static`` (``tf2_msgs/TFMessage`` or ROS 1 ``tf/tfMessage``) go into a
  :class:`~semantic_map.ros.tf_buffer.TfBuffer`;
- a ``Detection3DArray`` is filtered (hypothesis, finite values, score, label map) and queued;
- after each message the queue is drained: an entry whose transform ``map <- sensor`` at its stamp is
  known leaves as map-frame :class:`~semantic_map.records.Detection` records; one whose stamp lies before
  the oldest transform kept is dropped (``tf_past``); one still waiting ``tf_wait_s`` after its arrival
  is dropped (``tf_timeout``); at the end of the bag the rest are dropped (``end_of_bag``); one of these
  whose frame has not appeared in the TF is dropped as ``unknown_frame`` instead (counted per frame) —
  all counted.
- robot poses ``map <- base_frame`` are sampled every ``pose_period_s`` of stamp time as soon as TF
  covers them.
Detections and poses that become ready together leave in stamp order, so a map sees the path and the
detections in time order. Memory: the TF cache window, the wait queue (bounded by ``tf_wait_s``) and
nothing else — the bag is never loaded.

The map frame: ``options.map_frame`` (default ``map``) must appear somewhere in the bag's TF (``/tf`` or
``/tf_static``, at any time: recorders are often started before the robot's stack, so ``/tf`` may begin
long after the bag); when it is the default and absent from the whole bag, ``odom`` is used with a warning.
A first pass reads only the TF topics, and stops as soon as the frame is found. Detections that arrive
before their transform is known wait and are dropped and counted as above.

The options and the :class:`Pose` record live in :mod:`semantic_map.ros.options`, the choices made before the
first message (detection topic, map frame, label map) in :mod:`semantic_map.ros.stream_setup`; both are
importable from here as before.
"""

from __future__ import annotations

import contextlib
import logging
import math
import struct
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..progress import Progress
from ..records import Box3D, Detection
from .depth_match import DepthMatcher
from .detections import PositionSource, SensorBox, SensorDetection, detections_from_array
from .label_map import likely_label_map
from .msgdefs import TF_MESSAGE, TF_MESSAGE_ROS1_OLD, VISION_INFO
from .options import MAX_DURATION_S, Pose, ReplayOptions, resolve_options
from .reader import BagReader
from .stream_setup import choose_label_map, choose_map_frame, find_detection_topic, tf_frames
from .summary import DropReason, ReplayStats
from .tf_buffer import TfBuffer, TfStatus, Transform, normalise_frame, transforms_of
from .topics2d import Inputs2D, find_inputs_2d

__all__ = ["MAX_DURATION_S", "Pose", "ReplayOptions", "iter_events", "open_stream", "resolve_options"]

log = logging.getLogger("semantic_map.ros")

TF_TYPES = (TF_MESSAGE, TF_MESSAGE_ROS1_OLD)
UNMAPPED_WARNING_SHARE = 0.5  # warn when more than this share of the labelled detections is unmapped


@dataclass
class _Pending:
    stamp_ns: int
    frame: str
    deadline_ns: int
    items: list[tuple[str, tuple[float, float, float], float, SensorBox | None]]  # label, position, score, box
    looked_up: bool = False  # looked up since the last TF change


def _map_quats(transform: Any, items: list[Any]) -> list[tuple[float, float, float, float]]:
    """The map-frame orientations (quat_xyzw) of the items' boxes, in order: the TF rotation times the box's
    (normalised) sensor-frame orientation; an unset (zero or non-finite) box orientation counts as the
    identity."""
    out = []
    for it in items:
        if it[3] is None:
            continue
        x, y, z, w = it[3][1]
        n = math.sqrt(x * x + y * y + z * z + w * w)
        if math.isfinite(n) and n > 1e-9:
            out.append(transform.rotate_quat((x / n, y / n, z / n, w / n)))
        else:
            out.append(transform.quat_xyzw)
    return out


class _Stream:
    def __init__(self, bag: BagReader, opts: ReplayOptions, stats: ReplayStats) -> None:
        self.bag = bag
        self.opts = opts
        self.stats = stats
        self.info_topics = [t.name for t in bag.topics if t.msgtype == VISION_INFO]
        self.labels = choose_label_map(bag, opts.label_map, self.info_topics)
        stats.label_map = self.labels.source
        self._label_cache: dict[str, str | None] = {}
        self._class_counts: Counter[str] = Counter()  # detections per class id that reached the label map
        self.depth2d: Inputs2D | None = find_inputs_2d(bag, opts)
        if self.depth2d is None:
            self.det_topic = find_detection_topic(bag, opts.detections_topic)
        else:
            self.det_topic = self.depth2d.detections
        self.tf_topics = [t.name for t in bag.topics if t.msgtype in TF_TYPES]
        self.static_topics = {t for t in self.tf_topics if t.rstrip("/").endswith("tf_static")}
        frames = tf_frames(bag, self.tf_topics, normalise_frame(opts.map_frame))
        self.map_frame = choose_map_frame(opts.map_frame, frames, bool(self.tf_topics))
        self.base_frame = normalise_frame(opts.base_frame)
        stats.detections_topic = self.det_topic
        stats.bag_messages = bag.message_count
        stats.map_frame = self.map_frame
        self.tf = TfBuffer(opts.tf_cache_s)
        self.pending: list[_Pending] = []
        self.wait_ns = int(opts.tf_wait_s * 1e9)
        self.period_ns = round(opts.pose_period_s * 1e9)
        self.next_pose_ns: int | None = None
        self._fast_detections = opts.position_source is PositionSource.AUTO  # what the direct decoder reads

    # ------------------------------------------------------------------ detections in
    def _queue(self, decoded: tuple[list[SensorDetection], int], log_ns: int) -> None:
        st = self.stats
        st.detection_messages += 1
        dets, no_hyp = decoded
        st.detections_seen += len(dets) + no_hyp
        if no_hyp:
            st.dropped[DropReason.NO_HYPOTHESIS] += no_hyp
        if not dets and not no_hyp:
            st.empty_arrays += 1
            return
        groups: dict[tuple[str, int], _Pending] = {}
        min_score = self.opts.min_score
        for d in dets:
            if not d.finite:
                st.dropped[DropReason.NON_FINITE] += 1
                continue
            if not (0.0 <= d.score <= 1.0):
                st.dropped[DropReason.BAD_SCORE] += 1
                continue
            if d.score < min_score:
                st.dropped[DropReason.LOW_SCORE] += 1
                continue
            cid = d.class_id
            self._class_counts[cid] += 1
            if cid in self._label_cache:
                label = self._label_cache[cid]
            else:
                label = self._label_cache[cid] = self.labels.resolve(cid)
            if label is None:
                st.dropped[DropReason.UNMAPPED] += 1
                st.unmapped_classes[d.class_id] += 1
                continue
            key = (normalise_frame(d.frame_id), d.stamp_ns)
            entry = groups.get(key)
            if entry is None:
                entry = groups[key] = _Pending(d.stamp_ns, key[0], log_ns + self.wait_ns, [])
            entry.items.append((label, d.position_m, d.score, d.box))
        self.pending.extend(groups.values())

    def _release(self, entry: _Pending, transform: Any, out: list[tuple[int, int, Any]]) -> None:
        import numpy as np

        pts = transform.apply(np.array([it[1] for it in entry.items], dtype=float))
        finite = np.isfinite(pts).all(axis=1).tolist()
        stamp = entry.stamp_ns / 1e9
        quats = iter(_map_quats(transform, entry.items))
        for (label, _p, score, box), q, ok in zip(entry.items, pts.tolist(), finite, strict=True):
            quat = None if box is None else next(quats)
            if not ok:
                self.stats.dropped[DropReason.NON_FINITE] += 1
                continue
            centre = (q[0], q[1], q[2])
            mbox = None if box is None or quat is None else Box3D.make(centre, box[0], quat)
            out.append((entry.stamp_ns, 1, Detection.make(label, centre, score, stamp, mbox)))

    def _drop_waiting(self, entry: _Pending, reason: DropReason) -> None:
        """Drop an entry that waited in vain: as ``unknown_frame`` (counted per frame) when its frame has not
        appeared in the TF so far, else for ``reason``."""
        n = len(entry.items)
        if entry.frame != self.map_frame and entry.frame not in self.tf.frames:
            self.stats.dropped[DropReason.UNKNOWN_FRAME] += n
            self.stats.unknown_frames[entry.frame] += n
        else:
            self.stats.dropped[reason] += n

    def _drain(self, now_ns: int | None, out: list[tuple[int, int, Any]], tf_changed: bool = True) -> None:
        """Release or drop queued detections; ``now_ns`` None means the bag has ended. Without new TF
        (``tf_changed`` False) only the newest entries are looked up; the others only face their deadline."""
        if not self.pending:
            return
        keep: list[_Pending] = []
        for entry in self.pending:
            if not tf_changed and entry.looked_up:
                if now_ns is not None and now_ns > entry.deadline_ns:
                    self._drop_waiting(entry, DropReason.TF_TIMEOUT)
                else:
                    keep.append(entry)
                continue
            entry.looked_up = True
            res = self.tf.lookup(self.map_frame, entry.frame, entry.stamp_ns)
            if res.status is TfStatus.OK:
                self._release(entry, res.transform, out)
                continue
            if res.status is TfStatus.PAST:
                self.stats.dropped[DropReason.TF_PAST] += len(entry.items)
            elif now_ns is None:
                self._drop_waiting(entry, DropReason.END_OF_BAG)
            elif now_ns > entry.deadline_ns:
                self._drop_waiting(entry, DropReason.TF_TIMEOUT)
                log.debug("dropping %d detections at %d: %s", len(entry.items), entry.stamp_ns, res.detail)
            else:
                keep.append(entry)
        self.pending = keep

    # ------------------------------------------------------------------ poses
    def _poses(self, out: list[tuple[int, int, Any]]) -> None:
        if self.next_pose_ns is None:
            return
        tf, period = self.tf, self.period_ns
        while True:
            t = self.next_pose_ns
            res = tf.lookup(self.map_frame, self.base_frame, t)
            if res.status is TfStatus.WAIT:
                return
            self.next_pose_ns = t + period
            if res.status is TfStatus.OK and res.transform is not None:
                x, y, z = res.transform.translation_m
                out.append((t, 0, Pose(t / 1e9, (x, y, z))))
                self.stats.poses += 1

    def _tf(self, transforms: list[Transform], static: bool) -> None:
        self.stats.tf_messages += 1
        before = self.tf.rejected
        self.tf.add_transforms(transforms, static=static)
        self.stats.tf_rejected += self.tf.rejected - before
        if self.next_pose_ns is None and not static and transforms:
            first = min(tr[2] for tr in transforms)
            self.next_pose_ns = -(-first // self.period_ns) * self.period_ns  # first grid point >= first

    def _decode(self, conn: Any, raw: bytes, is_det: bool) -> Any:
        """Detections (list, no-hypothesis count) or transforms of one raw message; None if undecodable.

        The direct decoder serves the shipped layouts; anything else (or a message it cannot parse) goes
        through rosbags."""
        fast = self.bag.fast_decoder(conn.msgtype) if (not is_det or self._fast_detections) else None
        if fast is not None:
            try:
                return fast(raw)
            except (struct.error, ValueError, UnicodeDecodeError, IndexError):
                pass
        msg = self.bag.deserialize(conn, raw)
        if msg is None:
            return None
        return detections_from_array(msg, self.opts.position_source) if is_det else transforms_of(msg)

    def _warn_if_mostly_unmapped(self) -> None:
        """One warning when more than UNMAPPED_WARNING_SHARE of the labelled detections were unmapped, naming
        the shipped label map that maps most of them (the usual cause: the wrong map for the detector)."""
        unmapped = self.stats.dropped[DropReason.UNMAPPED]
        labelled = sum(self._class_counts.values())
        if labelled == 0 or unmapped <= UNMAPPED_WARNING_SHARE * labelled:
            return
        likely = likely_label_map(self._class_counts, exclude=self.labels.source)
        if likely is not None and likely[1] > labelled - unmapped:
            hint = f"the shipped map {likely[0]!r} maps {likely[1]}: replay with --label-map {likely[0]}"
        else:
            hint = "no shipped map fits them better: give the detector's own label map (--label-map FILE)"
        log.warning(
            "%d of %d detections (%.0f %%) have class ids the label map %r does not map; %s",
            unmapped, labelled, 100.0 * unmapped / labelled, self.labels.source, hint,
        )  # fmt: skip

    # ------------------------------------------------------------------ the loop
    def _handle_2d(self, matcher: DepthMatcher, conn: Any, raw: bytes, log_ns: int) -> None:
        """A 2D detection, depth image or CameraInfo message: what it makes ready goes into the queue."""
        inputs = self.depth2d
        assert inputs is not None
        fast = self.bag.fast_decoder(conn.msgtype) if conn.topic != inputs.camera_info else None
        if fast is not None:  # the detections, or an uncompressed depth image
            try:
                fields = fast(raw)
            except (struct.error, ValueError, UnicodeDecodeError, IndexError):
                pass
            else:
                if conn.topic == inputs.detections:
                    ready = matcher.on_boxes(fields, log_ns)
                else:
                    t_ns, frame, pixels = fields
                    ready = matcher.on_image(t_ns, frame, pixels, log_ns)
                for decoded in ready:
                    self._queue(decoded, log_ns)
                return
        msg = self.bag.deserialize(conn, raw)
        if msg is None:
            matcher.expire(log_ns)
            return
        if conn.topic == inputs.detections:
            ready = matcher.on_detections(msg, log_ns)
        elif conn.topic == inputs.depth:
            ready = matcher.on_depth(msg, log_ns)
        else:
            ready = matcher.on_camera_info(msg, log_ns)
        for decoded in ready:
            self._queue(decoded, log_ns)

    def events(self, progress: bool) -> Iterator[Detection | Pose]:
        topics = {self.det_topic, *self.tf_topics, *self.info_topics}  # VisionInfo: read (counted), not used
        matcher: DepthMatcher | None = None
        topics_2d: set[str] = set()
        if self.depth2d is not None:
            topics_2d = {self.depth2d.detections, self.depth2d.depth, self.depth2d.camera_info}
            topics |= topics_2d
            matcher = DepthMatcher(self.stats, self.depth2d.depth_msgtype, self.opts.depth_tolerance_s,
                                   self.opts.tf_wait_s)  # fmt: skip
        total = self.bag.count(topics)
        out: list[tuple[int, int, Any]] = []
        with Progress(total, "replay", unit="msg", enabled=progress) as bar:
            pending_updates = 0
            det_topic, static_topics, tf_set = self.det_topic, self.static_topics, set(self.tf_topics)
            for conn, log_ns, raw in self.bag.raw_messages(topics):
                self.stats.messages_read += 1
                if matcher is not None and conn.topic in topics_2d:
                    self._handle_2d(matcher, conn, raw, log_ns)
                    self._drain(log_ns, out, tf_changed=False)
                    if out:
                        out.sort(key=lambda e: (e[0], e[1]))
                        yield from (item[2] for item in out)
                        out.clear()
                    pending_updates += 1
                    continue
                if matcher is not None:
                    matcher.expire(log_ns)
                is_det = conn.topic == det_topic
                decoded = self._decode(conn, raw, is_det) if is_det or conn.topic in tf_set else None
                if decoded is not None:
                    if is_det:
                        self._queue(decoded, log_ns)
                    else:
                        self._tf(decoded, conn.topic in static_topics)
                        self._poses(out)
                self._drain(log_ns, out, tf_changed=not is_det)
                if out:
                    out.sort(key=lambda e: (e[0], e[1]))
                    for item in out:
                        yield item[2]
                    out.clear()
                pending_updates += 1
                if pending_updates >= 256:
                    bar.update(pending_updates)
                    pending_updates = 0
            bar.update(pending_updates)
            if matcher is not None:
                matcher.finish()
            self._drain(None, out)
            out.sort(key=lambda e: (e[0], e[1]))
            for item in out:
                yield item[2]
        self.stats.undecodable.update(self.bag.undecodable)
        self._warn_if_mostly_unmapped()
        if self.stats.poses == 0 and self.tf_topics:
            log.warning("no robot trajectory: frame %r never connected to %r", self.base_frame, self.map_frame)


@contextlib.contextmanager
def open_stream(path: str | Path, options: ReplayOptions, stats: ReplayStats) -> Iterator[_Stream]:
    """Open the bag and set the stream up (detection topic, map frame): bad bags fail here, before any
    message is read. ``stream.events(progress)`` then yields the detections and poses."""
    with BagReader(path) as bag:
        yield _Stream(bag, options, stats)


def iter_events(
    path: str | Path, options: ReplayOptions, stats: ReplayStats, *, progress: bool = False
) -> Iterator[Detection | Pose]:
    """Map-frame detections and robot poses of the bag at ``path``, in time order (see module doc)."""
    with open_stream(path, options, stats) as stream:
        yield from stream.events(progress)
