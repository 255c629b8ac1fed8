import itertools
from pathlib import Path

import pytest

from semantic_map.errors import DataFormatError, UnknownLabelError
from semantic_map.vocabulary import (
    PlacesVocabulary,
    load_places_vocabulary,
    load_tabletop_vocabulary,
    vocabulary_text,
)

SPEC = Path(__file__).resolve().parents[1].parent / "shared" / "spec"


@pytest.mark.parametrize("name", ["places_vocabulary.json", "tabletop_vocabulary.json"])
def test_shipped_copies_equal_the_spec(name):
    if not (SPEC / name).is_file():
        pytest.skip(f"{SPEC} is absent (a fresh clone without ../shared)")
    assert vocabulary_text(name) == (SPEC / name).read_text(encoding="utf-8")


def test_places_vocabulary_counts():
    v = load_places_vocabulary()
    assert len(v.object_types) == 71 and len(set(v.object_types)) == 71
    assert len(v.concepts) == 13
    assert v.place_types == ("office", "kitchen")
    assert {v.concept_place[c] for c in ("work-space", "storage-space", "meeting-space")} == {"office"}


def test_unknown_label_names_nearest():
    with pytest.raises(UnknownLabelError, match=r"unknown object type 'keybord'; nearest names: keyboard"):
        load_places_vocabulary().check_label("keybord")


def test_bad_vocabulary_documents():
    with pytest.raises(DataFormatError, match="field 'format'"):
        PlacesVocabulary.from_json('{"format": "x"}', "v.json")
    with pytest.raises(DataFormatError, match="not JSON"):
        PlacesVocabulary.from_json("[", "v.json")


def test_tabletop_layout():
    t = load_tabletop_vocabulary()
    assert t.entity_length == 91 and t.effect_length == 66 and t.spatial_length == 135
    blocks = sorted(t.entity_blocks.values())
    assert blocks[0][0] == 0 and blocks[-1][1] == 91
    assert all(a[1] == b[0] for a, b in itertools.pairwise(blocks))
    assert len(t.nouns) == 6 and len(t.adjective_pairs) == 5 and len(t.verbs) == 13
