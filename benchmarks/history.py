"""Plot the history of railvib's headline benchmarks from the runs kept in benchmarks/results/.

Usage (from the repository root)::

    python benchmarks/history.py [--results benchmarks/results] [--output history.png]

Every ``*.json`` in the results folder is a pytest-benchmark report (``--benchmark-json``) of
one notable commit; ``MACHINES.md`` there describes the machines. The headlines
(:data:`HEADLINES`) are the nominal pass-by cold (a new system, empty cache), at a new speed on
a system that has computed another speed, warm (a new system, the cache of an earlier run) and
the five-speed sweep of ``bench_sweep.py``. Each is plotted against the commits in the order
of their commit time, with the spread (min to max over the rounds, or over the sweep's new
speeds) as error bars, on a log scale, one marker shape per machine; a table of the same
numbers is printed. Only runs on the same machine compare: the machine's name is in the
legend.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

RESULTS = Path(__file__).resolve().parent / "results"


@dataclass(frozen=True)
class Headline:
    """Where a headline number is found in a report: the first of ``sources`` present.

    A source is ``(benchmark name, extra_info key or None)``: ``None`` takes the benchmark's
    timing (median, spread min-max); a key takes a number of its ``extra_info`` (with the
    spread of ``spread_key``'s list, if given).
    """

    label: str
    sources: tuple


HEADLINES = (
    Headline("cold", (("test_passby_cold[nominal]", None),)),
    Headline("new speed", (("test_passby_new_speed[nominal]", None),
                           ("test_sweep_speeds_cold", "new_speed_mean_s"))),
    Headline("warm", (("test_passby_warm[nominal]", None),)),
    Headline("sweep (5 speeds)", (("test_sweep_speeds_cold", None),)),
    Headline("100 speeds after the tables", (("test_sweep_100_speeds_after_the_tables", None),
                                             ("test_passby_100_speeds", None))),
)


@dataclass(frozen=True)
class Run:
    """One report: its commit, when, on which machine, and the benchmarks by name."""

    path: Path
    commit: str
    time: str
    machine: str
    benchmarks: dict


def load_runs(folder: Path) -> list[Run]:
    """The reports of ``folder``, oldest commit first."""
    runs = []
    for path in sorted(Path(folder).glob("*.json")):
        data = json.loads(path.read_text())
        commit = data.get("commit_info", {})
        machine = data.get("machine_info", {})
        runs.append(Run(path=path, commit=str(commit.get("id", "?"))[:10],
                        time=str(commit.get("time") or data.get("datetime", "")),
                        machine=f"{machine.get('node', '?')} ({machine.get('cpu', {}).get('count', '?')} cores)",
                        benchmarks={b["name"]: b for b in data.get("benchmarks", [])}))
    return sorted(runs, key=lambda run: run.time)


def headline_value(run: Run, headline: Headline):
    """``(value, low, high)`` [s] of a headline in a run, or None if it was not measured."""
    for name, key in headline.sources:
        bench = run.benchmarks.get(name)
        if bench is None:
            continue
        if key is None:
            stats = bench["stats"]
            return stats["median"], stats["min"], stats["max"]
        info = bench.get("extra_info", {})
        if key in info:
            spread = info.get("point_seconds", [])[1:] or [info[key]]
            return info[key], min(spread), max(spread)
    return None


def table(runs: Sequence[Run]) -> str:
    """The headlines of every run as text [s]."""
    header = ["commit", "time", "machine"] + [h.label for h in HEADLINES]
    rows = []
    for run in runs:
        cells = []
        for headline in HEADLINES:
            value = headline_value(run, headline)
            cells.append("-" if value is None else f"{value[0]:.2f} ({value[1]:.2f}-{value[2]:.2f})")
        rows.append([run.commit, run.time[:19], run.machine] + cells)
    widths = [max(len(str(r[i])) for r in [header] + rows) for i in range(len(header))]
    return "\n".join("  ".join(str(c).ljust(w) for c, w in zip(row, widths)).rstrip()
                     for row in [header] + rows)


def plot(runs: Sequence[Run], target: Path) -> None:
    """The headlines against the commits [s, log scale]."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    machines = sorted({run.machine for run in runs})
    markers = "osD^v<>"
    fig, ax = plt.subplots(figsize=(9, 5), constrained_layout=True)
    try:
        for h, headline in enumerate(HEADLINES):
            colour = f"C{h}"
            for m, machine in enumerate(machines):
                points = [(i, headline_value(run, headline)) for i, run in enumerate(runs)
                          if run.machine == machine]
                points = [(i, v) for i, v in points if v is not None]
                if not points:
                    continue
                x = [i for i, _ in points]
                y = [v[0] for _, v in points]
                low = [v[0] - v[1] for _, v in points]
                high = [v[2] - v[0] for _, v in points]
                ax.errorbar(x, y, yerr=[low, high], color=colour, marker=markers[m % 7],
                            capsize=3, label=f"{headline.label}, {machine}")
        ax.set_yscale("log")
        ax.set_xticks(range(len(runs)))
        ax.set_xticklabels([f"{run.commit}\n{run.time[:10]}" for run in runs], fontsize=8)
        ax.set_xlabel("Commit (in the order of commit time)")
        ax.set_ylabel("Wall time [s] (median; bars: min-max)")
        ax.set_title("railvib headline benchmarks: nominal pass-by (1-250 Hz, 2 receivers)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize="small")
        fig.savefig(target, dpi=110)
    finally:
        plt.close(fig)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", type=Path, default=RESULTS,
                        help="folder of the pytest-benchmark reports (default: %(default)s)")
    parser.add_argument("--output", type=Path, default=None,
                        help="the plot (default: history.png in the results folder)")
    args = parser.parse_args(argv)
    runs = load_runs(args.results)
    if not runs:
        print(f"history: no benchmark reports (*.json) in {args.results}", file=sys.stderr)
        return 1
    print(table(runs))
    target = args.output or args.results / "history.png"
    plot(runs, target)
    print(f"history: wrote {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
