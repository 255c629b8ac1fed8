"""Run one function over many items as Dask tasks, with a progress bar of done, failed and running.

Each item becomes one task (``client.submit(fn, item, key=..., retries=...)``). Workers log a start event
per attempt under the batch's topic (see :func:`semantic_map.fleet.tasks.announce_start`); the client
subscribes to it, so the bar counts running tasks and the driver knows how many attempts a task took
(a second attempt means its worker was lost, or it raised and Dask retried it). Results are handed to
``on_result`` in completion order on the calling thread, and released right away, so the driver holds one
result at a time.
"""

from __future__ import annotations

import asyncio
import logging
import time
import uuid
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from .progress import BatchProgress
from .tasks import event_topic

if TYPE_CHECKING:
    from distributed import Client

__all__ = ["new_batch_id", "run_tasks"]

logger = logging.getLogger("semantic_map.fleet")


def new_batch_id() -> str:
    """A fresh id: task keys and the event topic of a batch never clash with another batch's."""
    return uuid.uuid4().hex[:12]


def run_tasks(
    client: Client,
    fn: Callable[[Any], Any],
    items: Sequence[Any],
    *,
    batch: str,
    names: Sequence[str],
    bar: BatchProgress,
    on_result: Callable[[int, Any], bool],
    on_error: Callable[[int, BaseException], None],
    retries: int,
    poll_s: float = 0.05,
) -> None:
    """Submit ``fn(items[i])`` for every i and wait for all of them.

    ``on_result(i, value)`` returns whether task i succeeded (a task may return a failure it caught);
    ``on_error(i, exc)`` gets the exception of a task whose attempts ran out (its own error after
    ``retries`` retries, ``KilledWorker`` after too many lost workers, a cancellation when the scheduler
    went away). ``names[i]`` labels task i in the log. On an interrupt the remaining tasks are cancelled.
    """
    from distributed import as_completed

    def on_event(event: tuple[float, Any]) -> None:
        msg = event[1]
        if not isinstance(msg, dict) or "index" not in msg:
            return
        i = int(msg["index"])
        attempt = bar.started(i, str(msg.get("worker")))
        if attempt > 1:
            logger.warning("%s: attempt %d on %s (the previous worker was lost or the task raised)",
                           names[i], attempt, msg.get("worker"))  # fmt: skip

    topic = event_topic(batch)
    client.subscribe_topic(topic, on_event)
    futures = []
    try:
        for i, item in enumerate(items):
            futures.append(client.submit(fn, item, key=f"semantic_map-{batch}-{i}", retries=retries, pure=False))
        index = {f.key: i for i, f in enumerate(futures)}
        pending = as_completed(futures)
        while not pending.is_empty():
            if not pending.has_ready():
                time.sleep(poll_s)
                bar.refresh()
                continue
            for fut in pending.next_batch(block=False):
                i = index[fut.key]
                try:
                    value = fut.result()
                except (Exception, asyncio.CancelledError) as exc:
                    on_error(i, exc)
                    bar.finished(i, False)
                else:
                    bar.finished(i, bool(on_result(i, value)))
                finally:
                    fut.release()
    except BaseException:
        if futures:
            client.cancel(futures)
        raise
    finally:
        client.unsubscribe_topic(topic)
