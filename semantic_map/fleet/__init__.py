"""Fleet replays on Dask: many bags (or simulated apartments) as tasks on a cluster, one merged report.

```python
from semantic_map.fleet import replay_many
report = replay_many(["runs/"], workers=2, out_dir="out", label_map="vocabulary")
print(report.summary())
```
- :func:`replay_many` (:mod:`.batch`): bags -> :class:`BatchReport` (:mod:`.report`), outputs under
  ``out_dir``; :func:`evaluate_many` (:mod:`.apartments`): apartment seeds -> :class:`ApartmentBatch`.
- :mod:`.cluster` opens the client (a LocalCluster on 127.0.0.1, or ``--scheduler``), :mod:`.runner` runs
  the tasks with the progress bar of :mod:`.progress`, :mod:`.tasks` is the work of one bag on a worker,
  :mod:`.discover` finds the bags and names their output folders.

Importing this package does not import dask or distributed; running a batch does.
"""

from .apartments import ApartmentBatch, SeedFailure, evaluate_many
from .batch import replay_many
from .cluster import batch_client, default_workers, parse_scheduler_address
from .discover import find_bags, folder_names
from .report import CSV_COLUMNS, BagResult, BagStatus, BatchReport, PlaceSummary, write_report

__all__ = [
    "CSV_COLUMNS",
    "ApartmentBatch",
    "BagResult",
    "BagStatus",
    "BatchReport",
    "PlaceSummary",
    "SeedFailure",
    "batch_client",
    "default_workers",
    "evaluate_many",
    "find_bags",
    "folder_names",
    "parse_scheduler_address",
    "replay_many",
    "write_report",
]
