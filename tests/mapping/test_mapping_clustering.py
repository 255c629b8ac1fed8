import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mapping_models import FEATURES, concept_model, profile

from semantic_map.errors import InputError, UnknownLabelError
from semantic_map.mapping import IncrementalClusterer, MapParams

MODEL = concept_model()


def clusterer(**kw):
    return IncrementalClusterer(MODEL, MapParams(**kw))


def test_model_has_the_properties_the_tests_rely_on():
    assert profile(MODEL, "desk")[0] == "work" and profile(MODEL, "monitor")[0] == "work"
    best, post = profile(MODEL, "chair")
    assert best == "meet" and 0.05 <= post["work"] < 0.2
    best, post = profile(MODEL, "mug")
    assert best == "mugs" and post["meet"] < 0.05
    assert profile(MODEL, "plant")[0] is None


def test_step1_same_concept_wins_over_a_nearer_group():
    c = clusterer()
    g_meet = c.add(0, "chair", (0.5, 0.0, 0.0))
    g_work = c.add(1, "desk", (-1.2, 0.0, 0.0))  # 1.7 m from the chair: its own group
    assert g_meet != g_work
    assert c.add(2, "monitor", (0.0, 0.0, 0.0)) == g_work  # the meet group is nearer (0.5 vs 1.2)
    assert c.state(g_work).concept == "work"


def test_step1_precedes_a_nearer_acceptably_likely_group():
    c = clusterer()
    g_work = c.add(0, "desk", (0.5, 0.0, 0.0))
    g_meet = c.add(1, "chair", (-1.2, 0.0, 0.0))
    assert g_work != g_meet
    # the work group is nearer and acceptably likely for a chair (step 2), but step 1 comes first
    assert c.add(2, "chair", (0.0, 0.0, 0.0)) == g_meet


def test_step1_picks_the_nearest_group_of_the_best_concept():
    c = clusterer()
    far = c.add(0, "desk", (-1.0, 0.0, 0.0))
    near = c.add(1, "desk", (1.0, 0.0, 0.0))  # 2 m apart: two work groups
    assert far != near
    assert c.add(2, "monitor", (0.4, 0.0, 0.0)) == near


def test_step2_joins_an_acceptably_likely_group():
    c = clusterer(likely_threshold=0.05)
    g = c.add(0, "desk", (0.0, 0.0, 0.0))
    assert c.add(1, "chair", (0.8, 0.0, 0.0)) == g  # no meet group near; P(work | chair) >= 0.05
    assert c.state(g).concept == MODEL.best_class(MODEL.counts(["desk", "chair"]))


def test_step2_threshold_is_respected_and_step3_makes_a_new_group():
    c = clusterer(likely_threshold=0.2)  # above P(work | chair)
    g = c.add(0, "desk", (0.0, 0.0, 0.0))
    assert c.add(1, "chair", (0.8, 0.0, 0.0)) != g
    c = clusterer()
    g = c.add(0, "chair", (0.0, 0.0, 0.0))
    assert c.add(1, "mug", (0.3, 0.0, 0.0)) != g  # P(meet | mug) < 0.05


def test_step3_beyond_the_join_radius_and_vertical_weight():
    c = clusterer(join_radius_m=1.5)
    g = c.add(0, "desk", (0.0, 0.0, 0.0))
    assert c.add(1, "monitor", (1.6, 0.0, 0.0)) != g
    c = clusterer(join_radius_m=1.5, vertical_weight=2.0)
    g = c.add(0, "desk", (0.0, 0.0, 0.0))
    assert c.add(1, "monitor", (0.0, 0.0, 1.0)) != g  # weighted height difference 2 m
    c = clusterer(join_radius_m=1.5, vertical_weight=0.0)
    g = c.add(0, "desk", (0.0, 0.0, 0.0))
    assert c.add(1, "monitor", (0.0, 0.0, 10.0)) == g


