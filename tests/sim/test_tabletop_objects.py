"""The object catalogue and the adjective rule (no simulator)."""

from __future__ import annotations

from collections import Counter
from dataclasses import replace

import pytest

from semantic_map.errors import InputError
from semantic_map.sim.tabletop.mjcf import Placement, effective_stiffness_n_per_m, world_xml
from semantic_map.sim.tabletop.mjcf_objects import solref_for
from semantic_map.sim.tabletop.objects import AdjectiveRule, adjectives_of, build_catalogue
from semantic_map.vocabulary import load_tabletop_vocabulary

CAT = build_catalogue(0)
RULE = AdjectiveRule()


def test_sixty_objects_ten_per_noun_stratified_split() -> None:
    assert len(CAT) == 60 and [s.id for s in CAT] == list(range(60))
    nouns = Counter(s.noun for s in CAT)
    assert nouns == {n: 10 for n in load_tabletop_vocabulary().nouns}
    assert Counter(s.split for s in CAT) == {"train": 45, "test": 15}
    test_per_noun = Counter(s.noun for s in CAT if s.split == "test")
    assert set(test_per_noun) == set(nouns) and all(2 <= v <= 3 for v in test_per_noun.values())


def test_catalogue_is_seeded() -> None:
    assert build_catalogue(0) == CAT
    other = build_catalogue(1)
    assert other != CAT and Counter(s.noun for s in other) == Counter(s.noun for s in CAT)
    with pytest.raises(InputError, match="non-negative integer"):
        build_catalogue(-1)


def test_objects_per_noun_makes_more_instances_varied_within_each_noun() -> None:
    big = build_catalogue(0, objects_per_noun=50)
    assert len(big) == 300 and [s.id for s in big] == list(range(300))
    assert Counter(s.noun for s in big) == {n: 50 for n in load_tabletop_vocabulary().nouns}
    assert Counter(s.split for s in big) == {"train": 225, "test": 75}  # a quarter, as the paper's 15 of 60
    assert all(12 <= v <= 13 for v in Counter(s.noun for s in big if s.split == "test").values())
    assert build_catalogue(0, objects_per_noun=10) == CAT  # the committed dataset's catalogue
    for noun in load_tabletop_vocabulary().nouns:
        mine = [s for s in big if s.noun == noun]
        # sizes, materials and fills vary within a noun, and every rule threshold keeps its gap
        assert len({round(s.length_m, 4) for s in mine}) > 40 and len({round(s.density_kg_m3) for s in mine}) > 40
        assert {adjectives_of(s)["hard|soft"] for s in mine} == {"hard", "soft"}
        assert {adjectives_of(s)["noisy|silent"] for s in mine} == {"noisy", "silent"}
        assert all(abs(s.height_m - RULE.tall_min_height_m) >= 0.009 for s in mine)
    tiny = build_catalogue(0, objects_per_noun=2)
    assert Counter(s.split for s in tiny) == {"train": 6, "test": 6}
    with pytest.raises(InputError, match="objects_per_noun must be an integer >= 2"):
        build_catalogue(0, objects_per_noun=1)


def test_rule_reads_the_properties_with_a_gap() -> None:
    for s in CAT:
        adj = adjectives_of(s, RULE)
        assert (adj["hard|soft"] == "hard") == (s.stiffness_n_per_m >= RULE.hard_min_stiffness_n_per_m)
        assert (adj["noisy|silent"] == "noisy") == (s.rattles > 0)
        assert (adj["tall|short"] == "tall") == (s.height_m >= RULE.tall_min_height_m)
        assert (adj["thin|thick"] == "thin") == (s.min_extent_m <= RULE.thin_max_extent_m)
        # drawn well clear of the thresholds, so a small measurement error cannot flip a label
        assert abs(s.height_m - RULE.tall_min_height_m) >= 0.009
        assert abs(s.min_extent_m - RULE.thin_max_extent_m) >= 0.007
        assert s.mass_kg > 0 and s.volume_m3 > 0
    # the rule follows the property, not the noun: a box made soft becomes soft
    box = next(s for s in CAT if s.noun == "box" and adjectives_of(s)["hard|soft"] == "hard")
    assert adjectives_of(replace(box, stiffness_n_per_m=1000.0))["hard|soft"] == "soft"
    assert adjectives_of(replace(box, height_m=0.2))["tall|short"] == "tall"


def test_every_adjective_has_both_values_among_training_objects() -> None:
    train = [s for s in CAT if s.split == "train"]
    for a, b in load_tabletop_vocabulary().adjective_pairs:
        values = Counter(adjectives_of(s)[f"{a}|{b}"] for s in train)
        assert values[a] >= 5 and values[b] >= 5, (a, b, values)
    assert {adjectives_of(s)["round|edgy"] for s in CAT if s.noun == "ball"} == {"round"}
    assert {adjectives_of(s)["round|edgy"] for s in CAT if s.noun == "box"} == {"edgy"}
    assert {adjectives_of(s)["tall|short"] for s in CAT if s.noun == "plate"} == {"short"}


def test_soft_objects_get_a_compliant_contact() -> None:
    k = {s.id: effective_stiffness_n_per_m(s, 0.002) for s in CAT}
    soft = [k[s.id] for s in CAT if adjectives_of(s)["hard|soft"] == "soft"]
    hard = [k[s.id] for s in CAT if adjectives_of(s)["hard|soft"] == "hard"]
    assert max(soft) < RULE.hard_min_stiffness_n_per_m < min(hard)
    for s in CAT:
        tau, _ = solref_for(s, 0.002)
        assert tau >= 0.004  # never below MuJoCo's two-timestep limit
        if tau > 0.004:  # not clamped: the MJCF realises the catalogue's stiffness
            assert k[s.id] == pytest.approx(s.stiffness_n_per_m, rel=1e-9)


def test_mjcf_names_every_object() -> None:
    xml = world_xml([Placement(s, (0.6, 0.0, 0.9)) for s in CAT[:6]], tools=True)
    for s in CAT[:6]:
        assert f'name="obj{s.id}"' in xml
        assert sum(f'name="obj{s.id}_rattle{k}"' in xml for k in range(8)) == s.rattles
    assert 'name="palm_weld"' in xml
