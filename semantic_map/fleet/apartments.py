"""``evaluate_many``: simulated apartments evaluated as Dask tasks (simulate, replay and score per seed).

Each seed is one task running :func:`semantic_map.sim.apartment.evaluate_apartment` on a worker (MuJoCo
renders on the worker's CPU); the scores are the same as the sequential ``evaluate apartment`` command's,
seed for seed. A seed whose simulation fails (a :class:`~semantic_map.errors.SemanticMapError` or an
``OSError``) is a failed run of the batch, not the end of it.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..errors import InputError, SemanticMapError
from .batch import prepare_models
from .cluster import batch_client
from .progress import BatchProgress
from .runner import new_batch_id, run_tasks
from .tasks import announce_start, error_text

if TYPE_CHECKING:
    from distributed import Client

    from ..sim.apartment import ApartmentScores

__all__ = ["ApartmentBatch", "SeedFailure", "SeedRun", "SeedTask", "evaluate_many", "evaluate_seed"]

logger = logging.getLogger("semantic_map.fleet")


@dataclass(frozen=True)
class SeedTask:
    """One apartment of a batch."""

    batch: str
    index: int
    seed: int
    settings: Any = None  # SimulationSettings (None: the defaults)
    frames: int | None = None
    models: Any = None  # a ModelBundle loaded by the driver, or None for the shipped models


@dataclass(frozen=True)
class SeedRun:
    """How one seed went: its scores, or the error that stopped it."""

    seed: int
    scores: ApartmentScores | None
    error: str | None
    wall_s: float | None
    worker: str | None
    attempts: int = 1

    @property
    def ok(self) -> bool:
        return self.scores is not None


@dataclass(frozen=True)
class SeedFailure:
    """A seed that failed, and why."""

    seed: int
    error: str


@dataclass(frozen=True)
class ApartmentBatch:
    """Every seed's run in seed order, and how the batch ran."""

    runs: tuple[SeedRun, ...]
    wall_s: float
    workers: int
    startup_s: float = 0.0

    @property
    def scores(self) -> tuple[ApartmentScores, ...]:
        return tuple(r.scores for r in self.runs if r.scores is not None)

    @property
    def failures(self) -> tuple[SeedFailure, ...]:
        return tuple(SeedFailure(r.seed, r.error or "") for r in self.runs if not r.ok)

    def table(self) -> str:
        """The per-seed table and totals of ``evaluate apartment``, then one line per failed seed."""
        from ..sim.apartment.evaluate import format_fleet

        lines = [format_fleet(self.scores)]
        lines += [f"seed {f.seed}: FAILED {f.error}" for f in self.failures]
        return "\n".join(lines)

    def as_dict(self) -> dict[str, Any]:
        from ..sim.apartment.evaluate import fleet_totals

        def clean(v: Any) -> Any:  # NaN rates -> null, so the file is strict JSON
            return None if isinstance(v, float) and math.isnan(v) else v

        return {
            "seeds": [r.seed for r in self.runs],
            "totals": {k: clean(v) for k, v in fleet_totals(self.scores).items()},
            "apartments": [{k: clean(v) for k, v in r.scores.as_dict().items()} for r in self.runs if r.scores],
            "failed": [{"seed": f.seed, "error": f.error} for f in self.failures],
            "runs": [{"seed": r.seed, "ok": r.ok, "wall_s": r.wall_s, "worker": r.worker, "attempts": r.attempts}
                     for r in self.runs],
            "wall_s": round(self.wall_s, 3), "startup_s": round(self.startup_s, 3), "workers": self.workers,
        }  # fmt: skip


def evaluate_seed(task: SeedTask) -> SeedRun:
    """Simulate, replay and score ``task.seed`` (on a worker); bad input becomes a failed run."""
    from ..sim.apartment.evaluate import evaluate_apartment

    start = time.perf_counter()
    worker, _pid = announce_start(task.batch, task.index)
    try:
        scores = evaluate_apartment(task.seed, settings=task.settings, frames=task.frames, models=task.models)
    except (SemanticMapError, OSError) as exc:
        return SeedRun(task.seed, None, error_text(exc), time.perf_counter() - start, worker)
    return SeedRun(task.seed, scores, None, time.perf_counter() - start, worker)


def evaluate_many(
    seeds: Iterable[int],
    client: Client | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    settings: Any = None,
    frames: int | None = None,
    models: Any = None,
    retries: int = 2,
    progress: bool = False,
) -> ApartmentBatch:
    """Evaluate the apartment of every seed as one Dask task (cluster choice as in ``replay_many``)."""
    seed_list = list(seeds)
    if not seed_list:
        raise InputError("no seeds given; give seeds such as 0-9 or 3,5,11")
    if any(isinstance(s, bool) or not isinstance(s, int) or s < 0 for s in seed_list):
        raise InputError(f"seeds must be non-negative integers, got {seed_list!r}")
    if frames is not None and (isinstance(frames, bool) or not isinstance(frames, int) or frames <= 0):
        raise InputError(f"frames must be a positive number of frames, got {frames!r}")
    bundle = prepare_models(models)
    batch = new_batch_id()
    tasks = [SeedTask(batch, i, s, settings, frames, bundle) for i, s in enumerate(seed_list)]
    runs: list[SeedRun | None] = [None] * len(tasks)
    t0 = time.perf_counter()
    with batch_client(client, workers=workers, scheduler=scheduler, retries=retries) as c:
        n_workers = len(c.nthreads())
        start = time.perf_counter()
        with BatchProgress(len(tasks), "evaluate apartments", unit="apartment", enabled=progress) as bar:

            def on_result(i: int, run: SeedRun) -> bool:
                attempts = max(1, len(bar.attempts(i)))
                runs[i] = SeedRun(run.seed, run.scores, run.error, run.wall_s, run.worker, attempts)
                if not run.ok:
                    logger.warning("seed %d: %s", run.seed, run.error)
                return run.ok

            def on_error(i: int, exc: BaseException) -> None:
                logger.warning("seed %d: %s", tasks[i].seed, error_text(exc))
                seen = bar.attempts(i)
                runs[i] = SeedRun(tasks[i].seed, None, error_text(exc), None, seen[-1] if seen else None,
                                  max(1, len(seen)))  # fmt: skip

            run_tasks(c, evaluate_seed, tasks, batch=batch, names=[f"seed {t.seed}" for t in tasks], bar=bar,
                      on_result=on_result, on_error=on_error, retries=retries)  # fmt: skip
        wall_s = time.perf_counter() - start
    done = [r for r in runs if r is not None]
    assert len(done) == len(tasks), "every task reports back"
    return ApartmentBatch(tuple(done), wall_s, n_workers, startup_s=start - t0)
