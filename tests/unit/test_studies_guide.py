"""The examples of the studies guide (docs/guide/studies.rst) run as written.

The marked Python blocks run in order in one namespace, as the user guide's do
(test_user_guide_examples.py), with ``System.passby`` replaced by the synthetic stand-in of
sweep_stand_in.py and ``System.prepare`` (the strip table the real pass-bys would read: one
full-range table per ground of the example, ~13 s each) by a check of its arguments: they
check that the documented calls, names and printed messages are railvib's, not the physics
(which test_sweep.py checks, with its tables).
"""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest

from railvib.system import System
from sweep_stand_in import synthetic_result
from test_user_guide_examples import _run_blocks, rst_blocks

PAGE = Path(__file__).resolve().parents[2] / "docs" / "guide" / "studies.rst"
BLOCKS = rst_blocks(PAGE)


def test_every_python_example_of_the_page_is_marked():
    python = [b for b in BLOCKS if b.language == "python"]
    marked = [b for b in python if b.mark == ""]
    assert marked, "no marked example (is the mark syntax still recognised?)"
    # the cluster example needs a SLURM cluster: it is the one unmarked block
    unmarked = [b for b in python if b.mark is None]
    assert len(unmarked) == 1 and "SLURMCluster" in unmarked[0].code


def test_the_examples_run_and_print_what_the_page_shows(monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)              # an example writes study.nc
    monkeypatch.setattr(System, "passby",
                        lambda self, *args, **kwargs: synthetic_result(self.scenario))
    signature = inspect.signature(System.prepare)

    def prepare(self, *args, **kwargs):      # called as the real one takes it, builds nothing
        signature.bind(self, *args, **kwargs)

    monkeypatch.setattr(System, "prepare", prepare)
    _run_blocks([b for b in BLOCKS if b.language == "python" and b.mark == ""], BLOCKS)
    assert (tmp_path / "study.nc").exists()


@pytest.mark.parametrize("line", [b for b in BLOCKS if b.language == "console"][0]
                         .code.splitlines())
def test_the_commands_shown_parse(line):
    from railvib.cli import build_parser

    import shlex

    build_parser().parse_args(shlex.split(line.removeprefix("$ "))[1:])
