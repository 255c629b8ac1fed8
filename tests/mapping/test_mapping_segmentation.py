import itertools

import numpy as np
import pytest
from mapping_models import bundle

from semantic_map.errors import InputError
from semantic_map.mapping import MapParams, PolygonSegmentation, SemanticMap, point_in_polygon
from semantic_map.records import Detection

# Room A: x in [0, 4], y in [0, 5]; room B: x in [6, 10], y in [0, 5]; corridor y in [5, 7] above both.
# Door d1 (A <-> corridor) at (2, 5), door d2 (B <-> corridor) at (8, 5).
D1, D2 = (2.0, 5.0, 1.0), (8.0, 5.0, 1.0)


def walk(smap, waypoints, t0=0.0, step_m=0.1):
    t = t0
    for (x0, y0), (x1, y1) in itertools.pairwise(waypoints):
        n = max(1, round(float(np.hypot(x1 - x0, y1 - y0)) / step_m))
        for k in range(1, n + 1):
            t += 0.1
            smap.add_pose(t, (x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n, 0.0))
    return t


def see_door(smap, pos, rng, n=5):
    for _ in range(n):
        assert smap.add(Detection("door", tuple(np.asarray(pos) + rng.normal(0, 0.03, 3)))) is None


def test_walk_a_corridor_b_and_back_gives_three_places_and_revisits_map_back():
    rng = np.random.default_rng(0)
    smap = SemanticMap(bundle())
    smap.add_pose(0.0, (2.0, 2.0, 0.0))
    desk = smap.add(Detection("desk", (1.0, 1.0, 0.7)))
    see_door(smap, D1, rng)
    t = walk(smap, [(2.0, 2.0), (2.0, 6.0)])  # through d1
    assert smap.current_place == 1
    plant = smap.add(Detection("plant", (3.0, 6.5, 0.0)))
    see_door(smap, D2, rng)
    t = walk(smap, [(2.0, 6.0), (8.0, 6.0), (8.0, 2.0)], t)  # along the corridor, through d2
    assert smap.current_place == 2
    monitor_b = smap.add(Detection("monitor", (9.0, 1.0, 0.8)))
    t = walk(smap, [(8.0, 2.0), (8.0, 6.0)], t)  # back into the corridor
    assert smap.current_place == 1
    walk(smap, [(8.0, 6.0), (2.0, 6.0), (2.0, 2.0)], t)  # back into A
    assert smap.current_place == 0
    monitor_a = smap.add(Detection("monitor", (1.2, 1.1, 0.8)))  # first seen on the revisit
    assert len(smap.doors) == 2 and all(d.sightings == 5 for d in smap.doors)
    assert [p.id for p in smap.places] == [0, 1, 2]
    by_id = {o.id: o for o in smap.objects}
    place_of_group = {g.id: g.place for g in smap.groups}
    assert place_of_group[by_id[desk].group] == 0
    assert place_of_group[by_id[plant].group] == 1
    assert place_of_group[by_id[monitor_b].group] == 2
    assert by_id[monitor_a].group == by_id[desk].group  # the revisit joins A's work group
    assert [(c.from_place, c.to_place) for c in smap.crossings] == [(0, 1), (1, 2), (2, 1), (1, 0)]


def test_turning_back_in_a_doorway_is_no_crossing():
    smap = SemanticMap(bundle())
    smap.add(Detection("door", D1))
    walk(smap, [(2.0, 2.0), (2.0, 4.9), (2.0, 2.0)])
    assert smap.current_place == 0 and smap.crossings == ()
    walk(smap, [(2.0, 2.0), (2.0, 6.0)])
    assert smap.current_place == 1


def test_passing_a_door_at_a_distance_is_no_crossing():
    smap = SemanticMap(bundle(), params=MapParams(door_half_width_m=0.45))
    smap.add(Detection("door", D1))
    walk(smap, [(0.0, 6.0), (4.0, 6.0)])  # 1 m from the door
    assert smap.crossings == ()


def test_a_room_entered_through_a_second_door_merges_when_its_identity_shows():
    # A has two doors to the corridor: d1 at (1, 5) and d3 at (3, 5).
    smap = SemanticMap(bundle())
    smap.add(Detection("door", (1.0, 5.0, 1.0)))
    smap.add(Detection("door", (3.0, 5.0, 1.0)))
    smap.add_pose(0.0, (1.0, 2.0, 0.0))
    t = walk(smap, [(1.0, 2.0), (1.0, 6.0), (3.0, 6.0), (3.0, 3.0)])  # out by d1, back in by d3
    assert smap.current_place == 2  # not yet known to be A
    desk = smap.add(Detection("desk", (3.0, 2.0, 0.7)))
    assert {g.place for g in smap.groups} == {2}
    walk(smap, [(3.0, 3.0), (1.0, 3.0), (1.0, 6.0)], t)  # out by d1 from the inside: place 2 is A
    assert smap.current_place == 1
    assert [p.id for p in smap.places] == [0, 1]
    (g,) = [g for g in smap.groups if desk in g.objects]
    assert g.place == 0


def test_polygons_place_objects_and_groups_never_span_them():
    a = [(0.0, 0.0), (4.0, 0.0), (4.0, 5.0), (0.0, 5.0)]
    b = [(4.0, 0.0), (8.0, 0.0), (8.0, 5.0), (4.0, 5.0)]
    smap = SemanticMap(bundle(), room_polygons=[a, b])
    d = smap.add(Detection("desk", (3.9, 1.0, 0.7)))
    m = smap.add(Detection("monitor", (4.1, 1.0, 0.8)))  # 0.2 m away, but in the other room
    out = smap.add(Detection("monitor", (9.0, 1.0, 0.8)))  # outside both: nearest is b
    groups = {o.id: o.group for o in smap.objects}
    place = {g.id: g.place for g in smap.groups}
    assert groups[d] != groups[m]
    assert (place[groups[d]], place[groups[m]], place[groups[out]]) == (0, 1, 1)
    assert [p.id for p in smap.places] == [0, 1]


def test_point_in_polygon_and_nearest_outline():
    square = [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]
    ell = [(0.0, 0.0), (3.0, 0.0), (3.0, 1.0), (1.0, 1.0), (1.0, 3.0), (0.0, 3.0)]
    assert point_in_polygon(1.0, 1.0, square) and point_in_polygon(2.0, 1.0, square)  # outline counts
    assert not point_in_polygon(2.5, 1.0, square)
    assert point_in_polygon(0.5, 2.5, ell) and not point_in_polygon(2.0, 2.0, ell)
    seg = PolygonSegmentation([ell, [(10.0, 10.0), (12.0, 10.0), (12.0, 12.0)]])
    assert seg.place_of(2.0, 2.0) == 0  # in the notch of the L: nearest outline is the L's
    assert seg.place_of(9.0, 9.5) == 1
    assert seg.place_of(100.0, 100.0) == 1
    with pytest.raises(InputError, match="at least 3"):
        PolygonSegmentation([[(0.0, 0.0), (1.0, 0.0)]])
