"""The Dask client a batch runs on: the caller's, one connected to ``--scheduler``, or a LocalCluster.

The LocalCluster binds to 127.0.0.1 only (scheduler, nannies, workers and the scheduler's small HTTP
server, on a free port; no dashboard), runs ``workers``
worker processes with one thread each (replays are CPU-bound Python: processes, not threads), queues tasks
on the scheduler (``worker-saturation`` 1.0: a worker holds only the task it runs, so an idle worker
never waits behind a busy one) and tolerates ``retries`` worker deaths per task (the scheduler's
``allowed_failures``; an existing cluster uses its own ``distributed.scheduler.allowed-failures``).
"""

from __future__ import annotations

import logging
import os
import re
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING

from ..errors import InputError

if TYPE_CHECKING:
    from distributed import Client

__all__ = ["LOOPBACK", "batch_client", "default_workers", "parse_scheduler_address"]

LOOPBACK = "127.0.0.1"
_ADDRESS = re.compile(r"^(tcp|tls)://(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9._-]+):(\d{1,5})$")
_EXAMPLE = "tcp://HOST:PORT, e.g. tcp://127.0.0.1:8786 (the address `dask scheduler` prints)"


def parse_scheduler_address(text: str) -> str:
    """``tcp://host:port`` (or ``tls://``) checked and returned; InputError for anything else."""
    address = text.strip()
    m = _ADDRESS.match(address)
    if m is None:
        hint = " (the scheme is missing)" if "://" not in address else ""
        raise InputError(f"--scheduler {text!r} is no scheduler address{hint}; expected {_EXAMPLE}")
    port = int(m.group(3))
    if not 1 <= port <= 65535:
        raise InputError(f"--scheduler {text!r}: port {port} is out of range 1..65535; expected {_EXAMPLE}")
    return address


def default_workers() -> int:
    """The CPUs this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def _check_workers(workers: int) -> int:
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InputError(f"workers must be a positive number of worker processes, got {workers!r}")
    return workers


@contextmanager
def batch_client(
    client: Client | None = None,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    retries: int = 2,
    connect_timeout_s: float = 10.0,
    silence_logs: int = logging.ERROR,
) -> Iterator[Client]:
    """Yield the client a batch runs on; close what this function opened (never the caller's client).

    ``client``: use it as is. ``scheduler``: connect to that cluster (InputError when the address is
    malformed or nothing answers within ``connect_timeout_s``). Otherwise start a LocalCluster of
    ``workers`` processes (default :func:`default_workers`) on 127.0.0.1.
    """
    if client is not None and (scheduler is not None or workers is not None):
        raise InputError("give either a client or scheduler/workers, not both")
    if scheduler is not None and workers is not None:
        raise InputError("--workers sizes a local cluster; an existing cluster at --scheduler has its own workers")
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise InputError(f"retries must be a non-negative integer, got {retries!r}")
    if client is not None:
        yield client
        return
    with _quiet_distributed(silence_logs):
        yield from _own_client(workers, scheduler, retries, connect_timeout_s, silence_logs)


@contextmanager
def _quiet_distributed(level: int) -> Iterator[None]:
    """Raise the ``distributed`` logger to ``level`` meanwhile (its INFO chatter would reach the root
    handler of the CLI); the batch logs lost workers itself, under ``semantic_map.fleet``."""
    import distributed  # noqa: F401  (its first import sets the logger's level: set ours after it)

    log = logging.getLogger("distributed")
    old = log.level
    log.setLevel(max(level, old))
    try:
        yield
    finally:
        log.setLevel(old)


def _own_client(
    workers: int | None, scheduler: str | None, retries: int, connect_timeout_s: float, silence_logs: int
) -> Iterator[Client]:
    if scheduler is not None:
        address = parse_scheduler_address(scheduler)
        from distributed import Client

        try:
            remote = Client(address, timeout=connect_timeout_s)
        except (OSError, TimeoutError) as exc:
            raise InputError(f"cannot reach a Dask scheduler at {address} within {connect_timeout_s:g} s ({exc}); "
                             "start one with `dask scheduler` and workers with `dask worker ADDRESS`, or "
                             "drop --scheduler for a local cluster") from None  # fmt: skip
        with remote:
            yield remote
        return
    n = _check_workers(workers) if workers is not None else default_workers()
    import dask
    from distributed import Client, LocalCluster

    with dask.config.set({"distributed.scheduler.worker-saturation": 1.0}):
        cluster = LocalCluster(
            n_workers=n, threads_per_worker=1, processes=True, host=LOOPBACK, dashboard_address=None,
            scheduler_kwargs={"allowed_failures": retries, "dashboard_address": f"{LOOPBACK}:0"},
            silence_logs=silence_logs,
        )  # fmt: skip
    with cluster, Client(cluster) as local:
        yield local
