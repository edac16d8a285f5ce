"""The examples of the user guide (docs/user_guide.rst) and the README run as written.

A code block is marked by the comment just before it: in reST ``.. testable`` or
``.. testable: table`` before a ``.. code-block::``, in Markdown ``<!-- testable -->`` or
``<!-- testable: table -->`` before a fence. The marked Python blocks of a document run in one
namespace, in document order (a later block may use an earlier one's names); ``table`` marks
the blocks that build a ground strip table (the examples keep it to a tiny band range: one
table of ~10-15 s cold on 2 cores, read from the test cache afterwards), so that a failure
says whether the cheap examples or the pass-by ones broke. A marked TOML block must load as a
scenario and build; the one marked ``default-scenario`` must be
:func:`railvib.default_scenario`. A text block marked ``output`` must be exactly what the
Python block before it prints (this keeps the document true to the code; it checks no
physics). Every Python block of the guide must be marked, so that no
example escapes these tests, and every ``$ railvib ...`` line of a console block must be
accepted by the command's argument parser.
"""

from __future__ import annotations

import contextlib
import io
import re
import shlex
import tomllib
from pathlib import Path
from typing import NamedTuple

import pytest

import railvib
from railvib.cli import build_parser

ROOT = Path(__file__).resolve().parents[2]
GUIDE = ROOT / "docs" / "user_guide.rst"
README = ROOT / "README.md"


class Block(NamedTuple):
    document: str
    line: int          # 1-based line of the block's first code line
    language: str
    mark: str | None   # None (unmarked), "" (testable), or what follows "testable:"
    code: str


_RST_MARK = re.compile(r"^\.\. testable(?::\s*(\S+))?\s*$")
_RST_BLOCK = re.compile(r"^(\s*)\.\. code-block::\s*(\S+)\s*$")
_MD_MARK = re.compile(r"^<!--\s*testable(?::\s*(\S+))?\s*-->\s*$")
_MD_FENCE = re.compile(r"^```(\w*)\s*$")


def _previous_nonblank(lines, index):
    for j in range(index - 1, -1, -1):
        if lines[j].strip():
            return lines[j]
    return ""


def rst_blocks(path: Path) -> list[Block]:
    """Every ``.. code-block::`` of a reST file with its language, mark and dedented code."""
    lines = path.read_text(encoding="utf-8").splitlines()
    blocks = []
    for i, line in enumerate(lines):
        match = _RST_BLOCK.match(line)
        if not match:
            continue
        indent = len(match.group(1))
        mark = _RST_MARK.match(_previous_nonblank(lines, i).strip())
        body, j = [], i + 1
        while j < len(lines) and (not lines[j].strip() or
                                  len(lines[j]) - len(lines[j].lstrip()) > indent):
            body.append(lines[j])
            j += 1
        while body and not body[-1].strip():
            body.pop()
        while body and not body[0].strip():
            body.pop(0)
        code_indent = min(len(b) - len(b.lstrip()) for b in body if b.strip())
        code = "\n".join(b[code_indent:] for b in body) + "\n"
        first = i + 2 + next(k for k, b in enumerate(lines[i + 1:]) if b.strip())
        blocks.append(Block(path.name, first, match.group(2),
                            None if mark is None else (mark.group(1) or ""), code))
    return blocks


def markdown_blocks(path: Path) -> list[Block]:
    """Every fenced block of a Markdown file with its language and mark."""
    lines = path.read_text(encoding="utf-8").splitlines()
    blocks, i = [], 0
    while i < len(lines):
        match = _MD_FENCE.match(lines[i])
        if not match:
            i += 1
            continue
        end = next(j for j in range(i + 1, len(lines)) if lines[j].startswith("```"))
        mark = _MD_MARK.match(_previous_nonblank(lines, i).strip())
        blocks.append(Block(path.name, i + 2, match.group(1) or "text",
                            None if mark is None else (mark.group(1) or ""),
                            "\n".join(lines[i + 1:end]) + "\n"))
        i = end + 1
    return blocks


GUIDE_BLOCKS = rst_blocks(GUIDE)
README_BLOCKS = markdown_blocks(README)


def _python_blocks(blocks, *, with_table: bool) -> list[Block]:
    marks = ("", "table") if with_table else ("",)
    return [b for b in blocks if b.language == "python" and b.mark in marks]


def _shown_output(block: Block, document: list[Block]) -> str | None:
    """The text block marked ``output`` right after ``block`` in its document, if any."""
    following = document.index(block) + 1
    if following < len(document) and document[following].mark == "output":
        return document[following].code
    return None


def _run_blocks(blocks: list[Block], document: list[Block]) -> None:
    assert blocks, "no marked Python example found (is the mark syntax still recognised?)"
    namespace: dict = {"__name__": "__user_guide__"}
    for block in blocks:
        # line numbers of a traceback point into the document
        code = compile("\n" * (block.line - 1) + block.code, str(block.document), "exec")
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            exec(code, namespace)
        shown = _shown_output(block, document)
        if shown is not None:
            assert printed.getvalue() == shown, (
                f"{block.document}:{block.line}: the output shown differs from the output")


