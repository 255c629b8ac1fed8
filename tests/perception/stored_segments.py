"""Robot-regime segments stored for the cut tests (``data/*.npz``): a segment's voxels, normals and one mask."""

from __future__ import annotations

from pathlib import Path

import numpy as np

DATA = Path(__file__).parent / "data"


def stored_segment(file: str, name: str, mask: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(voxels, normals, the boolean mask ``mask``) of segment ``name`` in ``data/file`` (stored as float32)."""
    with np.load(DATA / file) as data:
        return (
            data[f"{name}_points"].astype(np.float64),
            data[f"{name}_normals"].astype(np.float64),
            data[f"{name}_{mask}"],
        )
