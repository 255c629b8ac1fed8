"""MFCC (numpy/scipy) against an explicit oracle; haptic/proprioceptive trace statistics."""

from __future__ import annotations

import numpy as np
import pytest

from semantic_map.errors import InputError
from semantic_map.perception.audio import MfccConfig, hz_to_mel, mel_filterbank, mel_to_hz, mfcc, mfcc_range
from semantic_map.perception.haptic import trace_stats


def test_mel_scale_round_trip_and_filterbank_shape() -> None:
    f = np.array([0.0, 100.0, 1000.0, 7999.0])
    assert np.allclose(mel_to_hz(hz_to_mel(f)), f)
    assert hz_to_mel(1000.0) == pytest.approx(999.99, abs=0.1)  # HTK: 1000 Hz ~ 1000 mel
    c = MfccConfig()
    fb = mel_filterbank(c)
    assert fb.shape == (c.n_mels, c.n_fft // 2 + 1)
    assert np.all(fb >= 0) and np.all(fb.max(axis=1) > 0.5)
    centres = np.argmax(fb, axis=1)
    assert np.all(np.diff(centres) > 0)  # peaks rise along the mel scale


def test_mfcc_matches_an_explicit_oracle() -> None:
    rng = np.random.default_rng(3)
    c = MfccConfig()
    x = np.sin(2 * np.pi * 440 * np.arange(4000) / c.sample_rate_hz) + 0.01 * rng.standard_normal(4000)
    got = mfcc(x, c)
    # oracle: loops and an explicit DCT-II (orthonormal) sum
    y = np.append(x[0], x[1:] - c.pre_emphasis * x[:-1])
    frame, hop = 400, 160
    fb = mel_filterbank(c)
    n_frames = 1 + (len(y) - frame) // hop
    want = np.zeros((n_frames, c.n_mfcc))
    m = np.arange(c.n_mels)
    for t in range(n_frames):
        seg = y[t * hop : t * hop + frame] * np.hamming(frame)
        spec = np.abs(np.fft.rfft(seg, n=c.n_fft)) ** 2 / c.n_fft
        logm = np.log(np.maximum(fb @ spec, c.log_floor))
        for k in range(c.n_mfcc):
            scale = np.sqrt(1 / c.n_mels) if k == 0 else np.sqrt(2 / c.n_mels)
            want[t, k] = scale * np.sum(logm * np.cos(np.pi * k * (2 * m + 1) / (2 * c.n_mels)))
    assert np.allclose(got, want, atol=1e-9)


def test_mfcc_range_grows_with_impacts() -> None:
    rng = np.random.default_rng(0)
    quiet = 1e-3 * rng.standard_normal(16000)
    loud = quiet.copy()
    loud[4000:4100] += np.sin(np.arange(100)) * 2.0
    assert mfcc_range(loud)[0] > 5 * mfcc_range(quiet)[0]
    assert mfcc_range(quiet).shape == (13,)


def test_mfcc_bad_input() -> None:
    with pytest.raises(InputError, match="shorter than one frame"):
        mfcc(np.zeros(100))
    with pytest.raises(InputError, match="non-finite"):
        mfcc(np.full(1000, np.nan))
    with pytest.raises(InputError, match="mel band"):
        mel_filterbank(MfccConfig(f_max_hz=9000.0))


def test_trace_stats() -> None:
    s = trace_stats(np.array([1.0, 3.0, 2.0, 6.0]))
    assert s.tolist() == pytest.approx([5.0, 1.0, 6.0, 3.0, 3.5, np.sqrt(3.5)])
    with pytest.raises(InputError, match="empty"):
        trace_stats(np.array([]))
