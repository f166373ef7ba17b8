"""Scale-out on Dask (``dask.distributed``): ``--scheduler local|tcp://host:port``.

A workability study over a real scatter diagram is ~10^5 launches: hours on one machine.
``workability`` and ``predict`` take ``--scheduler``:

- not given: today's local process pool (``--workers``) or the ensemble kernel's own threads;
- ``local``: a ``LocalCluster`` of ``--workers`` single-threaded worker processes on
  127.0.0.1 (its HTTP endpoints on a free loopback port: nothing listens beyond 127.0.0.1);
- ``tcp://host:port``: a user's running scheduler (``dask scheduler`` on one machine,
  ``dask worker tcp://host:port --nthreads 1`` on each other; every worker needs only this
  package and its ``config/`` installed, e.g. ``pip install -e .``, nothing else).

The results are bit-identical to the local run: the tasks are the same pure functions of
their inputs (a workability cell = one design, sea state and option set over fixed seeds;
a prediction = consecutive slices of the ensemble's seeds, put back in seed order), and no
launch depends on which other launches share its batch (the wave-evaluation bound is a
property of the sea state, not of the seed). Progress is printed per task as each finishes.
A task on a worker that is lost is re-run elsewhere by the scheduler; a study that is
itself interrupted resumes from its finished cells (``workability``'s cell cache).

Pure core (no rclpy); ``distributed`` is imported only when a scheduler is asked for.
"""
from __future__ import annotations

import re
import sys
import time
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any, Callable, Iterator, List, Optional, Sequence, TextIO, TypeVar

if TYPE_CHECKING:   # annotations only: no import at run time
    from rescue_craft_sim.craft.parameters import LaunchConfig
    from rescue_craft_sim.sea.sea_states import SeaState

SCHEDULER_HELP = ('run on Dask: "local" (a LocalCluster of --workers processes on 127.0.0.1) or '
                  'the address of a running scheduler, tcp://HOST:PORT (workers need only this '
                  'package); default: the local process pool. Results are bit-identical either way')
SLICE_RUNS = 25
"""Launches per prediction task: small enough to spread 1000 runs over many workers, large
enough that the ensemble kernel's per-call set-up stays a few per cent."""
CONNECT_TIMEOUT_S = 30.0

_ADDRESS = re.compile(r'^tcp://(?P<host>[A-Za-z0-9._-]+|\[[0-9A-Fa-f:]+\]):(?P<port>\d{1,5})$')
T = TypeVar('T')


class SchedulerError(ValueError):
    """A ``--scheduler`` value that is not ``local`` nor ``tcp://HOST:PORT``, or one that fails."""


def parse_scheduler(text: Optional[str]) -> Optional[str]:
    """``None`` (the local pool), ``'local'`` or a checked ``tcp://host:port``."""
    if text is None:
        return None
    text = text.strip()
    if text == 'local':
        return text
    match = _ADDRESS.match(text)
    if match is None or not 0 < int(match.group('port')) < 65536:
        raise SchedulerError(f'--scheduler {text!r}: expected "local" or tcp://HOST:PORT (port 1-65535)')
    return text


@contextmanager
def dask_client(scheduler: str, workers: int) -> Iterator[Any]:
    """A ``distributed.Client`` on a LocalCluster (``'local'``) or on the scheduler at an address."""
    try:
        # lazy: distributed (~590 modules) only with --scheduler
        from distributed import Client, LocalCluster
    except ImportError as error:   # pragma: no cover - installed by requirements.txt
        raise SchedulerError(f'--scheduler needs the "distributed" package: {error}') from None
    cluster = None
    try:
        if scheduler == 'local':
            cluster = LocalCluster(n_workers=max(1, int(workers)), threads_per_worker=1, processes=True,
                                   host='127.0.0.1', dashboard_address='127.0.0.1:0')
            client = Client(cluster)
        else:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError) as error:
        if cluster is not None:
            cluster.close()
        raise SchedulerError(f'--scheduler {scheduler}: cannot connect: {error}') from None
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _single_threaded(fn: Callable[..., T], *args: Any) -> T:
    """Run ``fn`` on a worker with one numba thread: the workers share the cores."""
    try:
        # lazy: numba only on a cluster worker
        import numba
        numba.set_num_threads(1)
    except (ImportError, ValueError):   # numba absent, or its thread count fixed: run as is
        pass
    return fn(*args)


def map_on_cluster(client: Any, fn: Callable[..., T], tasks: Sequence[Any], *,
                   on_result: Callable[[int, T], None], label: Callable[[int], str],
                   stream: Optional[TextIO] = None, progress_lines: bool = True) -> None:
    """``fn(task)`` for every task on the cluster; ``on_result(index, result)`` as each
    finishes (in completion order), with a progress line per task on ``stream`` (stderr)
    unless ``progress_lines`` is False (the caller reports progress itself)."""
    # lazy: distributed (~590 modules) only with --scheduler
    from distributed import as_completed
    out = stream if stream is not None else sys.stderr
    started = time.perf_counter()
    futures = {client.submit(_single_threaded, fn, task, pure=False): i for i, task in enumerate(tasks)}
    done = 0
    for future in as_completed(list(futures)):
        index = futures[future]
        on_result(index, future.result())
        done += 1
        if not progress_lines:
            continue
        out.write(f'[{done}/{len(futures)}] {label(index)} done, {time.perf_counter() - started:.1f} s\n')
        out.flush()


def seed_slices(seeds: Sequence[int], slice_runs: int = SLICE_RUNS) -> List[List[int]]:
    """Consecutive slices of ``seeds`` of at most ``slice_runs`` (the last may be shorter)."""
    if slice_runs < 1:
        raise ValueError(f'slice_runs must be >= 1, got {slice_runs}')
    seeds = [int(s) for s in seeds]
    return [seeds[i:i + slice_runs] for i in range(0, len(seeds), slice_runs)]


def _simulate_slice(task: Any) -> List[Any]:
    config, sea, seeds, base_motions = task
    # lazy: numba loads on the worker that simulates, not in the client
    from rescue_craft_sim.craft.simulation import simulate_ensemble
    return simulate_ensemble(config, sea, seeds, base_motions=base_motions)


def cluster_ensemble(client: Any, slice_runs: int = SLICE_RUNS,
                     stream: Optional[TextIO] = None) -> Callable[..., List[Any]]:
    """A stand-in for :func:`rescue_craft_sim.craft.simulation.simulate_ensemble` that runs the
    seeds in slices on the cluster and returns the peaks in seed order."""
    def simulate(config: LaunchConfig, sea: SeaState, seeds: Sequence[int], *,
                 base_motions: Optional[Sequence[Any]] = None) -> List[Any]:
        slices = seed_slices(seeds, slice_runs)
        tasks, first = [], 0
        for part in slices:
            motions = None if base_motions is None else list(base_motions[first:first + len(part)])
            tasks.append((config, sea, part, motions))
            first += len(part)
        results: List[Optional[List[Any]]] = [None] * len(tasks)

        def keep(index: int, peaks: List[Any]) -> None:
            results[index] = peaks

        map_on_cluster(client, _simulate_slice, tasks, on_result=keep, stream=stream,
                       label=lambda i: f'seeds {slices[i][0]}-{slices[i][-1]}')
        return [peak for part in results for peak in (part or [])]
    return simulate
