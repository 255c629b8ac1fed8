"""The MuJoCo tabletop world of the concept web (seed 000).

60 objects of six nouns whose physics grounds the adjectives (:mod:`.objects`, :mod:`.mjcf`), a world with a
Kinect-like depth camera (:mod:`.world`, :mod:`.camera`), a robot with a pusher, a two-finger gripper and a
kinematic hand (:mod:`.robot`), the 13 behaviours (:mod:`.behaviours`), shake sounds (:mod:`.sound`),
per-object trials (:mod:`.trials`), formations (:mod:`.formations`), test scenes with their true relations
(:mod:`.scenes`, :mod:`.relations`), queries (:mod:`.queries`) and the dataset generator (:mod:`.dataset`).

Importing this package imports mujoco (with ``MUJOCO_GL=egl`` unless set); the records it produces live in
the pure :mod:`semantic_map.tabletop_data`.
"""

from .dataset import DatasetSpec, generate_dataset
from .generate import canonical_scenes, default_test_objects, generate_scenes
from .objects import AdjectiveRule, ObjectSpec, adjectives_of, build_catalogue

__all__ = [
    "AdjectiveRule",
    "DatasetSpec",
    "ObjectSpec",
    "adjectives_of",
    "build_catalogue",
    "canonical_scenes",
    "default_test_objects",
    "generate_dataset",
    "generate_scenes",
]
