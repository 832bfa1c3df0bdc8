"""Run benchmark jobs as Ray tasks: on a local cluster this process starts, or on an existing
one (``pip install costeer[cluster]``). Ray is imported here only, when a sweep asks for it.

A job is a plain tuple and its outcome a JSON-able dict, so the same function gives the same
outcomes wherever it runs; each task is one seeded run. On an existing cluster every node
needs costeer installed (the function is shipped by value, costeer is imported on the node).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import click


def run_on_ray(fn: Callable[[Any], dict[str, Any]], jobs: Sequence[Any], cluster: str,
               cpus: int, done: Callable[[dict[str, Any]], None]) -> list[dict[str, Any]]:
    """``fn(job)`` for every job as Ray tasks, ``done`` called as each finishes."""
    try:
        import ray
    except ImportError:
        raise click.UsageError("--cluster needs Ray: pip install 'costeer[cluster]'") from None
    started = not ray.is_initialized()
    if started:
        if cluster == "local":
            ray.init(num_cpus=max(1, cpus), include_dashboard=False, log_to_driver=False,
                     configure_logging=False)
        else:
            try:
                ray.init(address=cluster, log_to_driver=False, configure_logging=False)
            except (ConnectionError, RuntimeError, ValueError) as exc:
                raise click.UsageError(f"cannot join the Ray cluster at {cluster!r}: "
                                       f"{exc}") from None
    try:
        remote = ray.remote(num_cpus=1)(fn)
        pending = [remote.remote(job) for job in jobs]
        outcomes = []
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            outcomes.append(ray.get(ready[0]))
            done(outcomes[-1])
        return outcomes
    finally:
        if started:
            ray.shutdown()
