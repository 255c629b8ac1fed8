"""generate_dataset: the 11 offices / 8 kitchens place dataset (a reconstruction), 991 objects + cupboards.

1. Plans: each room's kind, size and groups are drawn from ``np.random.default_rng(seed)``; the test rooms
   (two offices, two kitchens) are drawn next; then every concept is added to train rooms that lack it
   until it occurs in at least ``min_train_places`` of them (the largest rooms first), so every concept
   model has positive exemplars.
2. Rooms: each is furnished from its own seed (drawn from the same generator) with all candidates placed.
3. Selection: every mandatory object, then optional ones in increasing inclusion key over all rooms,
   exactly ``total_objects`` in all besides the kitchens' cupboards (the paper's 991 objects, and the base
   and wall cabinets real kitchens hold on top). Keys below 1 are the independent draws of the model, so the threshold
   only adds (or drops) the most marginal objects.
4. Coverage: an object type no room could place (a crowded counter) has a room rebuilt with a later
   attempt that places it; a type that ended up unselected is swapped in for the most marginal selected
   object of a type that occurs several times. So all 71 types occur.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable

import numpy as np

from ..errors import InputError
from ..vocabulary import load_places_vocabulary
from .draft import RoomDraft
from .params import LayoutParams
from .plan import GROUP_CONCEPTS, group_capacity, plan_room
from .records import RoomKind, RoomLayout, RoomPlan
from .room import build_draft, select_count

__all__ = ["DEFAULT_SEED", "DatasetPlan", "generate_dataset", "plan_dataset"]

DEFAULT_SEED = 2007
"""The seed of the committed ``datasets/places`` files."""

DatasetPlan = list[tuple[str, str, RoomPlan, int]]  # (place_id, split, plan, room seed)


def _spare(plan: RoomPlan, params: LayoutParams) -> int:
    """Free group capacity of a kitchen plan (0 for offices)."""
    if plan.place_type != "kitchen":
        return 0
    used = sum(1 for c in plan.concepts if c in GROUP_CONCEPTS)
    return group_capacity(plan.width_m, plan.length_m, params) - used


def plan_dataset(seed: int, params: LayoutParams = LayoutParams(), *, n_offices: int = 11, n_kitchens: int = 8,
                 n_test_offices: int = 2, n_test_kitchens: int = 2, min_train_places: int = 2) -> DatasetPlan:
    """The plans, splits and room seeds of a dataset (step 1 of the module doc)."""
    if n_test_offices > n_offices or n_test_kitchens > n_kitchens or min(n_offices, n_kitchens) < 0:
        raise InputError(f"{n_test_offices}/{n_test_kitchens} test rooms out of {n_offices} offices and "
                         f"{n_kitchens} kitchens: the test rooms must be among the rooms")
    rng = np.random.default_rng(seed)
    vocab = load_places_vocabulary()
    out: DatasetPlan = []
    for place_type, n, n_test in (("office", n_offices, n_test_offices), ("kitchen", n_kitchens, n_test_kitchens)):
        plans = [plan_room(place_type, rng, params) for _ in range(n)]
        seeds = [int(s) for s in rng.integers(0, 2**31 - 1, size=n)]
        test = {int(i) for i in rng.choice(n, size=n_test, replace=False)} if n_test else set()
        train = [i for i in range(n) if i not in test]
        for concept in (c for c in vocab.concepts if vocab.concept_place[c] == place_type):
            have = [i for i in train if concept in plans[i].concepts]
            lacking = sorted((i for i in train if concept not in plans[i].concepts),
                             key=lambda i: (-_spare(plans[i], params), plans[i].kind is not RoomKind.OPEN_PLAN,
                                            -plans[i].width_m * plans[i].length_m, i))
            for i in lacking[: max(0, min_train_places - len(have))]:
                plans[i] = plans[i].with_concept(concept)
        for i in range(n):
            split = "test" if i in test else "train"
            out.append((f"{place_type}_{i + 1:02d}", split, plans[i], seeds[i]))
    return out


def _place_missing_types(drafts: list[RoomDraft], plan: DatasetPlan, params: LayoutParams) -> None:
    """Rebuild rooms until every object type has at least one candidate somewhere."""
    vocab = load_places_vocabulary()
    homes: dict[str, set[str]] = {t: set() for t in vocab.object_types}
    for c in vocab.concepts:
        for t in (*vocab.core[c], *vocab.optional[c]):
            homes[t].add(vocab.concept_place[c])
    for t in vocab.free_standing:
        homes[t].update(vocab.place_types)
    for label in vocab.object_types:
        if any(c.label == label for d in drafts for c in d.candidates):
            continue
        for r, (_, _, room_plan, room_seed) in enumerate(plan):
            if room_plan.place_type not in homes[label]:
                continue
            own = {c.label for c in drafts[r].candidates}
            elsewhere = {c.label for r2, d in enumerate(drafts) if r2 != r for c in d.candidates}
            try:
                drafts[r] = build_draft(room_plan.place_type, room_seed, params, room_plan,
                                        require=frozenset({label} | (own - elsewhere)),
                                        first_attempt=drafts[r].attempt + 1)
                break
            except InputError:
                continue
        else:
            raise InputError(f"object type {label!r} fits in no room of the dataset; the dataset cannot use all "
                             f"{len(vocab.object_types)} types with these parameters")


def _repair_coverage(drafts: list[RoomDraft], selected: list[list[bool]]) -> None:
    """Swap in every object type absent from the selection (step 4 of the module doc)."""
    vocab = load_places_vocabulary()
    counts = Counter(c.label for d, sel in zip(drafts, selected, strict=True)
                     for c, s in zip(d.candidates, sel, strict=True) if s)
    forced: set[tuple[int, int]] = set()
    for label in vocab.object_types:
        if counts[label] > 0:
            continue
        options = [(c.key, r, i) for r, d in enumerate(drafts) for i, c in enumerate(d.candidates)
                   if c.label == label and not selected[r][i]]
        _, r, i = min(options)  # _place_missing_types made sure there is one
        selected[r][i] = True
        forced.add((r, i))
        counts[label] += 1
        drop = [(c.key, r2, i2) for r2, d in enumerate(drafts) for i2, c in enumerate(d.candidates)
                if selected[r2][i2] and not c.mandatory and (r2, i2) not in forced and counts[c.label] >= 2]
        _, r2, i2 = max(drop)
        selected[r2][i2] = False
        counts[drafts[r2].candidates[i2].label] -= 1


def kitchen_cupboards(drafts: list[RoomDraft]) -> int:
    """The kitchens' base and wall cabinets (all mandatory): on top of ``total_objects``."""
    return sum(1 for d in drafts if d.plan.place_type == "kitchen" for c in d.candidates
               if c.label == "cupboard" and c.mandatory)


