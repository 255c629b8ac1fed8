"""Test-wide settings: Hypothesis draws its examples from a fixed seed, so that a run of the suite (CI's too) is
the same run every time; ``HYPOTHESIS_PROFILE=explore`` draws fresh examples each run, to look for new failures."""

from __future__ import annotations

import os

from hypothesis import settings

settings.register_profile("deterministic", derandomize=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "deterministic"))
