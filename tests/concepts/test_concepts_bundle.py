import json

import pytest

from semantic_map.concepts import ModelSet, TrainParams, load_model_set, train_model_set
from semantic_map.errors import DataFormatError, InputError, ModelError
from semantic_map.records import LabelledObject, LabelledPlace


def tiny_places():
    def obj(i, label, g, c):
        return LabelledObject(i, label, (float(i), 0.0, 0.0), g, c)

    office = LabelledPlace(
        "office_a", "office", "train",
        (obj(0, "desk", 1, "work-space"), obj(1, "monitor", 1, "work-space"), obj(2, "keyboard", 1, "work-space"),
         obj(3, "cupboard", 2, "storage-space"), obj(4, "bookcase", 2, "storage-space"), obj(5, "clock", None, None)),
    )
    kitchen = LabelledPlace(
        "kitchen_a", "kitchen", "train",
        (obj(0, "stove", 1, "cooking-space"), obj(1, "sink", 1, "cooking-space"), obj(2, "mug", 2, "mug-group"),
         obj(3, "mug", 2, "mug-group"), obj(4, "fridge", None, None)),
    )
    test = LabelledPlace("office_t", "office", "test", (obj(0, "desk", 1, "work-space"),))
    return [office, kitchen, test]


def test_train_save_load_round_trip(tmp_path):
    ms = train_model_set(tiny_places(), TrainParams(kappa=0.1))
    path = tmp_path / "m.json"
    ms.save(path)
    again = load_model_set(path)
    assert again.to_json() == ms.to_json()
    b = again.bundle("constrained")
    x = b.concepts.counts(["desk", "monitor"])
    assert b.concepts.posterior(x).tolist() == ms.bundle("constrained").concepts.posterior(x).tolist()
    assert set(again.variants) == {"constrained", "distinctiveness"}
    # test-only places do not train
    assert ms.provenance["data"]["places"] == ["kitchen_a", "office_a"]
    assert ms.provenance["parameters"]["kappa"] == 0.1


def test_variants_differ_in_the_constraint():
    ms = train_model_set(tiny_places())
    assert ms.bundle("constrained").concepts.constrained is True
    assert ms.bundle("distinctiveness").concepts.constrained is False


def _doc(tmp_path):
    ms = train_model_set(tiny_places())
    return json.loads(ms.to_json())


def test_bad_model_files_name_the_field(tmp_path):
    doc = _doc(tmp_path)
    bad = dict(doc, format="semantic_map.models/0")
    with pytest.raises(DataFormatError, match=r"m.json: field 'format': expected 'semantic_map.models/1'"):
        ModelSet.from_json(json.dumps(bad), "m.json")
    missing = {k: v for k, v in doc.items() if k != "variants"}
    with pytest.raises(DataFormatError, match="field 'variants': missing"):
        ModelSet.from_json(json.dumps(missing), "m.json")
    other = dict(doc, vocabulary_digest="0000")
    with pytest.raises(DataFormatError, match="another vocabulary"):
        ModelSet.from_json(json.dumps(other), "m.json")
    broken = json.loads(json.dumps(doc))
    del broken["variants"]["constrained"]["places"]["count_pos"]
    with pytest.raises(DataFormatError, match=r"variants.constrained.places.count_pos"):
        ModelSet.from_json(json.dumps(broken), "m.json")
    with pytest.raises(DataFormatError, match="not valid JSON"):
        ModelSet.from_json("{", "m.json")


def test_missing_file_and_variant(tmp_path):
    with pytest.raises(ModelError, match="does not exist; train one"):
        load_model_set(tmp_path / "none.json")
    with pytest.raises(ModelError, match="variant 'x'"):
        train_model_set(tiny_places()).bundle("x")
    with pytest.raises(InputError, match="no places of split"):
        train_model_set(tiny_places(), TrainParams(splits=("nope",)))
