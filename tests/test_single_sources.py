"""One trajectory, one TF message builder, one detection builder, one yaw-to-quaternion: a second copy of
any fails here.

Scans the package and tools/ for the signs of a copy: a class named ``*Trajectory``, a
``TransformStamped`` or ``TFMessage`` built by hand, a ``Detection3D`` or object hypothesis built by hand,
a half-angle sine or cosine (how a yaw becomes a quaternion by hand), or scipy asked for a rotation about z
directly.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "semantic_map"

TRAJECTORY = re.compile(r"^\s*class\s+\w*Trajectory\b", re.M)
TF_BUILT = re.compile(
    r"TransformStamped[\"']|TF_MESSAGE\s*,\s*transforms\s*=|tf2_msgs/msg/TFMessage[\"']\s*,\s*transforms"
)
HALF_ANGLE = re.compile(r"\b(?:sin|cos)\(\s*[^()]*(?:\([^()]*\))?[^()]*/\s*2(?:\.0)?\s*\)|\b(?:sin|cos)\(\s*0?\.5\s*\*")
DETECTION_BUILT = re.compile(r"[\"']vision_msgs/msg/(?:Detection3D|ObjectHypothesisWithPose)[\"']")
SCIPY_YAW = re.compile(r"from_euler\(\s*[\"'][zZ][\"']")

THE_ONE = {
    "trajectory": {"semantic_map/sim/mobile_base.py"},
    "tf builder": {"semantic_map/ros/writer.py"},
    "detection builder": {"semantic_map/ros/msgs3d.py"},
    "half angle": {
        "semantic_map/rotations.py",  # its docstring states w = cos(a / 2)
        "semantic_map/sim/tabletop/formations.py",  # a tilt about a horizontal axis, not a yaw
    },
    "scipy yaw": {"semantic_map/rotations.py"},
}


def _sources(*roots: Path) -> list[tuple[str, str]]:
    return [(str(p.relative_to(ROOT)), p.read_text()) for r in roots for p in sorted(r.rglob("*.py"))]


def _offenders(pattern: re.Pattern[str], sources: list[tuple[str, str]], allowed: set[str]) -> list[str]:
    return [f"{name}: {m.group(0).strip()!r}" for name, text in sources if name not in allowed
            for m in pattern.finditer(text)]  # fmt: skip


@pytest.mark.parametrize(
    ("what", "pattern", "roots"),
    [
        ("trajectory", TRAJECTORY, (PACKAGE, ROOT / "tools")),
        ("tf builder", TF_BUILT, (PACKAGE, ROOT / "tools")),
        ("detection builder", DETECTION_BUILT, (PACKAGE, ROOT / "tools")),
        ("half angle", HALF_ANGLE, (PACKAGE, ROOT / "tools")),
        ("scipy yaw", SCIPY_YAW, (PACKAGE,)),
    ],
)
def test_one_source(what: str, pattern: re.Pattern[str], roots: tuple[Path, ...]) -> None:
    bad = _offenders(pattern, _sources(*roots), THE_ONE[what])
    assert not bad, (f"a second {what} appeared; use the one in {sorted(THE_ONE[what])[0]} "
                     "(semantic_map.rotations / sim.mobile_base / ros.writer.make_transform / ros.msgs3d): "
                     f"{bad}")  # fmt: skip


def test_the_ones_exist_and_the_patterns_catch_copies() -> None:
    """The allowed files hold what the patterns look for, and each pattern catches the copies it is for."""
    src = dict(_sources(PACKAGE))
    assert TRAJECTORY.search(src["semantic_map/sim/mobile_base.py"])
    assert TF_BUILT.search(src["semantic_map/ros/writer.py"])
    assert DETECTION_BUILT.search(src["semantic_map/ros/msgs3d.py"])
    assert DETECTION_BUILT.search('make_message(st, "vision_msgs/msg/Detection3D", header=h, results=[hyp])')
    assert SCIPY_YAW.search('Rotation.from_euler("z", yaw)')
    copies = [
        "    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))",
        "q = (np.cos(0.5 * yaw), 0, 0, np.sin(0.5 * yaw))",
        "(0.0, math.sin(cam_p.pitch_rad / 2), 0.0, math.cos(cam_p.pitch_rad / 2))",
    ]
    assert all(HALF_ANGLE.search(c) for c in copies)
    assert TF_BUILT.search('make_message(store, "geometry_msgs/msg/TransformStamped", header=h)')
    assert TF_BUILT.search("make_message(st, TF_MESSAGE, transforms=[tr])")
    assert TRAJECTORY.search("@dataclass\nclass WalkTrajectory:\n")
