"""CLI commands of the paper reproduction: ``reproduce`` and ``animate``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .. import api
from ..errors import Interrupted, ResultFileError
from ..figures.saving import check_formats
from .registry import command

__all__: list[str] = []


def _formats(text: str) -> tuple:
    try:
        return check_formats(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _reproduce_args(p):
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--quick", action="store_true",
                   help="fewer cycles (1 at 5 Hz, 0.35 at 0.5 Hz), 0.2 ms sampling and PNG figures only: about 10-15 s "
                        "on 2 cores once the contact kernels are compiled (the first run compiles them)")
    p.add_argument("--workers", type=int, default=None, help="parallel processes (default: all CPUs)")
    p.add_argument("--case", action="append", default=[], metavar="COUPLING_MODEL_FHZ",
                   help="run only these cases, e.g. passenger_detailed_f5 (repeatable)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY.PATH=VALUE",
                   help="override applied to every case (repeatable)")
    p.add_argument("--figure-formats", type=_formats, default=None, metavar="FMT[,FMT]",
                   help="formats of the figures, some of png, pdf, svg (default: png for --quick, png,pdf otherwise)")
    p.add_argument("--paper-contact-law", action=argparse.BooleanOptionalAction, default=True,
                   help="also run the detailed cases with the paper's contact model (impact law, static/dynamic "
                        "friction) and show its values in the table where they differ (default: yes)")


@command("reproduce", "run the paper's eight cases in parallel; Figs 12-20, table.md/csv", args=_reproduce_args)
def _reproduce(args) -> int:
    try:
        res = api.reproduce(args.out, quick=args.quick, workers=args.workers, overrides=args.overrides,
                            cases=args.case or None, progress=True, paper_contact_law=args.paper_contact_law,
                            figure_formats=args.figure_formats)
    except Interrupted as exc:
        print(f"\ninterrupted: {exc}; completed cases are kept in {args.out}; run the same command again to resume",
              file=sys.stderr)
        return 128 + exc.signum
    out = Path(args.out)
    print(f"reproduction {'completed' if res.completed else 'finished with failures'} in {res.wall_time_s:.0f} s")
    print(f"  figures: {out / 'figures'} ({len(res.figures)} files)")
    print(f"  table:   {out / 'table.md'}, {out / 'table.csv'}")
    for key, s in sorted(res.status.items()):
        if s["status"] != "completed":
            print(f"  {s['status'].upper()} {key}: {s.get('error')}", file=sys.stderr)
    return 0 if res.completed else 3


def _animate_args(p):
    p.add_argument("result_dir", help="directory of one run (exudyn-coupler run, or one case of reproduce)")
    p.add_argument("--out", default=None, help="GIF or MP4 file (default RESULT_DIR/animation.gif)")
    p.add_argument("--t-start", type=float, default=0.0, help="start of the window [s]")
    p.add_argument("--t-end", type=float, default=None, help="end of the window [s]")
    p.add_argument("--frames", type=int, default=200)
    p.add_argument("--fps", type=int, default=25)
    p.add_argument("--magnify", type=float, default=10.0, help="factor on the body displacements (default 10)")


@command("animate", "render the coupler heads and knuckles in top view over time, contact forces as arrows",
         args=_animate_args)
def _animate(args) -> int:
    try:
        path = api.animate(args.result_dir, args.out, fps=args.fps, t_start=args.t_start, t_end=args.t_end,
                           frames=args.frames, magnify=args.magnify)
    except (ValueError, ResultFileError) as exc:       # argument checks of animate_result, unreadable results
        print(f"animate: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {path}")
    return 0
