"""Tasks run by a few spawned processes that end with the process that started them (the paper's figures:
:func:`exudyn_coupler.paper.figures.draw_paper_figures` with ``workers`` > 1).

:class:`Processes` starts them at once, so that their interpreters and imports are ready while the caller
does other work (a reproduction writes its table meanwhile); :func:`run_in_processes` starts and uses them
in one go.
"""

from __future__ import annotations

import time
from typing import Callable, Sequence

__all__ = ["Processes", "run_in_processes"]


class Processes:
    """``n`` spawned processes, started now; each imports the modules ``warm`` before its first task.

    A context manager (closing waits for the running tasks).  A process that cannot start (a script without a
    ``__main__`` guard) shows as BrokenProcessPool from :meth:`run`.
    """

    def __init__(self, n: int, warm: Sequence[str] = ()):
        import multiprocessing
        import os
        from concurrent.futures import ProcessPoolExecutor

        self.n = n
        self.pool = ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"),
                                        initializer=_start, initargs=(os.getpid(), tuple(warm)))
        self._ready = [self.pool.submit(_ready) for _ in range(n)]     # the pool spawns a process per waiting task

    def run(self, fn: Callable, tasks: Sequence[tuple]) -> list:
        """``fn(*task)`` for every task; the results in the order of ``tasks``.

        ``fn`` must be a module-level function (it is pickled by reference).  On any exception the queued tasks
        are cancelled, and the running ones end before it is raised.
        """
        try:
            futures = [self.pool.submit(fn, *task) for task in tasks]
            return [f.result() for f in futures]
        except Exception:
            self.pool.shutdown(wait=True, cancel_futures=True)    # the other tasks end before the caller goes on
            raise                                                 # (and releases the folder they write into)
        except BaseException:
            self.pool.shutdown(wait=False, cancel_futures=True)   # Ctrl-C, SIGTERM: the processes watch this one
            raise

    def close(self) -> None:
        self.pool.shutdown(wait=True, cancel_futures=True)

    def __enter__(self) -> "Processes":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def run_in_processes(fn: Callable, tasks: Sequence[tuple], n: int) -> list:
    """``fn(*task)`` for every task in ``n`` spawned processes (:meth:`Processes.run`), started for them."""
    with Processes(n) as processes:
        return processes.run(fn, tasks)


def _ready() -> None:
    """The first task of each process: nothing (its start and its imports are the point)."""


def _start(parent: int, warm: tuple) -> None:
    """In a worker process: watch the parent, then import the modules its tasks will need."""
    import importlib

    _watch_parent(parent)
    for name in warm:
        importlib.import_module(name)


def _watch_parent(parent: int) -> None:
    """In a worker process: end when the process that started it is gone (killed with SIGTERM or SIGKILL)."""
    import os
    import threading

    def watch():
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()
