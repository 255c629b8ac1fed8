import re

import pytest

from semantic_map import Detection, SemanticMap
from semantic_map.concepts import load_model_set, resolve_model_path, shipped_models_path
from semantic_map.errors import ModelError, UnknownLabelError


def test_shipped_names_resolve_to_the_shipped_files():
    assert resolve_model_path(None) == shipped_models_path("office_kitchen")
    assert resolve_model_path("office_kitchen") == shipped_models_path()
    assert resolve_model_path("home").name == "home.json"


def test_a_path_resolves_to_itself(tmp_path):
    f = tmp_path / "m.json"
    f.write_text(shipped_models_path("home").read_text())
    assert resolve_model_path(str(f)) == f
    assert load_model_set(f).vocabulary.name == "home"


def test_an_unknown_name_is_an_error_naming_the_shipped_ones():
    msg = "'nosuch' does not exist; train one with"
    with pytest.raises(ModelError, match=re.escape(msg)) as err:
        resolve_model_path("nosuch")
    assert str(err.value).endswith("or give a shipped model's name (office_kitchen, home)")


def test_semantic_map_with_the_home_model_and_a_detectors_label_map():
    smap = SemanticMap(models="home", label_map="coco80", unknown="count")
    assert smap.models.variant == "distinctiveness"  # the home file's default variant
    smap.add(Detection(label="couch", position=(1.0, 1.0, 0.4)))
    smap.add(Detection(label="Dining Table", position=(4.0, 1.0, 0.4)))
    smap.add(Detection(label="person", position=(2.0, 2.0, 1.0)))
    assert sorted(o.label for o in smap.objects) == ["dining_table", "sofa"]
    assert smap.unknown_labels["person"] == 1


def test_the_office_kitchen_model_stays_the_default():
    smap = SemanticMap()
    assert smap.models.variant == "constrained"
    with pytest.raises(UnknownLabelError):
        smap.add(Detection(label="sofa", position=(0.0, 0.0, 0.0)))


def test_a_home_map_reloads_with_the_home_model():
    smap = SemanticMap(models="home")
    smap.add(Detection(label="bed", position=(1.0, 1.0, 0.3)))
    again = SemanticMap.from_json(smap.to_json())
    assert again.models.vocabulary_digest == smap.models.vocabulary_digest
    assert again.places[0].type == smap.places[0].type == "bedroom"
