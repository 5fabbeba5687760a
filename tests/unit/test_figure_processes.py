"""The drawing processes of the paper's figures: when one task fails, the others end before the caller goes on."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from exudyn_coupler.paper.figure_processes import run_in_processes


def _task(kind: str, folder: str) -> str:
    if kind == "fail":
        raise RuntimeError("this figure broke")
    time.sleep(1.0)                                   # still drawing when the other task fails
    (Path(folder) / "done").write_text("written whole")
    return kind


def test_a_failing_task_lets_the_others_finish_before_it_is_raised(tmp_path):
    with pytest.raises(RuntimeError, match="this figure broke"):
        run_in_processes(_task, [("fail", str(tmp_path)), ("slow", str(tmp_path))], 2)
    # the caller (a reproduction) releases the folder next: nothing may still be writing into it
    assert (tmp_path / "done").read_text() == "written whole"


def test_the_results_come_in_the_order_of_the_tasks(tmp_path):
    assert run_in_processes(_task, [("a", str(tmp_path)), ("b", str(tmp_path))], 2) == ["a", "b"]


def _imported(name: str) -> bool:
    import sys

    return name in sys.modules


def test_processes_start_at_once_and_import_their_modules_before_the_first_task():
    from exudyn_coupler.paper.figure_processes import Processes

    with Processes(2, warm=("exudyn_coupler.figures.lines",)) as processes:
        assert len(processes._ready) == 2                         # one start task per process, submitted now
        assert processes.run(_imported, [("exudyn_coupler.figures.lines",), ("exudyn_coupler.paper.figures",)]) \
            == [True, False]