def generate_dataset(seed: int = DEFAULT_SEED, *, params: LayoutParams = LayoutParams(), n_offices: int = 11,
                     n_kitchens: int = 8, n_test_offices: int = 2, n_test_kitchens: int = 2,
                     total_objects: int | None = 991, min_train_places: int = 2,
                     on_room: Callable[[str], None] | None = None) -> list[RoomLayout]:
    """All rooms of the dataset, offices then kitchens, with exactly ``total_objects`` objects in all besides
    the kitchens' cupboards (their base and wall cabinets, always kept, whose number is the layout's own).

    ``total_objects=None`` keeps each room's own draw. ``on_room(place_id)`` is called as each room is built
    (for a progress bar).
    """
    plan = plan_dataset(seed, params, n_offices=n_offices, n_kitchens=n_kitchens, n_test_offices=n_test_offices,
                        n_test_kitchens=n_test_kitchens, min_train_places=min_train_places)
    drafts = []
    for place_id, _, room_plan, room_seed in plan:
        drafts.append(build_draft(room_plan.place_type, room_seed, params, room_plan))
        if on_room is not None:
            on_room(place_id)
    _place_missing_types(drafts, plan, params)
    if total_objects is None:
        selected = [d.natural_selection() for d in drafts]
    else:
        selected = select_count([d.candidates for d in drafts], total_objects + kitchen_cupboards(drafts))
    _repair_coverage(drafts, selected)
    return [d.finalize(sel, place_id, split, (0.0, 0.0), room_seed)
            for d, sel, (place_id, split, _, room_seed) in zip(drafts, selected, plan, strict=True)]

