"""Batch planning on a Dask cluster: many maps × queries × configurations, as Parquet rows.

:func:`load_spec` reads what to plan (:mod:`clearnav.batch.spec`), :func:`run_batch`
runs it on a local or remote cluster (:mod:`clearnav.batch.run`), each task on a
worker (:mod:`clearnav.batch.worker`). ``clearnav batch SPEC.yaml`` is the command.
Needs the ``batch`` extra (dask, distributed, pyarrow).
"""

from clearnav.batch.run import BatchReport, GroupSummary, read_rows, run_batch
from clearnav.batch.spec import BatchSpec, Configuration, Task, load_spec, spec_of

__all__ = [
    "BatchReport",
    "BatchSpec",
    "Configuration",
    "GroupSummary",
    "Task",
    "load_spec",
    "read_rows",
    "run_batch",
    "spec_of",
]
