"""MFCC with numpy/scipy, and the 13 audio features of Table I: max − min of each coefficient over frames.

Standard pipeline: pre-emphasis, framing with a Hamming window, power spectrum (rfft), a triangular mel
filterbank (HTK mel scale ``2595 log10(1 + f/700)``), log energies (floored), DCT-II (orthonormal), the
first ``n_mfcc`` coefficients.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy.fft import dct

from ..errors import InputError

__all__ = ["MfccConfig", "hz_to_mel", "mel_filterbank", "mel_to_hz", "mfcc", "mfcc_range"]


@dataclass(frozen=True)
class MfccConfig:
    """MFCC parameters (defaults: the usual speech front end at 16 kHz)."""

    sample_rate_hz: int = 16000
    frame_s: float = 0.025
    hop_s: float = 0.010
    n_fft: int = 512
    n_mels: int = 26
    n_mfcc: int = 13
    f_min_hz: float = 0.0
    f_max_hz: float = 8000.0
    pre_emphasis: float = 0.97
    log_floor: float = 1e-10


def hz_to_mel(f_hz: np.ndarray | float) -> np.ndarray:
    return 2595.0 * np.log10(1.0 + np.asarray(f_hz, dtype=np.float64) / 700.0)


def mel_to_hz(m: np.ndarray | float) -> np.ndarray:
    return 700.0 * (10.0 ** (np.asarray(m, dtype=np.float64) / 2595.0) - 1.0)


@cache
def mel_filterbank(config: MfccConfig) -> np.ndarray:
    """Triangular filters (n_mels, n_fft // 2 + 1) with peaks equally spaced on the mel scale."""
    c = config
    if c.f_max_hz > c.sample_rate_hz / 2 or c.f_min_hz < 0 or c.f_min_hz >= c.f_max_hz:
        raise InputError(f"mel band [{c.f_min_hz}, {c.f_max_hz}] Hz must lie in [0, {c.sample_rate_hz / 2}] Hz")
    n_bins = c.n_fft // 2 + 1
    freqs = np.linspace(0.0, c.sample_rate_hz / 2, n_bins)
    edges = mel_to_hz(np.linspace(hz_to_mel(c.f_min_hz), hz_to_mel(c.f_max_hz), c.n_mels + 2))
    fb = np.zeros((c.n_mels, n_bins))
    for m in range(c.n_mels):
        lo, mid, hi = edges[m], edges[m + 1], edges[m + 2]
        up = (freqs - lo) / (mid - lo)
        down = (hi - freqs) / (hi - mid)
        fb[m] = np.maximum(0.0, np.minimum(up, down))
    fb.flags.writeable = False
    return fb


def mfcc(signal: np.ndarray, config: MfccConfig | None = None) -> np.ndarray:
    """MFCC matrix (n_frames, n_mfcc) of a mono signal sampled at ``config.sample_rate_hz``."""
    c = config or MfccConfig()
    x = np.asarray(signal, dtype=np.float64).ravel()
    frame = round(c.frame_s * c.sample_rate_hz)
    hop = round(c.hop_s * c.sample_rate_hz)
    if frame > c.n_fft:
        raise InputError(f"frame of {frame} samples is longer than n_fft={c.n_fft}")
    if len(x) < frame:
        raise InputError(f"signal of {len(x)} samples is shorter than one frame ({frame} samples)")
    if not np.all(np.isfinite(x)):
        raise InputError("signal holds non-finite samples")
    x = np.append(x[0], x[1:] - c.pre_emphasis * x[:-1])
    n_frames = 1 + (len(x) - frame) // hop
    idx = np.arange(frame)[None, :] + hop * np.arange(n_frames)[:, None]
    frames = x[idx] * np.hamming(frame)[None, :]
    power = np.abs(np.fft.rfft(frames, n=c.n_fft, axis=1)) ** 2 / c.n_fft
    energies = power @ mel_filterbank(c).T
    log_e = np.log(np.maximum(energies, c.log_floor))
    return dct(log_e, type=2, axis=1, norm="ortho")[:, : c.n_mfcc]


def mfcc_range(signal: np.ndarray, config: MfccConfig | None = None) -> np.ndarray:
    """The 13 audio features: max − min of each MFCC coefficient over the frames."""
    m = mfcc(signal, config)
    return m.max(axis=0) - m.min(axis=0)
