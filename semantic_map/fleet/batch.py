"""``replay_many``: many bags replayed as Dask tasks, one merged report.

```python
from semantic_map.fleet import replay_many
report = replay_many(["runs/"], workers=2, out_dir="out", label_map="vocabulary")
print(report.summary()); [r.error for r in report.failed]
```
Every input is checked before a cluster starts (paths, replay options, model and label-map files): bad
input raises :class:`~semantic_map.errors.InputError` (or another SemanticMapError). A bag that fails
does not stop the batch: it is a failed row of the report.
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Iterable
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import InputError
from .cluster import batch_client
from .discover import find_bags, folder_names
from .progress import BatchProgress
from .report import BagResult, BagStatus, BatchReport, write_report
from .runner import new_batch_id, run_tasks
from .tasks import BagTask, OutputSpec, TaskOutput, error_text, replay_bag

if TYPE_CHECKING:
    from distributed import Client

    from ..ros import ReplayOptions

__all__ = ["prepare_models", "prepare_options", "replay_many"]

logger = logging.getLogger("semantic_map.fleet")


def prepare_options(options: ReplayOptions | None, overrides: dict[str, Any]) -> ReplayOptions:
    """The replay options (checked), with a label-map *file* loaded here, so a bad file fails before the
    batch and workers need not see the file; shipped map names stay names."""
    from ..ros import load_label_map
    from ..ros.label_map import SHIPPED_LABEL_MAPS
    from ..ros.stream import resolve_options

    opts = resolve_options(options, overrides)
    lm = opts.label_map
    if isinstance(lm, str | os.PathLike) and not (isinstance(lm, str) and lm in SHIPPED_LABEL_MAPS):
        opts = replace(opts, label_map=load_label_map(Path(lm)))
    return opts


def prepare_models(models: Any) -> Any:
    """A model file loaded here (a bad file fails before the batch; workers need not see it); None (the
    shipped models, which every worker has) and loaded bundles pass through."""
    if isinstance(models, str | os.PathLike):
        from ..concepts import SHIPPED_MODELS, load_models

        if not (isinstance(models, str) and models in SHIPPED_MODELS) and not Path(models).is_file():
            raise InputError(f"model file {str(models)!r} does not exist; give a model file "
                             "(semantic-map train places --out ...), a shipped model's name "
                             f"({', '.join(SHIPPED_MODELS)}) or none for the shipped models")  # fmt: skip
        return load_models(models)
    return models


def _write_files(out_dir: Path, folder: str, files: tuple[tuple[str, bytes], ...]) -> tuple[str, ...]:
    from ..atomic import atomic_write_bytes

    written = []
    for name, data in files:
        atomic_write_bytes(out_dir / folder / name, data)
        written.append(f"{folder}/{name}")
    return tuple(written)


def replay_many(
    paths: Iterable[str | os.PathLike[str]] | str | os.PathLike[str],
    client: Client | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    out_dir: str | os.PathLike[str] | None = None,
    options: ReplayOptions | None = None,
    models: Any = None,
    png: bool = True,
    markers: bool = False,
    graph: str | None = None,
    retries: int = 2,
    keep_maps: bool | None = None,
    progress: bool = False,
    **replay_options: Any,
) -> BatchReport:
    """Replay every bag of ``paths`` (bags, or folders searched for bags) as one Dask task each.

    - ``client``: an existing ``distributed.Client`` (left open); else ``scheduler`` (``tcp://host:port``
      of a running cluster) or a LocalCluster of ``workers`` processes on 127.0.0.1 (default: one per CPU),
      closed at the end.
    - ``out_dir``: per bag, the files ``semantic-map replay`` writes (``<stem>_map.json``, and with ``png``
      ``<stem>_map.png``, with ``markers`` ``<stem>_markers.mcap``, with ``graph`` (an export format)
      ``<stem>_graph.*``) in the subfolder ``result.folder``,
      and ``report.json`` / ``report.csv``; None writes nothing.
    - ``options`` / ``**replay_options``: the replay options (:class:`semantic_map.ros.ReplayOptions`
      fields: ``label_map``, ``min_score``, ``detections_topic`` ...); ``models``: a model file or bundle.
    - ``retries``: Dask retries per task, for a lost worker (local cluster) and for a task that raised an
      unexpected error; bad bags are not retried.
    - ``keep_maps``: keep each map's JSON text in ``result.map_json`` (default: when ``out_dir`` is None).
    Returns the :class:`BatchReport` (results in bag order).
    """
    bags = find_bags(paths)
    folders = folder_names(bags)
    opts = prepare_options(options, replay_options)
    bundle = prepare_models(models)
    out = Path(out_dir) if out_dir is not None else None
    if out is not None:  # before any cluster starts: an output folder we cannot make is bad input
        if out.exists() and not out.is_dir():
            raise InputError(f"--out {str(out)!r} is a file; give a folder for the per-bag outputs and the report")
        out.mkdir(parents=True, exist_ok=True)
    keep = out is None if keep_maps is None else bool(keep_maps)
    spec = OutputSpec(png=png and out is not None, markers=markers and out is not None,
                      graph=graph if out is not None else None)  # fmt: skip
    batch = new_batch_id()
    tasks = [BagTask(batch, i, str(bag), folder, opts, bundle, spec, path=os.path.abspath(bag))
             for i, (bag, folder) in enumerate(zip(bags, folders, strict=True))]  # fmt: skip
    results: list[BagResult | None] = [None] * len(tasks)
    t0 = time.perf_counter()
    with batch_client(client, workers=workers, scheduler=scheduler, retries=retries) as c:
        n_workers = len(c.nthreads())
        start = time.perf_counter()
        with BatchProgress(len(tasks), "replay-batch", unit="bag", enabled=progress) as bar:

            def on_result(i: int, value: TaskOutput) -> bool:
                r = replace(value.result, attempts=max(1, len(bar.attempts(i))))
                if r.ok:
                    files = _write_files(out, r.folder, value.files) if out is not None else ()
                    text = next((data for name, data in value.files if name.endswith("_map.json")), None)
                    r = replace(r, files=files, map_json=text.decode("utf-8") if keep and text is not None else None)
                else:
                    logger.warning("%s: %s", r.bag, r.error)
                results[i] = r
                return r.ok

            def on_error(i: int, exc: BaseException) -> None:
                t = tasks[i]
                logger.warning("%s: %s", t.bag, error_text(exc))
                seen = bar.attempts(i)
                results[i] = BagResult(i, t.bag, t.folder, BagStatus.FAILED, error=error_text(exc),
                                       worker=seen[-1] if seen else None, attempts=max(1, len(seen)))  # fmt: skip

            run_tasks(c, replay_bag, tasks, batch=batch, names=[t.bag for t in tasks], bar=bar,
                      on_result=on_result, on_error=on_error, retries=retries)  # fmt: skip
        wall_s = time.perf_counter() - start
        address = str(c.scheduler.address) if c.scheduler is not None else ""
    done = [r for r in results if r is not None]
    assert len(done) == len(tasks), "every task reports back"
    report = BatchReport(tuple(done), wall_s, n_workers, address, retries, startup_s=start - t0)
    if out is not None:
        write_report(report, out)
    return report
