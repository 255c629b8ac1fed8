"""A live (or recorded) Rerun view of a map as it grows during a replay.

:class:`RerunMapLogger` is a replay observer (``replay(..., observer=logger)``): it is called with the map and
each event (a detection or a robot pose) after the map took it, and logs on the timeline ``bag_time`` (the
bag's own stamps, as timestamps):

- ``world/detections``: the current frame's detections (points labelled with their type), per frame;
- ``world/robot/pose`` (a point) per pose, and ``world/robot/path`` (the path so far);
- every ``map_period_s`` of bag time and at the end, the map: ``world/objects`` (boxes — the object's box
  where the map knows it, else a cube of ``DEFAULT_HALF_SIZE_M`` — coloured by their group's concept),
  ``world/groups`` (each group's hull at floor height, labelled with its concept; classified groups only),
  ``world/places`` (each place's outline labelled with its type and posterior) and ``world/doors``.

With a path it writes a ``.rrd`` recording (to a temporary file renamed over the target on ``close``);
without one it spawns the Rerun viewer (``spawn=True``). rerun-sdk is the ``live`` extra.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from ..extras import Extra, import_extra
from ..records import Detection
from ..viz.topdown import concept_colour
from .graph import to_networkx

__all__ = ["DEFAULT_HALF_SIZE_M", "TIMELINE", "RerunMapLogger"]

TIMELINE = "bag_time"
DEFAULT_HALF_SIZE_M = 0.12
_FLOOR_Z_M = 0.02


def _rgb(concept: str | None) -> tuple[int, int, int]:
    r, g, b = concept_colour(concept)
    return (round(255 * r), round(255 * g), round(255 * b))


class RerunMapLogger:
    """Log a replay into a Rerun recording (``path``) or a spawned viewer (module docstring)."""

    def __init__(
        self, path: str | os.PathLike[str] | None = None, *, spawn: bool = False, map_period_s: float = 0.5,
        feature: str = "replay --rerun",
    ) -> None:  # fmt: skip
        self._rr = rr = import_extra("rerun", Extra.LIVE, feature)
        self.rec = rr.RecordingStream("semantic_map")
        self.target = None if path is None else Path(path)
        self._tmp: Path | None = None
        if self.target is not None:
            self.target.parent.mkdir(parents=True, exist_ok=True)
            # a name of our own beside the target (rerun creates the file, with the usual permissions)
            self._tmp = self.target.with_name(f".{self.target.name}.{os.getpid()}.{id(self):x}.tmp.rrd")
            self.rec.save(str(self._tmp))
        elif spawn:
            self.rec.spawn()
        self.map_period_s = float(map_period_s)
        self._next_map_s: float | None = None
        self._frame_stamp: float | None = None
        self._frame: list[Detection] = []
        self._path: list[tuple[float, float, float]] = []
        self._last_stamp: float | None = None
        self.rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)

    # ------------------------------------------------------------------ the observer
    def __call__(self, smap: Any, event: Any) -> None:
        stamp = self._last_stamp = float(event.stamp)
        if isinstance(event, Detection):
            if self._frame_stamp is not None and stamp != self._frame_stamp:
                self._log_frame()
            self._frame_stamp = stamp
            self._frame.append(event)
        else:
            self._path.append(tuple(float(v) for v in event.position))  # type: ignore[arg-type]
            self._time(stamp)
            rr = self._rr
            self.rec.log("world/robot/pose", rr.Points3D([self._path[-1]], radii=0.12, colors=[(20, 20, 20)]))
        if self._next_map_s is None:
            self._next_map_s = stamp
        if stamp >= self._next_map_s:
            self._time(stamp)
            self.log_map(smap)
            self._next_map_s = stamp + self.map_period_s

    def _time(self, stamp: float) -> None:
        self.rec.set_time(TIMELINE, timestamp=stamp)

    def _log_frame(self) -> None:
        if not self._frame or self._frame_stamp is None:
            return
        rr = self._rr
        self._time(self._frame_stamp)
        self.rec.log("world/detections", rr.Points3D(
            [d.position for d in self._frame], radii=0.05, colors=[(230, 60, 30)],
            labels=[d.label for d in self._frame], show_labels=False,
        ))  # fmt: skip
        self._frame = []

    # ------------------------------------------------------------------ the map
    def log_map(self, smap: Any) -> None:
        """Log the map's objects, groups, places, doors and the path at the current time."""
        rr = self._rr
        g = to_networkx(smap)
        nodes = dict(g.nodes(data=True))
        objects = [a for a in nodes.values() if a["kind"] == "object"]
        if objects:
            centres, halves, quats, colours, labels = [], [], [], [], []
            for a in objects:
                box = a.get("box")
                centres.append(box["center"] if box else a["position"])
                halves.append([s / 2 for s in box["size_m"]] if box else [DEFAULT_HALF_SIZE_M] * 3)
                quats.append(rr.Quaternion(xyzw=box["quat_xyzw"] if box else (0.0, 0.0, 0.0, 1.0)))
                group = nodes.get(f"group/{a['group']}") if a.get("group") is not None else None
                colours.append(_rgb(group.get("concept") if group else None))
                labels.append(a["label"])
            self.rec.log("world/objects", rr.Boxes3D(centers=centres, half_sizes=halves, quaternions=quats,
                                                     colors=colours, labels=labels, show_labels=False))  # fmt: skip
        groups = [a for a in nodes.values() if a["kind"] == "group" and a.get("concept") and len(a["hull"]) >= 2]
        if groups:
            self.rec.log("world/groups", rr.LineStrips3D(
                [[(x, y, _FLOOR_Z_M) for x, y in (*a["hull"], a["hull"][0])] for a in groups],
                colors=[_rgb(a["concept"]) for a in groups], labels=[a["concept"] for a in groups], radii=0.02,
            ))  # fmt: skip
        places = [a for a in nodes.values() if a["kind"] == "place" and len(a["polygon"]) >= 3]
        if places:
            self.rec.log("world/places", rr.LineStrips3D(
                [[(x, y, 0.0) for x, y in (*a["polygon"], a["polygon"][0])] for a in places],
                colors=[(90, 90, 90)] * len(places), radii=0.03,
                labels=[f"place {a['id']}: {a['type']} {a['posterior'].get(a['type'], 0.0):.2f}"
                        if a["type"] != "unknown" else f"place {a['id']}: unknown" for a in places],
            ))  # fmt: skip
        doors = list(smap.doors)
        if doors:
            self.rec.log("world/doors", rr.Points3D([d.position for d in doors], radii=0.15, colors=[(140, 80, 20)]))
        if len(self._path) >= 2:
            self.rec.log("world/robot/path", rr.LineStrips3D([self._path], radii=0.02, colors=[(60, 60, 60)]))

    def close(self, smap: Any | None = None) -> Path | None:
        """Log the last frame and (given ``smap``) the final map, finish the recording; the ``.rrd`` written."""
        self._log_frame()
        if smap is not None:
            if self._last_stamp is not None:
                self._time(self._last_stamp)
            self.log_map(smap)
        self.rec.flush()
        self.rec.disconnect()
        if self._tmp is not None and self.target is not None:
            os.replace(self._tmp, self.target)
            return self.target
        return None

    def abort(self) -> None:
        """Stop recording and remove the unfinished ``.rrd`` (a replay that failed)."""
        self.rec.disconnect()
        if self._tmp is not None:
            self._tmp.unlink(missing_ok=True)
