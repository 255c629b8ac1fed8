"""Shared helpers of the apartment tests: concept models and a cached small run."""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any


@cache
def models() -> Any:
    """The shipped office/kitchen models, or (while none ships) models trained on the layout dataset."""
    from semantic_map.concepts import load_models, train_model_set
    from semantic_map.concepts.bundle import shipped_models_path

    if shipped_models_path().is_file():
        return load_models()
    from semantic_map.layout.dataset import generate_dataset

    places = [r.place for r in generate_dataset()]
    return train_model_set(places, command="tests").bundle()


def tiny_settings() -> Any:
    """Small rooms, the default sensor."""
    from semantic_map.sim.apartment import small_apartment
    from semantic_map.sim.apartment.simulate import SimulationSettings

    return SimulationSettings(apartment=small_apartment())


@cache
def small_run(folder: str, seed: int = 5, frames: int = 160) -> Any:
    """A small apartment simulated once per test session into ``folder``."""
    from semantic_map.sim.apartment.simulate import simulate_apartment

    out = Path(folder)
    return simulate_apartment(seed, out / "run.mcap", truth=out / "truth.json", frames=frames,
                              settings=tiny_settings())
