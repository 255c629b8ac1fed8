"""What the normal-azimuth histogram tells the noun and adjective detectors, independent of heading.

The visual 66 carry a 20-bin histogram of the normals' azimuth ``atan2(n_y, n_x)`` in the robot frame. It
records which way the object's faces point — its yaw on the table and the side the camera sees it from — as
much as its shape: a box turned by 18 degrees moves its mass by one bin, and the training set holds one
heading per object (drawn within +/- 45 degrees) while a scene turns every object anew. What an object *is*
does not depend on its heading; what does carry over is how the normals spread around it (one or two face
peaks for a box, an even spread for a cylinder, a ball or a cup).

:class:`AzimuthFeatures` chooses how the histogram enters the noun and adjective prototypes:

- ``"spectrum"``: the magnitudes of its circular discrete Fourier transform, harmonics
  ``1 .. bins/2`` (the constant term is always 1/bins of a normalised histogram and is dropped). A turn of
  the object is a circular shift of the histogram and leaves these magnitudes unchanged (Fourier
  descriptors), while the spread is kept: an even spread has none, one face has all harmonics, two
  opposite faces the even ones.
- ``"histogram"``: the robot-frame histogram as measured (the paper's feature).
- ``"none"`` (default): left out.

Development seeds 100-109 (realistic regime, 663 scene objects), nouns with the web / prototypes alone, with
the nouns' shared calibration: 643 / 646 (histogram), 650 / 652 (none), 651 / 652 (spectrum); clean regime
(seeds 100-104, 325 objects): 322 / 322, 325 / 325, 325 / 325. The two invariant forms tie; the default is
the simpler one.
"""

from __future__ import annotations

from enum import StrEnum

import numpy as np
import numpy.typing as npt

from ..errors import InputError
from .factor_graph import FloatArray

__all__ = ["AzimuthFeatures", "azimuth_features", "azimuth_spectrum", "dropped_columns", "heading_invariant"]


class AzimuthFeatures(StrEnum):
    """How the normal-azimuth histogram enters the noun and adjective prototypes (see module docstring)."""

    SPECTRUM = "spectrum"
    HISTOGRAM = "histogram"
    NONE = "none"


def azimuth_features(mode: AzimuthFeatures | str) -> AzimuthFeatures:
    """``mode`` as an :class:`AzimuthFeatures`; an unknown name is an :class:`InputError` naming the choices."""
    try:
        return AzimuthFeatures(mode)
    except ValueError:
        choices = ", ".join(repr(m.value) for m in AzimuthFeatures)
        raise InputError(f"azimuth must be one of {choices}, got {mode!r}") from None


def azimuth_spectrum(histograms: npt.ArrayLike) -> FloatArray:
    """(n, B) circular histograms -> (n, B // 2) magnitudes of the DFT harmonics 1 .. B // 2.

    Invariant to a circular shift of each row (a turn of the object by a whole number of bins)."""
    h = np.atleast_2d(np.asarray(histograms, dtype=np.float64))
    return np.asarray(np.abs(np.fft.rfft(h, axis=1))[:, 1 : h.shape[1] // 2 + 1])


def dropped_columns(block: tuple[int, int], mode: AzimuthFeatures | str) -> npt.NDArray[np.intp]:
    """The columns of the azimuth block ``[a, b)`` the prototypes leave out under ``mode``."""
    a, b = block
    m = azimuth_features(mode)
    if m is AzimuthFeatures.HISTOGRAM:
        return np.arange(0, dtype=np.intp)
    if m is AzimuthFeatures.NONE:
        return np.arange(a, b, dtype=np.intp)
    return np.arange(a + (b - a) // 2, b, dtype=np.intp)


def heading_invariant(
    entity: npt.ArrayLike, block: tuple[int, int], mode: AzimuthFeatures | str
) -> tuple[FloatArray, npt.NDArray[np.intp]]:
    """Entity vectors (n, d) with the azimuth histogram in columns ``block`` = [a, b) replaced per ``mode``:
    returns the vectors (same width; under ``"spectrum"`` the harmonics fill columns a .. a + (b - a) // 2 and
    the rest of the block is zero) and the columns of the block to drop from the prototypes."""
    x = np.array(np.atleast_2d(np.asarray(entity, dtype=np.float64)))
    dropped = dropped_columns(block, mode)
    if azimuth_features(mode) is AzimuthFeatures.SPECTRUM:
        a, b = block
        k = (b - a) // 2
        x[:, a : a + k] = azimuth_spectrum(x[:, a:b])
        x[:, a + k : b] = 0.0
    return x, dropped
