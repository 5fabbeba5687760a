"""Tasks run by a few spawned processes that end with the process that started them (the paper's figures:
:func:`exudyn_coupler.paper.figures.draw_paper_figures` with ``workers`` > 1)."""

from __future__ import annotations

import time
from typing import Callable, Sequence

__all__ = ["run_in_processes"]


def run_in_processes(fn: Callable, tasks: Sequence[tuple], n: int) -> list:
    """``fn(*task)`` for every task in ``n`` spawned processes; the results in the order of ``tasks``.

    ``fn`` must be a module-level function (it is pickled by reference).  Raises BrokenProcessPool if the
    processes cannot start (a script without a ``__main__`` guard); on any exception the queued tasks are
    cancelled.
    """
    import multiprocessing
    import os
    from concurrent.futures import ProcessPoolExecutor

    pool = ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_watch_parent, initargs=(os.getpid(),))
    try:
        futures = [pool.submit(fn, *task) for task in tasks]
        results = [f.result() for f in futures]
    except Exception:
        pool.shutdown(wait=True, cancel_futures=True)    # the other tasks end before the caller goes on (and
        raise                                            # releases the folder they write into)
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)   # Ctrl-C, SIGTERM: the processes watch this one and end
        raise
    pool.shutdown()
    return results


def _watch_parent(parent: int) -> None:
    """In a worker process: end when the process that started it is gone (killed with SIGTERM or SIGKILL)."""
    import os
    import threading

    def watch():
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()