def test_every_output_shown_follows_a_python_example():
    shown = 0
    for document in (GUIDE_BLOCKS, README_BLOCKS):
        for i, block in enumerate(document):
            if block.mark == "output":
                shown += 1
                assert i > 0 and document[i - 1].language == "python" and \
                    document[i - 1].mark in ("", "table"), f"{block.document}:{block.line}"
    assert shown, "no output block found (is the mark syntax still recognised?)"


def test_every_python_example_of_the_guide_is_marked_for_testing():
    python = [b for b in GUIDE_BLOCKS if b.language == "python"]
    assert python, "the guide has no Python example (is the block syntax still recognised?)"
    unmarked = [f"{b.document}:{b.line}" for b in python if b.mark not in ("", "table")]
    assert not unmarked, f"Python examples without a '.. testable' mark: {unmarked}"
    assert any(b.mark == "" for b in python), "no Python example runs in the fast suite"


def test_the_python_examples_of_the_guide_without_a_ground_table_run():
    _run_blocks(_python_blocks(GUIDE_BLOCKS, with_table=False), GUIDE_BLOCKS)


def test_all_python_examples_of_the_guide_run():
    """With the ones that build a ground strip table and compute small pass-bys."""
    _run_blocks(_python_blocks(GUIDE_BLOCKS, with_table=True), GUIDE_BLOCKS)


def test_the_python_examples_of_the_readme_without_a_ground_table_run():
    _run_blocks(_python_blocks(README_BLOCKS, with_table=False), README_BLOCKS)


def test_all_python_examples_of_the_readme_run():
    _run_blocks(_python_blocks(README_BLOCKS, with_table=True), README_BLOCKS)


def _toml_blocks(mark: str) -> list[Block]:
    return [b for b in GUIDE_BLOCKS + README_BLOCKS if b.language == "toml" and b.mark == mark]


@pytest.mark.parametrize("block", _toml_blocks(""), ids=lambda b: f"{b.document}:{b.line}")
def test_the_marked_scenario_files_load_and_build(block):
    scenario = railvib.load_scenario(tomllib.loads(block.code), source=block.document)
    system = railvib.build(scenario)
    assert system.track is not None and system.train is not None
    assert system.unevenness is not None


def test_the_guide_shows_the_default_scenario_in_full():
    (block,) = _toml_blocks("default-scenario")
    shown = railvib.load_scenario(tomllib.loads(block.code))
    assert shown.to_dict() == railvib.default_scenario().to_dict()


def _railvib_commands() -> list[tuple[str, str]]:
    commands = []
    for block in GUIDE_BLOCKS + README_BLOCKS:
        if block.language not in ("console", "text", "sh", "bash"):
            continue
        lines = block.code.splitlines()
        # with prompts, only the prompted lines are commands (the others are their output)
        prompted = any(line.strip().startswith("$ ") for line in lines)
        for offset, line in enumerate(lines):
            text = line.strip()
            if prompted:
                if not text.startswith("$ "):
                    continue
                text = text[2:]
            text = re.sub(r"^(?:[A-Z_]+=\S*\s+)+", "", text)   # environment settings
            if not text.startswith("railvib "):
                continue
            text = text.split("#", 1)[0].strip()     # a trailing comment explains the command
            commands.append((f"{block.document}:{block.line + offset}", text))
    return commands


def test_the_documents_show_railvib_commands():
    places = {where.split(":")[0] for where, _ in _railvib_commands()}
    assert places == {GUIDE.name, README.name}


@pytest.mark.parametrize("where, command", _railvib_commands(),
                         ids=[where for where, _ in _railvib_commands()])
def test_the_railvib_commands_shown_are_accepted(where, command):
    """Parsing only (nothing runs): every option a document shows exists and takes its value."""
    arguments = shlex.split(command)[1:]
    if "--help" in arguments or "--version" in arguments:
        return                       # argparse exits on these; their existence is in test_cli
    try:
        build_parser().parse_args(arguments)
    except SystemExit as exit_:
        pytest.fail(f"{where}: `{command}` is rejected by the parser (exit {exit_.code})")


def _subcommand_options() -> list[tuple[str, str]]:
    import argparse

    parser = build_parser()
    (commands,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    options = []
    for name, sub in commands.choices.items():
        for action in sub._actions:
            long = [s for s in action.option_strings if s.startswith("--") and s != "--help"]
            options += [(name, s) for s in long]
    return options


@pytest.mark.parametrize("command, option", _subcommand_options(),
                         ids=[f"{c} {o}" for c, o in _subcommand_options()])
def test_the_guide_explains_every_option(command, option):
    """An option added to the command line without a word in the user guide fails here."""
    mentioned = re.search(rf"(?<![\w-]){re.escape(option)}(?![\w-])",
                          GUIDE.read_text(encoding="utf-8"))
    assert mentioned, f"railvib {command} {option} is not described in {GUIDE.name}"
