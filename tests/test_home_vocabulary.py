import json
from importlib import resources

from semantic_map.vocabulary import load_home_vocabulary, load_places_vocabulary, load_vocabulary, vocabulary_for_digest

COCO_INDOOR = (
    "bed", "couch", "toilet", "tv", "sink", "refrigerator", "oven", "microwave", "toaster", "chair", "dining table",
    "potted plant", "book", "clock", "vase", "laptop", "mouse", "keyboard", "remote", "cell phone", "bottle", "cup",
    "wine glass", "fork", "knife", "spoon", "bowl", "teddy bear", "hair drier", "toothbrush", "backpack", "handbag",
    "suitcase", "umbrella", "scissors", "bench",
)


def test_place_types_are_exactly_the_home_rooms():
    assert load_home_vocabulary().place_types == (
        "office", "kitchen", "bedroom", "living_room", "bathroom", "dining_room", "corridor")


def test_home_vocabulary_is_a_second_one_beside_the_papers():
    home, places = load_home_vocabulary(), load_places_vocabulary()
    assert places.place_types == ("office", "kitchen") and len(places.object_types) == 71
    assert home.digest != places.digest
    assert vocabulary_for_digest(home.digest) is home and vocabulary_for_digest(places.digest) is places
    assert load_vocabulary("home").name == "home"


def test_every_indoor_coco_class_has_a_home_type():
    from semantic_map.ros.label_map import load_label_map

    lm = load_label_map("coco80", vocabulary="home")
    missing = [c for c in COCO_INDOOR if lm.resolve(c) is None]
    assert missing == []


def test_a_concept_may_belong_to_several_place_types():
    home = load_home_vocabulary()
    assert home.concept_places["storage-space"][:2] == ("office", "kitchen")
    assert home.concept_place["storage-space"] == "office"
    assert home.concept_places["sleeping-space"] == ("bedroom",)


def test_furniture_a_large_vocabulary_detector_reports_are_types():
    types = set(load_home_vocabulary().object_types)
    for t in ("cabinet", "shelf", "bookcase", "wardrobe", "dresser", "nightstand", "lamp", "sofa", "armchair",
              "coffee_table", "desk", "bathtub", "shower", "towel", "mirror", "pillow", "curtain", "picture"):
        assert t in types, t


def test_shipped_file_parses():
    doc = json.loads(resources.files("semantic_map").joinpath("data", "home_vocabulary.json").read_text())
    assert len(doc["object_types"]) == len(set(doc["object_types"]))
