"""generate_room: one seeded room, furnished, selected and put in recorded order."""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Sequence

import numpy as np

from ..errors import InputError
from ..vocabulary import load_places_vocabulary
from .draft import Candidate, RoomDraft
from .furnish import PlacementError
from .kitchen import furnish_kitchen
from .office import furnish_office
from .params import LayoutParams
from .plan import plan_room
from .records import RoomLayout, RoomPlan

__all__ = ["MAX_ATTEMPTS", "build_draft", "generate_room", "select_count"]

MAX_ATTEMPTS = 20
DEGRADE_EVERY = 4
log = logging.getLogger("semantic_map.layout")


def _check_seed(seed: object) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or int(seed) < 0:
        raise InputError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def build_draft(place_type: str, seed: int, params: LayoutParams = LayoutParams(),
                plan: RoomPlan | None = None, require: frozenset[str] = frozenset(), first_attempt: int = 0
                ) -> RoomDraft:
    """Plan (unless given) and furnish a room; all candidates placed, nothing selected yet.

    Attempt i draws from ``np.random.default_rng([seed, i])``; an attempt whose required groups do not fit
    is dropped and the next one tried. After every ``DEGRADE_EVERY`` failed attempts one extra group (the
    last repeated concept of the plan) is dropped; the first group of a concept is never dropped.
    An attempt must also place at least one candidate of every label in ``require``.
    """
    seed = _check_seed(seed)
    load_places_vocabulary().check_place_type(place_type)
    if plan is not None and plan.place_type != place_type:
        raise InputError(f"the plan is for a {plan.place_type}, not a {place_type}")
    last: PlacementError | None = None
    fixed = plan
    for attempt in range(first_attempt, first_attempt + MAX_ATTEMPTS):
        rng = np.random.default_rng([seed, attempt])
        if fixed is not None and attempt > first_attempt and (attempt - first_attempt) % DEGRADE_EVERY == 0:
            fixed = _drop_extra_group(fixed)
        p = fixed if fixed is not None else plan_room(place_type, rng, params)
        draft = RoomDraft(p, params, rng)
        try:
            (furnish_office if place_type == "office" else furnish_kitchen)(draft)
        except PlacementError as exc:
            log.debug("seed %d attempt %d: %s", seed, attempt, exc)
            last = exc
            continue
        missing = require - {c.label for c in draft.candidates}
        if missing:
            last = PlacementError(f"no room for {', '.join(sorted(missing))}")
            continue
        draft.attempt = attempt
        return draft
    raise InputError(f"cannot lay out the {place_type} (seed {seed}) in {MAX_ATTEMPTS} attempts: {last}; "
                     "use a larger room or fewer groups in the plan / LayoutParams")


def _drop_extra_group(plan: RoomPlan) -> RoomPlan:
    counts = Counter(plan.concepts)
    for i in range(len(plan.concepts) - 1, -1, -1):
        if counts[plan.concepts[i]] > 1:
            concepts = plan.concepts[:i] + plan.concepts[i + 1:]
            log.debug("dropping one %s from the plan", plan.concepts[i])
            return RoomPlan(plan.kind, plan.width_m, plan.length_m, concepts, plan.n_doors)
    return plan


def select_count(candidate_lists: Sequence[Sequence[Candidate]], total: int) -> list[list[bool]]:
    """Select exactly ``total`` candidates over several rooms: every mandatory one, then the lowest keys.

    Ties break by room, then candidate index. Raises InputError when ``total`` is out of reach.
    """
    selected = [[c.mandatory for c in cands] for cands in candidate_lists]
    n_mandatory = sum(sum(s) for s in selected)
    optional = sorted((c.key, r, i) for r, cands in enumerate(candidate_lists) for i, c in enumerate(cands)
                      if not c.mandatory)
    need = total - n_mandatory
    if need < 0 or need > len(optional):
        raise InputError(f"cannot select exactly {total} objects: the rooms hold {n_mandatory} required and "
                         f"{len(optional)} optional objects; change the target or the layout parameters")
    for _, r, i in optional[:need]:
        selected[r][i] = True
    return selected


def generate_room(place_type: str, seed: int, *, place_id: str | None = None, split: str = "train",
                  origin_xy: tuple[float, float] = (0.0, 0.0), params: LayoutParams = LayoutParams(),
                  plan: RoomPlan | None = None, n_objects: int | None = None) -> RoomLayout:
    """A furnished ``office`` or ``kitchen`` drawn from ``seed``.

    ``origin_xy`` shifts the room (its south-west corner) in the output frame; ``plan`` fixes what the room
    contains (else drawn); ``n_objects`` asks for exactly that many objects (else each optional object
    appears with its own probability).
    """
    if split not in ("train", "test"):
        raise InputError(f"split must be 'train' or 'test', got {split!r}")
    draft = build_draft(place_type, seed, params, plan)
    selected = draft.natural_selection() if n_objects is None else select_count([draft.candidates], n_objects)[0]
    return draft.finalize(selected, place_id or f"{place_type}_{seed}", split, origin_xy, int(seed))
