"""The progress bar's text."""

from __future__ import annotations

import io

from semantic_map.progress import Progress, format_rate


def test_slow_rates_keep_two_decimals_and_fast_ones_are_whole() -> None:
    assert format_rate(0.25) == "0.25"
    assert format_rate(9.994) == "9.99"
    assert format_rate(12345.6) == "12,346"


def test_the_bar_shows_counts_and_a_slow_rate() -> None:
    bar = Progress(8, "replay", unit="bag", stream=io.StringIO(), enabled=False)
    bar.update(2)
    text = bar.render(now=bar._start + 8.0)
    assert "2/8 bag" in text
    assert "0.25 bag/s" in text
    assert "24s left" in text
