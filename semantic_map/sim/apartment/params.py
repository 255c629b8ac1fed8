"""Every quantity of the apartment simulation, named, documented, with its default.

Four frozen records: :class:`ApartmentParams` (the world), :class:`CameraParams` (the RGB-D camera),
:class:`SensorParams` (the object detector built on its renders), :class:`DriveParams` (the robot and its
exploration path) and :class:`RecordParams` (rates and what goes into the bag). Lengths are metres, angles
radians unless the name says ``_deg``, rates Hz, times seconds. The papers give none of these: each is our
reconstruction of an ordinary indoor robot (a RealSense-class camera on a 1.25 m mast, a 0.5 m/s base).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from enum import StrEnum

from ...errors import InputError
from ...layout import LayoutParams

__all__ = ["HOME_ROOMS", "ApartmentKind", "ApartmentParams", "CameraParams", "DriveParams", "RecordParams",
           "SensorParams", "small_apartment"]

IntRange = tuple[int, int]


def _check_positive(obj: object, names: tuple[str, ...]) -> None:
    for name in names:
        v = getattr(obj, name)
        if isinstance(v, bool) or not isinstance(v, int | float) or not (math.isfinite(v) and v > 0):
            raise InputError(f"{type(obj).__name__}.{name} must be a finite number > 0, got {v!r}")


def _check_probability(obj: object, names: tuple[str, ...]) -> None:
    for name in names:
        v = getattr(obj, name)
        if isinstance(v, bool) or not isinstance(v, int | float) or not (0.0 <= v <= 1.0):
            raise InputError(f"{type(obj).__name__}.{name} must be a probability in [0, 1], got {v!r}")


class ApartmentKind(StrEnum):
    """What the apartment is: offices and kitchens (the paper's study), or a home."""

    OFFICE = "office"
    HOME = "home"

    @property
    def vocabulary(self) -> str:
        """The name of the shipped vocabulary its rooms and objects are typed in."""
        return "places" if self is ApartmentKind.OFFICE else "home"


# A home's rooms besides its bedrooms: a living room, a bathroom, a kitchen and a study (an office).
HOME_ROOMS: tuple[str, ...] = ("living_room", "bathroom", "kitchen", "office")


@dataclass(frozen=True)
class ApartmentParams:
    """The world: a straight corridor along x with rooms on both sides, each with one door to it.

    offices, kitchens: (low, high) number of rooms of each type, drawn uniformly (inclusive).
    corridor_width_m: clear width of the corridor.
    wall_thickness_m: every wall between two spaces; outer walls are half as thick.
    wall_height_m: height of the walls (there is no ceiling: the renderer sees the sky colour above).
    door_height_m: clear height of a door opening (a lintel closes the wall above).
    corridor_margin_m: the corridor runs this far past the first and the last room (an entrance hall: the
      robot starts there and sees the first door from far enough to recognise it whole).
    layout: the room-layout model that furnishes each room (``semantic_map.layout``); every room gets one
      door, turned to face the corridor.
    kind: ``office`` (offices and kitchens, the fields above) or ``home``: ``bedrooms`` (low, high)
      bedrooms and one room of each type of ``home_rooms``, furnished by the home layout model
      (:func:`semantic_map.layout.generate_home_room`); the corridor is the home's hall.
    """

    offices: IntRange = (2, 3)
    kitchens: IntRange = (2, 3)
    corridor_width_m: float = 1.8
    wall_thickness_m: float = 0.12
    wall_height_m: float = 2.6
    door_height_m: float = 2.1
    corridor_margin_m: float = 3.0
    layout: LayoutParams = field(default_factory=LayoutParams)
    kind: ApartmentKind = ApartmentKind.OFFICE
    bedrooms: IntRange = (1, 2)
    home_rooms: tuple[str, ...] = HOME_ROOMS

    def __post_init__(self) -> None:
        try:
            object.__setattr__(self, "kind", ApartmentKind(self.kind))
        except ValueError:
            raise InputError(f"ApartmentParams.kind must be one of {', '.join(k.value for k in ApartmentKind)}, "
                             f"got {self.kind!r}") from None
        for name in ("offices", "kitchens", "bedrooms"):
            lo, hi = getattr(self, name)
            if not (isinstance(lo, int) and isinstance(hi, int) and 1 <= lo <= hi <= 8):
                raise InputError(f"ApartmentParams.{name} must be a range (low, high) with 1 <= low <= high <= 8, "
                                 f"got {getattr(self, name)!r}")
        if self.kind is ApartmentKind.HOME:
            from ...vocabulary import load_home_vocabulary

            types = load_home_vocabulary().place_types
            for t in self.home_rooms:
                if t not in types:
                    raise InputError(f"ApartmentParams.home_rooms names {t!r}, which is no place type of the home "
                                     f"vocabulary; use some of {', '.join(types)}")
        _check_positive(self, ("corridor_width_m", "wall_thickness_m", "wall_height_m", "door_height_m",
                               "corridor_margin_m"))
        if self.door_height_m >= self.wall_height_m:
            raise InputError(f"ApartmentParams.door_height_m ({self.door_height_m}) must be below the wall height "
                             f"({self.wall_height_m})")
        if self.corridor_width_m < 1.2:
            raise InputError(f"ApartmentParams.corridor_width_m must be at least 1.2 m so the robot can turn into "
                             f"the doors, got {self.corridor_width_m}")


def small_apartment(kind: ApartmentKind | str = ApartmentKind.OFFICE) -> ApartmentParams:
    """Two small single offices and two small kitchens (for tests and quick runs); of ``kind`` home: a
    bedroom and a bathroom."""
    if ApartmentKind(kind) is ApartmentKind.HOME:
        return ApartmentParams(kind=ApartmentKind.HOME, bedrooms=(1, 1), home_rooms=("bathroom",))
    layout = LayoutParams(
        open_plan_probability=0.0, single_office_size_m=((3.0, 3.4), (3.6, 4.2)),
        single_office_work_spaces=(1, 2), single_office_meeting_probability=0.0,
        kitchen_size_m=((3.0, 3.4), (3.4, 4.2)), galley_probability=0.0,
    )  # fmt: skip
    return ApartmentParams(offices=(2, 2), kitchens=(2, 2), layout=layout)


@dataclass(frozen=True)
class CameraParams:
    """The RGB-D camera on the robot's mast (REP-103: camera_link x forward; the optical frame z forward).

    width, height: image size in pixels; hfov_deg: horizontal field of view (the vertical one follows from
    the aspect ratio, square pixels).
    mount_xyz_m: ``camera_link`` in ``base_link``; pitch_rad: nose-down tilt about the camera's y axis.
    min_depth_m, max_depth_m: the depth sensor returns nothing nearer or farther.
    depth_noise_at_1m_m: per-pixel depth noise, standard deviation ``k * depth**2`` (stereo/structured light).
    """

    width: int = 640
    height: int = 480
    hfov_deg: float = 60.0
    mount_xyz_m: tuple[float, float, float] = (0.12, 0.0, 1.25)
    pitch_rad: float = math.radians(8.0)
    min_depth_m: float = 0.2
    max_depth_m: float = 8.0
    depth_noise_at_1m_m: float = 0.002

    def __post_init__(self) -> None:
        if not (isinstance(self.width, int) and isinstance(self.height, int) and self.width >= 16
                and self.height >= 16):
            raise InputError(f"CameraParams width/height must be integers >= 16, got {self.width}x{self.height}")
        if not (10.0 <= self.hfov_deg <= 150.0):
            raise InputError(f"CameraParams.hfov_deg must lie in [10, 150], got {self.hfov_deg!r}")
        _check_positive(self, ("min_depth_m", "max_depth_m"))
        if self.min_depth_m >= self.max_depth_m:
            raise InputError("CameraParams.min_depth_m must be below max_depth_m")
        if self.depth_noise_at_1m_m < 0:
            raise InputError(f"CameraParams.depth_noise_at_1m_m must be >= 0, got {self.depth_noise_at_1m_m!r}")

    @property
    def fx_px(self) -> float:
        return (self.width / 2) / math.tan(math.radians(self.hfov_deg) / 2)

    @property
    def vfov_deg(self) -> float:
        return math.degrees(2 * math.atan((self.height / 2) / self.fx_px))


@dataclass(frozen=True)
class SensorParams:
    """The object detector run on each depth + segmentation frame.

    An object is *visible* when at least ``min_pixels`` of its segment have a depth return. Its position is
    the centre of the box spanned by the ``trim_percent``..``100 - trim_percent`` percentiles of its
    back-projected pixels (at most ``max_points`` of them, drawn at random), in the optical frame, plus a
    Gaussian jitter of ``position_sigma_m`` per axis; so a half-hidden table is placed at its visible half,
    and a box's estimate sits on its visible faces. An object whose nearest visible points (the
    ``trim_percent`` percentile of the points' distances) lie beyond ``max_range_m`` is not detected.

    Score: ``score_min + (score_max - score_min) * (1 - exp(-pixels / score_pixels))`` plus Gaussian noise
    ``score_sigma``, clipped to [0.01, 0.99]: small or barely visible objects score low.
    Misses: a visible object goes unreported with probability
    ``miss_probability_large + (miss_probability - miss_probability_large) * exp(-pixels / score_pixels)``
    (small segments are missed more often than big ones); doors with ``door_miss_probability``.
    Doors are recognised only in (nearly) full view: the visible points must span at least
    ``door_min_extent`` of the door's width and of its height (a lone jamb or the lower half of a frame is
    no door), so a door's estimate is the centre of its opening.
    Confusion (:mod:`semantic_map.sim.apartment.confusion`): an object that has look-alike types is
    *confusable* with ``confusable_probability`` (drawn once per object: a detector's confusions stick to
    instances and views, they are not coin flips per frame); a confusable object's detections carry one
    fixed look-alike label with ``confusion_rate`` each, and score lower.
    False positives: Poisson(``false_positives_per_frame``) per frame, a uniformly drawn object type at a
    random depth pixel, scored U(``false_positive_score``).
    Doorway: while the robot's base is within ``doorway_suppression_m`` of a door (that door is then open),
    object detections are suppressed and doors alone are reported. The mapping layer fixes an object's
    place by the room the robot is in when it first sees it (rooms from door crossings, docs/design.md), so a
    glimpse into a room before the crossing would put that room's objects into the corridor; a real robot
    passing a door pauses its object detector the same way. Keep it at least
    ``DriveParams.door_open_radius_m``: then no object is ever reported through an open door.
    """

    min_pixels: int = 40
    max_points: int = 600
    trim_percent: float = 5.0
    position_sigma_m: float = 0.02
    max_range_m: float = 5.0
    score_min: float = 0.45
    score_max: float = 0.97
    score_pixels: float = 800.0
    score_sigma: float = 0.04
    miss_probability: float = 0.15
    miss_probability_large: float = 0.02
    door_miss_probability: float = 0.05
    door_min_extent: float = 0.8
    confusable_probability: float = 0.05
    confusion_rate: float = 0.5
    false_positives_per_frame: float = 0.01
    false_positive_score: tuple[float, float] = (0.3, 0.7)
    doorway_suppression_m: float = 1.1

    def __post_init__(self) -> None:
        _check_positive(self, ("min_pixels", "max_points", "max_range_m", "score_pixels", "doorway_suppression_m"))
        _check_probability(self, ("miss_probability", "miss_probability_large", "door_miss_probability",
                                  "confusable_probability", "confusion_rate", "door_min_extent"))
        if not (0.0 <= self.trim_percent < 50.0):
            raise InputError(f"SensorParams.trim_percent must lie in [0, 50), got {self.trim_percent!r}")
        if not (0.0 <= self.score_min <= self.score_max <= 1.0):
            raise InputError("SensorParams needs 0 <= score_min <= score_max <= 1")
        lo, hi = self.false_positive_score
        if not (0.0 <= lo <= hi <= 1.0):
            raise InputError(f"SensorParams.false_positive_score must be a range in [0, 1], got {(lo, hi)!r}")
        for name in ("position_sigma_m", "score_sigma", "false_positives_per_frame"):
            if getattr(self, name) < 0:
                raise InputError(f"SensorParams.{name} must be >= 0, got {getattr(self, name)!r}")


@dataclass(frozen=True)
class DriveParams:
    """The robot base and its exploration path.

    robot_radius_m: the base's footprint (a disc); clearance_m: extra free space kept around it;
    grid_m: cell size of the occupancy grid the path is planned on.
    speed_mps, yaw_rate_rps: it drives straight segments and turns in place.
    viewpoint_spacing_m: each room is covered by viewpoints about this far apart (at least one); at each
      the robot turns a full circle.
    door_open_radius_m: a door opens when the base comes this close and is closed otherwise (closed doors
      keep the robot from seeing into rooms it is not in); the path stops 0.96 m from a door in the
      corridor (half the corridor plus half a wall), so it must exceed that.
    enter_m: the path goes this far straight through each door before it turns (>= doorway suppression).
    """

    robot_radius_m: float = 0.25
    clearance_m: float = 0.05
    grid_m: float = 0.05
    speed_mps: float = 0.5
    yaw_rate_rps: float = 0.8
    viewpoint_spacing_m: float = 2.6
    door_open_radius_m: float = 1.1
    enter_m: float = 1.5

    def __post_init__(self) -> None:
        _check_positive(self, tuple(f.name for f in fields(self) if f.name != "clearance_m"))
        if self.clearance_m < 0:
            raise InputError(f"DriveParams.clearance_m must be >= 0, got {self.clearance_m!r}")


@dataclass(frozen=True)
class RecordParams:
    """What the bag holds, and at which rates (simulated time).

    camera_hz: rendered frames (one Detection3DArray each); the ``frames`` option of the simulation
      overrides it with K frames spread evenly over the whole path.
    tf_hz: ``odom -> base_link``; map_odom_hz: ``map -> odom``; detection_latency_s: a detection array is
      logged this long after its image (the stamp is the image's time).
    odometry_drift: odometry accumulates an error of ``drift_per_m`` metres (and ``drift_rad_per_m``) per
      metre driven; the localiser's ``map -> odom`` corrects it up to a smooth residual of amplitude
      ``residual_m`` / ``residual_rad``, so map-frame detections carry that residual. Off: odometry is
      exact and ``map -> odom`` is the identity.
    pointcloud: also write ``sensor_msgs/PointCloud2`` (xyz of every ``pointcloud_stride``-th pixel).
    start_s: the bag's first stamp (Unix seconds).
    detections: ``3d`` writes ``Detection3DArray``; ``2d`` writes what a 2D detector and an RGB-D camera give:
      ``Detection2DArray`` (boxes from the segmentation render), the depth image (16UC1, mm) and CameraInfo.
    depth_scale: with ``2d``, the depth image (and its CameraInfo) is the render downsampled by this
      integer factor (every ``depth_scale``-th pixel): 2 turns 640x480 into 320x240, a quarter of the bytes.
    """

    camera_hz: float = 4.0
    tf_hz: float = 30.0
    map_odom_hz: float = 10.0
    detection_latency_s: float = 0.05
    odometry_drift: bool = False
    drift_per_m: float = 0.02
    drift_rad_per_m: float = 0.005
    residual_m: float = 0.03
    residual_rad: float = 0.005
    pointcloud: bool = False
    pointcloud_stride: int = 8
    start_s: float = 1_700_000_000.0
    detections: str = "3d"
    depth_scale: int = 2

    def __post_init__(self) -> None:
        _check_positive(self, ("camera_hz", "tf_hz", "map_odom_hz", "pointcloud_stride", "start_s"))
        if self.detections not in ("3d", "2d"):
            raise InputError(f"RecordParams.detections must be '3d' or '2d', got {self.detections!r}")
        scale = self.depth_scale
        if isinstance(scale, bool) or not isinstance(scale, int) or not 1 <= scale <= 8:
            raise InputError(f"RecordParams.depth_scale must be an integer in 1..8, got {self.depth_scale!r}")
        for name in ("detection_latency_s", "drift_per_m", "drift_rad_per_m", "residual_m", "residual_rad"):
            if getattr(self, name) < 0:
                raise InputError(f"RecordParams.{name} must be >= 0, got {getattr(self, name)!r}")
