"""Shake an object and turn the rattles' contact impulses into sound (numpy), then into the 13 audio features.

The shake holds the object in the hand, lifts it and moves it sinusoidally (lateral + vertical). Each physics
step, the normal contact impulse between every rattle and its cage is read; an *impact* is a rise of that
impulse from one step to the next. Impacts excite the object's modes (a sum of exponentially damped sines:
hard objects ring high and long, soft ones thud low and short) plus a short click; a quiet background noise
floor is always present (the microphone). The signal's MFCC max − min per coefficient are the features.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...perception.audio import MfccConfig, mfcc_range
from . import _mujoco
from .objects import AdjectiveRule, ObjectSpec
from .robot import Robot

mujoco = _mujoco.mujoco

__all__ = ["ModalSound", "ShakeConfig", "ShakeRecord", "modal_sound", "shake", "synthesize"]


@dataclass(frozen=True)
class ShakeConfig:
    """The shake motion and the sound synthesis parameters."""

    lift_m: float = 0.10
    frequency_hz: float = 4.0
    lateral_amplitude_m: float = 0.035
    vertical_amplitude_m: float = 0.015
    duration_s: float = 1.0
    sample_rate_hz: int = 16000
    impulse_gain: float = 800.0  # signal amplitude per N·s of impact impulse
    click_s: float = 0.0015
    click_gain: float = 0.3
    noise_floor: float = 1e-3  # std of the microphone's background noise


@dataclass(frozen=True)
class ModalSound:
    """Modes of an object's body: frequencies (Hz), decay times (s), relative amplitudes."""

    frequencies_hz: tuple[float, ...]
    decays_s: tuple[float, ...]
    amplitudes: tuple[float, ...]


@dataclass(frozen=True)
class ShakeRecord:
    """Impacts of one shake: times (s from the shake's start) and impulses (N·s)."""

    times_s: np.ndarray
    impulses_ns: np.ndarray
    duration_s: float


def modal_sound(spec: ObjectSpec, rule: AdjectiveRule | None = None) -> ModalSound:
    """Modes from material and size: hard bodies ring (kHz, tens of ms), soft ones thud (hundreds of Hz, ms)."""
    r = rule or AdjectiveRule()
    size = max(spec.length_m, spec.width_m, spec.height_m)
    hard = spec.stiffness_n_per_m >= r.hard_min_stiffness_n_per_m
    f0 = (2400.0 if hard else 450.0) * math.sqrt(0.08 / size)
    tau = 0.04 if hard else 0.005
    ratios = (1.0, 2.32, 4.25)
    return ModalSound(
        frequencies_hz=tuple(min(f0 * q, 7500.0) for q in ratios),
        decays_s=(tau, tau * 0.6, tau * 0.35),
        amplitudes=(1.0, 0.5, 0.25),
    )


def shake(robot: Robot, object_id: int, config: ShakeConfig | None = None, phase_rad: float = 0.0) -> ShakeRecord:
    """Lift, shake and put back the object; returns the rattle impacts during the shake."""
    c = config or ShakeConfig()
    w = robot.world
    h = w.handles[object_id]
    rest, _ = w.pose(object_id)
    top = rest + np.array([0.0, 0.0, c.lift_m])
    robot.carry(object_id, [rest + np.array([0.0, 0.0, 0.002]), top], 0.3)
    rattle_index = {g: k for k, g in enumerate(h.rattle_geoms)}
    cage = set(h.cage_geoms)
    prev = np.zeros(len(rattle_index))
    force6 = np.zeros(6)
    times: list[float] = []
    imps: list[float] = []
    dt = w.model.opt.timestep
    t0 = w.time_s
    om = 2 * math.pi * c.frequency_hz

    def path(t: float) -> tuple[np.ndarray, np.ndarray]:
        p = top + np.array(
            [0.0, c.lateral_amplitude_m * math.sin(om * t + phase_rad), c.vertical_amplitude_m * math.sin(2 * om * t)]
        )
        v = np.array(
            [
                0.0,
                c.lateral_amplitude_m * om * math.cos(om * t + phase_rad),
                2 * om * c.vertical_amplitude_m * math.cos(2 * om * t),
            ]
        )
        return p, v

    def record() -> None:
        nonlocal prev
        if not rattle_index:
            return
        d = w.data
        now = np.zeros(len(rattle_index))
        for i in range(d.ncon):
            g1, g2 = int(d.contact.geom1[i]), int(d.contact.geom2[i])
            k = rattle_index.get(g1, rattle_index.get(g2, -1))
            if k < 0 or not (g1 in cage or g2 in cage):
                continue
            mujoco.mj_contactForce(w.model, d, i, force6)
            now[k] += abs(float(force6[0])) * dt
        rise = float(np.sum(np.maximum(0.0, now - prev)))
        if rise > 0:
            times.append(w.time_s - t0)
            imps.append(rise)
        prev = now

    robot.hold_path(object_id, path, c.duration_s, each=record)
    robot.carry(object_id, [path(c.duration_s)[0], top, rest + np.array([0.0, 0.0, 0.002])], 0.3)
    robot.release(object_id)
    w.step(w.steps_for(0.3))
    return ShakeRecord(np.asarray(times), np.asarray(imps), c.duration_s)


def synthesize(
    record: ShakeRecord, sound: ModalSound, rng: np.random.Generator, config: ShakeConfig | None = None
) -> np.ndarray:
    """The microphone signal of a shake: modal responses to every impact, clicks and the noise floor."""
    c = config or ShakeConfig()
    fs = c.sample_rate_hz
    n = round(record.duration_s * fs)
    excitation = np.zeros(n)
    if len(record.times_s):
        idx = np.clip(np.round(record.times_s * fs).astype(np.int64), 0, n - 1)
        np.add.at(excitation, idx, record.impulses_ns * c.impulse_gain)
    t = np.arange(round(5 * max(sound.decays_s) * fs)) / fs
    h = np.zeros_like(t)
    for f, tau, a in zip(sound.frequencies_hz, sound.decays_s, sound.amplitudes, strict=True):
        h += a * np.exp(-t / tau) * np.sin(2 * math.pi * f * t)
    from scipy.signal import fftconvolve

    signal = fftconvolve(excitation, h)[:n]
    click_n = max(1, round(c.click_s * fs))
    click = rng.standard_normal(click_n) * np.hanning(click_n + 2)[1:-1]
    signal += c.click_gain * fftconvolve(excitation, click)[:n]
    signal += rng.standard_normal(n) * c.noise_floor
    return signal


def audio_features(
    robot: Robot, spec: ObjectSpec, rng: np.random.Generator, config: ShakeConfig | None = None, phase_rad: float = 0.0
) -> np.ndarray:
    """Shake the object, synthesize what the microphone hears, return MFCC max − min (13)."""
    c = config or ShakeConfig()
    rec = shake(robot, spec.id, c, phase_rad)
    sig = synthesize(rec, modal_sound(spec), rng, c)
    return mfcc_range(sig, MfccConfig(sample_rate_hz=c.sample_rate_hz, f_max_hz=c.sample_rate_hz / 2))