def test_free_standing_objects_stay_alone_and_are_never_joined():
    c = clusterer()
    g = c.add(0, "plant", (0.0, 0.0, 0.0))
    assert c.state(g).concept is None
    assert c.add(1, "plant", (0.1, 0.0, 0.0)) != g
    assert c.add(2, "desk", (0.1, 0.1, 0.0)) != g
    assert c.state(g).members == [0]


def test_groups_never_span_places_and_centroids_follow_moves():
    c = clusterer()
    g0 = c.add(0, "desk", (0.0, 0.0, 0.0), place=0)
    g1 = c.add(1, "monitor", (0.2, 0.0, 0.0), place=1)
    assert g0 != g1
    c.move(0, (5.0, 0.0, 0.0))
    assert c.state(g0).centroid == (5.0, 0.0, 0.0)
    assert c.add(2, "monitor", (4.5, 0.0, 0.0), place=0) == g0
    assert c.add(3, "monitor", (0.1, 0.0, 0.0), place=0) != g0  # the old centroid no longer attracts
    assert c.assignments() == {0: g0, 1: g1, 2: g0, 3: c.group_of(3)}
    moved = c.relabel_place(1, 0)
    assert moved == [g1] and c.state(g1).place == 0


def test_bad_input():
    c = clusterer()
    c.add(0, "desk", (0.0, 0.0, 0.0))
    with pytest.raises(InputError, match="already clustered"):
        c.add(0, "desk", (0.0, 0.0, 0.0))
    with pytest.raises(UnknownLabelError, match=r"'dsk'.*desk"):
        c.add(1, "dsk", (0.0, 0.0, 0.0))


# ------------------------------------------------------------------------------ oracle: a full scan
def brute_force(stream, radius, vw, likely):
    groups = []  # dicts: members, positions, place, concept
    assign = {}
    for oid, label, (x, y, z), place in stream:
        best, post = profile(MODEL, label)
        chosen = None
        if best is not None:
            cands = []
            for gi, g in enumerate(groups):
                if g["place"] != place or g["concept"] is None:
                    continue
                n = len(g["pos"])
                cx, cy, cz = (sum(p[k] for p in g["pos"]) / n for k in range(3))
                dx, dy, dz = cx - x, cy - y, vw * cz - vw * z
                d2 = dx * dx + dy * dy + dz * dz
                if d2 <= radius * radius:
                    cands.append((d2, gi))
            cands.sort()
            chosen = next((gi for _, gi in cands if groups[gi]["concept"] == best), None)
            if chosen is None:
                chosen = next((gi for _, gi in cands if post[groups[gi]["concept"]] >= likely), None)
        if chosen is None:
            groups.append({"labels": [label], "pos": [(x, y, z)], "place": place, "concept": best})
            chosen = len(groups) - 1
        else:
            g = groups[chosen]
            g["labels"].append(label)
            g["pos"].append((x, y, z))
            g["concept"] = MODEL.best_class(MODEL.counts(g["labels"]))
        assign[oid] = chosen
    return assign, groups


grid = st.integers(-12, 12).map(lambda v: v * 0.25)
objects = st.lists(
    st.tuples(st.sampled_from(FEATURES), st.tuples(grid, grid, st.sampled_from([0.0, 0.4, 0.8])), st.integers(0, 1)),
    max_size=40,
)


@settings(max_examples=60, deadline=None)
@given(objects, st.sampled_from([1.0, 1.5]), st.sampled_from([0.0, 1.0]), st.sampled_from([0.05, 0.3]))
def test_clusterer_equals_brute_force_scan(objs, radius, vw, likely):
    stream = [(i, label, pos, place) for i, (label, pos, place) in enumerate(objs)]
    c = clusterer(join_radius_m=radius, vertical_weight=vw, likely_threshold=likely)
    for oid, label, pos, place in stream:
        c.add(oid, label, pos, place)
    expect, groups = brute_force(stream, radius, vw, likely)
    assert c.assignments() == expect  # group ids are creation order in both
    for gi, g in enumerate(groups):
        st_ = c.state(gi)
        assert st_.concept == g["concept"] and st_.place == g["place"]
        assert st_.concept == MODEL.best_class(MODEL.counts(g["labels"]))
