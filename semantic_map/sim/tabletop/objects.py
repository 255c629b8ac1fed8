"""The 60 tabletop objects: geometry and physics per object, and the rule that names their adjectives.

Pure numpy: the catalogue is data; :mod:`semantic_map.sim.tabletop.mjcf` turns it into MuJoCo bodies.

Each noun has 10 objects. Per noun, the adjective labels are first drawn balanced over the combinations the
noun allows (a plate is always short and thin, a ball cannot be tall and thin, a box is always edgy ...);
then geometry and physics are drawn *on the correct side* of the rule's thresholds with a gap, so the label
that :func:`adjectives_of` reads back from the properties is unambiguous. The labels in the dataset are
always those of :func:`adjectives_of` (the rule), never the draw.

The rule (:class:`AdjectiveRule`, thresholds are parameters):

- **hard** if the contact stiffness ``stiffness_n_per_m`` >= ``hard_min_stiffness_n_per_m``, else soft (the
  MJCF builder turns the stiffness into MuJoCo's solref/solimp for the object's mass, so a soft object yields
  millimetres under a grasp and a hard one a fraction of a millimetre);
- **noisy** if the object carries loose inner bodies (``rattles > 0``) that rattle when shaken, else silent;
- **tall** if the resting height ``height_m`` >= ``tall_min_height_m``, else short;
- **thin** if the smallest extent ``min(length_m, width_m, height_m)`` <= ``thin_max_extent_m``, else thick;
- **round** if the object's outline is curved (``round_section``: balls and cylinders always, cups, plates and
  tools with a circular body or handle), else edgy (boxes always).

The split is stratified by noun: 45 train, 15 test, every noun with 2 or 3 test objects.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ...errors import InputError
from ...tabletop_data import adjective_key
from ...vocabulary import load_tabletop_vocabulary

__all__ = [
    "AdjectiveRule",
    "ObjectSpec",
    "adjectives_of",
    "build_catalogue",
]

OBJECTS_PER_NOUN = 10  # the paper's: 60 objects
TEST_SHARE = 0.25  # the paper's 15 of 60


@dataclass(frozen=True)
class AdjectiveRule:
    """Thresholds of the adjective rule (see the module docstring)."""

    hard_min_stiffness_n_per_m: float = 3000.0  # soft: 1000-2500 N/m; hard: 20000-40000 (>= ~4000 after the clamp)
    tall_min_height_m: float = 0.09
    thin_max_extent_m: float = 0.04


@dataclass(frozen=True)
class ObjectSpec:
    """One object: resting-pose geometry in its body frame (x = length, y = width, z = height, origin at the
    centre of its bounding box) and contact physics.

    Noun-specific geometry: ``wall_m`` is the cup wall / plate rim thickness; ``base_m`` the cup bottom or
    plate base thickness; ``handle_m`` the tool handle thickness, or how far a cup's handle sticks out on its
    +y side (a cup's body, of diameter ``length_m``, then sits ``handle_m / 2`` towards −y of the box centre);
    ``head_frac`` the tool head's share of its length.
    """

    id: int
    noun: str
    split: str
    length_m: float
    width_m: float
    height_m: float
    round_section: bool
    yaw_rad: float
    stiffness_n_per_m: float
    dampratio: float
    density_kg_m3: float
    friction: float
    rattles: int
    rattle_radius_m: float = 0.0
    rattle_mass_kg: float = 0.0
    wall_m: float = 0.0
    base_m: float = 0.0
    handle_m: float = 0.0
    head_frac: float = 0.0

    @property
    def min_extent_m(self) -> float:
        return min(self.length_m, self.width_m, self.height_m)

    @property
    def volume_m3(self) -> float:
        """Solid volume of the shape geoms (approximate for rings and rims)."""
        L, W, H = self.length_m, self.width_m, self.height_m
        if self.noun == "box":
            return L * W * H
        if self.noun == "ball":
            return math.pi / 6 * L**3
        if self.noun == "cylinder":
            return math.pi / 4 * W * W * H
        if self.noun in ("cup", "plate"):
            D = L  # a cup's width includes its handle
            area = math.pi / 4 * D * D if self.round_section else D * D
            perimeter = math.pi * D if self.round_section else 4 * D
            handle = 2 * self.handle_m * 0.008**2 + 0.5 * H * 0.008**2 if self.noun == "cup" else 0.0
            return area * self.base_m + perimeter * self.wall_m * (H - self.base_m) + handle
        head = self.head_frac * L
        return head * W * H + (L - head) * self.handle_m**2

    @property
    def body_offset_y_m(self) -> float:
        """y of the body's axis (a cup's round or square body) relative to the bounding-box centre."""
        return -self.handle_m / 2 if self.noun == "cup" else 0.0

    @property
    def mass_kg(self) -> float:
        return self.density_kg_m3 * self.volume_m3

    @property
    def footprint_radius_m(self) -> float:
        """Radius of the circle around the footprint (for placement)."""
        return 0.5 * math.hypot(self.length_m, self.width_m)

    def with_split(self, split: str) -> ObjectSpec:
        return replace(self, split=split)


def adjectives_of(spec: ObjectSpec, rule: AdjectiveRule | None = None) -> dict[str, str]:
    """The five adjective labels of an object by the documented rule: ``{"hard|soft": "hard", ...}``."""
    r = rule or AdjectiveRule()
    chosen = {
        ("hard", "soft"): "hard" if spec.stiffness_n_per_m >= r.hard_min_stiffness_n_per_m else "soft",
        ("noisy", "silent"): "noisy" if spec.rattles > 0 else "silent",
        ("tall", "short"): "tall" if spec.height_m >= r.tall_min_height_m else "short",
        ("thin", "thick"): "thin" if spec.min_extent_m <= r.thin_max_extent_m else "thick",
        ("round", "edgy"): "round" if spec.round_section else "edgy",
    }
    out = {}
    for pair in load_tabletop_vocabulary().adjective_pairs:
        out[adjective_key(pair)] = chosen[(pair[0], pair[1])]
    return out


# Ranges drawn on either side of the rule's thresholds (metres); a gap keeps labels unambiguous.
TALL_M = (0.10, 0.16)
SHORT_M = (0.035, 0.075)
THIN_M = (0.02, 0.032)
THICK_M = (0.05, 0.09)


def _u(rng: np.random.Generator, lo_hi: tuple[float, float]) -> float:
    return float(rng.uniform(lo_hi[0], lo_hi[1]))


def _feasible(noun: str) -> list[tuple[bool, bool, bool]]:
    """(tall, thin, round) combinations a noun allows."""
    combos = {
        "box": [(t, th, False) for t in (True, False) for th in (True, False)],
        "ball": [(False, True, True), (False, False, True), (True, False, True)],
        "cylinder": [(t, th, True) for t in (True, False) for th in (True, False)],
        "cup": [(t, False, r) for t in (True, False) for r in (True, False)],
        "plate": [(False, True, r) for r in (True, False)],
        "tool": [(False, th, r) for th in (True, False) for r in (True, False)],
    }
    return combos[noun]


def _geometry(noun: str, tall: bool, thin: bool, rng: np.random.Generator) -> dict[str, float]:
    h = _u(rng, TALL_M if tall else SHORT_M)
    if noun == "box":
        a = _u(rng, THIN_M if thin else THICK_M)
        b = _u(rng, (0.05, 0.10))
        length, width = (b, a) if rng.random() < 0.5 else (a, b)
        return {"length_m": length, "width_m": width, "height_m": h}
    if noun == "ball":
        d = _u(rng, (0.10, 0.12)) if tall else _u(rng, THIN_M if thin else (0.05, 0.075))
        return {"length_m": d, "width_m": d, "height_m": d}
    if noun == "cylinder":
        d = _u(rng, THIN_M if thin else THICK_M)
        return {"length_m": d, "width_m": d, "height_m": h}
    if noun == "cup":
        d = _u(rng, (0.065, 0.095))
        h = _u(rng, (0.10, 0.14) if tall else (0.06, 0.075))
        handle = _u(rng, (0.022, 0.028))
        return {
            "length_m": d,
            "width_m": d + handle,
            "height_m": h,
            "wall_m": _u(rng, (0.005, 0.007)),
            "base_m": 0.012,
            "handle_m": handle,
        }
    if noun == "plate":
        d = _u(rng, (0.12, 0.16))
        return {
            "length_m": d,
            "width_m": d,
            "height_m": _u(rng, (0.02, 0.028)),
            "wall_m": 0.008,
            "base_m": 0.009,
        }
    # tool: a handle and a head, lying on the table, long along x
    length = _u(rng, (0.12, 0.17))
    hh = _u(rng, THIN_M) if thin else _u(rng, (0.05, 0.06))
    width = _u(rng, (0.03, 0.06)) if thin else _u(rng, (0.05, 0.07))
    handle = min(_u(rng, (0.016, 0.022)), hh)
    return {"length_m": length, "width_m": width, "height_m": hh, "handle_m": handle, "head_frac": 0.35}


def _cage_min_half_m(noun: str, g: dict[str, float]) -> float:
    """Smallest half-extent of the rattle cage the MJCF builder will make (see mjcf_objects.cage_box)."""
    if noun == "box":
        return 0.3 * min(g["length_m"], g["width_m"], g["height_m"])
    if noun == "ball":
        return 0.45 * 0.5 * g["length_m"]
    if noun == "cylinder":
        return min(0.25 * g["width_m"], 0.3 * g["height_m"])
    if noun in ("cup", "plate"):
        return 0.3 * g["base_m"]
    return 0.3 * min(g["length_m"] * g["head_frac"], g["width_m"], g["height_m"])


def _balanced(values: list[bool], n: int, rng: np.random.Generator) -> list[bool]:
    reps = [values[k % len(values)] for k in range(n)]
    return [reps[i] for i in rng.permutation(n)]


def test_counts(objects_per_noun: int, n_nouns: int) -> list[int]:
    """Test objects per noun: ``TEST_SHARE`` of all objects (rounded), spread as evenly as the nouns allow
    (60 objects: 15 test, three nouns with 3 and three with 2); the first entries are the larger ones."""
    total = round(TEST_SHARE * objects_per_noun * n_nouns)
    base, extra = divmod(total, n_nouns)
    return [base + 1] * extra + [base] * (n_nouns - extra)


def build_catalogue(
    seed: int = 0, rule: AdjectiveRule | None = None, objects_per_noun: int = OBJECTS_PER_NOUN
) -> tuple[ObjectSpec, ...]:
    """``6 * objects_per_noun`` objects (default 10 per noun: the paper's 60) with a stratified split
    (:data:`TEST_SHARE` test: 45/15 for 60), ids shuffled by ``seed``. Within a noun, sizes, materials
    (stiffness, density, friction) and fills (rattles) are drawn per object; the adjective combinations are
    balanced over what the noun allows. ``objects_per_noun=10`` is the catalogue of the committed dataset."""
    if not isinstance(seed, int) or seed < 0:
        raise InputError(f"seed must be a non-negative integer, got {seed!r}")
    if not isinstance(objects_per_noun, int) or objects_per_noun < 2:
        raise InputError(
            f"objects_per_noun must be an integer >= 2 (one train and one test object per noun), "
            f"got {objects_per_noun!r}"
        )
    per_noun = objects_per_noun
    rule = rule or AdjectiveRule()
    rng = np.random.default_rng([seed, 0x7AB1E])
    nouns = load_tabletop_vocabulary().nouns
    counts = test_counts(per_noun, len(nouns))
    # which nouns get the larger test share (60 objects: 15 = 3 * 3 + 2 * 3)
    larger = set(rng.permutation(len(nouns))[: counts.count(counts[0]) if counts[0] != counts[-1] else 0].tolist())
    specs: list[ObjectSpec] = []
    for k, noun in enumerate(nouns):
        combos = _feasible(noun)
        shape_draws = [combos[i % len(combos)] for i in rng.permutation(per_noun)]
        hard = _balanced([True, False], per_noun, rng)
        noisy = _balanced([True, False], per_noun, rng)
        n_test = max(1, min(per_noun - 1, counts[0] if k in larger else counts[-1]))
        test_idx = set(rng.permutation(per_noun)[:n_test].tolist())
        for i in range(per_noun):
            tall, thin, round_section = shape_draws[i]
            g = _geometry(noun, tall, thin, rng)
            is_hard = hard[i]
            cage = _cage_min_half_m(noun, g)
            rattle_r = min(0.006, 0.6 * cage)
            yaw_span = 0.3 if noun == "tool" else math.pi / 4
            spec = ObjectSpec(
                id=-1,
                noun=noun,
                split="test" if i in test_idx else "train",
                round_section=round_section if noun not in ("ball", "cylinder", "box") else noun != "box",
                yaw_rad=float(rng.uniform(-yaw_span, yaw_span)),
                stiffness_n_per_m=_u(rng, (20000.0, 40000.0)) if is_hard else _u(rng, (1000.0, 2500.0)),
                dampratio=_u(rng, (0.8, 1.0)) if is_hard else 1.0,
                density_kg_m3=_u(rng, (500.0, 900.0)) if is_hard else _u(rng, (300.0, 600.0)),
                friction=_u(rng, (0.6, 0.9)) if is_hard else _u(rng, (0.9, 1.2)),
                rattles=int(rng.integers(2, 5)) if noisy[i] else 0,
                rattle_radius_m=rattle_r if noisy[i] else 0.0,
                rattle_mass_kg=float(max(0.0015, 7800.0 * 4.0 / 3.0 * math.pi * rattle_r**3)) if noisy[i] else 0.0,
                **g,
            )
            specs.append(spec)
    order = rng.permutation(len(specs))
    out = tuple(replace(specs[j], id=new_id) for new_id, j in enumerate(order))
    return tuple(sorted(out, key=lambda s: s.id))
