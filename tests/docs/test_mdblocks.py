"""tests/docs (room: docs): the runner's own parts (mdblocks.py) on small texts: the fences, the
transcripts, the masks and the rewrite of FTFORCE_UPDATE_DOCS, so that a doc example passes
because it matches, not because the matcher lets everything through."""
from pathlib import Path

import pytest

import mdblocks


def _blocks(tmp_path: Path, text: str):
    page = tmp_path / "page.md"
    page.write_text(text)
    return mdblocks.blocks(page)


def test_fences_languages_lines_and_the_not_run_marker(tmp_path):
    found = _blocks(tmp_path, "text\n```console\n$ ftforce --version\nftforce 1\n```\n\n````sh\n"
                              "# not run by the tests: needs root\nmake\n```\nstill inside\n````\n~~~python\nx = 1\n")
    assert [(b.lang, b.start, b.closed) for b in found] == [("console", 2, True), ("sh", 7, True), ("python", 13, False)]
    assert found[1].lines == ["# not run by the tests: needs root", "make", "```", "still inside"]
    assert found[0].not_run_reason() is None and found[1].not_run_reason() == "needs root"
    assert _blocks(tmp_path, "```sh\n# not run by the tests:\nls\n```\n")[0].not_run_reason() == ""


def test_a_transcript_is_commands_with_their_output(tmp_path):
    block = _blocks(tmp_path, "```console\n$ printf 'a\\nb\\n'\na\nb\n$ cat <<EOF\n> x\n> EOF\nx\n$ false\n[1]\n```\n")[0]
    cmds = mdblocks.commands(block)
    assert [(c.line, c.command, c.expected, c.expected_line) for c in cmds] == [
        (2, "printf 'a\\nb\\n'", ["a", "b"], 3), (5, "cat <<EOF\nx\nEOF", ["x"], 8), (9, "false", ["[1]"], 10)]
    with pytest.raises(ValueError, match="page.md:2: a console block starts with a `\\$ command` line"):
        mdblocks.commands(_blocks(tmp_path, "```console\noutput first\n$ ls\n```\n")[0])


def test_exact_lines_and_the_exit_status():
    assert mdblocks.output_lines("a \nb\n") == ["a", "b"]
    assert mdblocks.match(["a", "b"], ["a", "b"])
    assert not mdblocks.match(["a", "b"], ["a", "b", "c"])
    assert not mdblocks.match(["a", "c"], ["a", "b"])
    assert mdblocks.match(["err", "[2]"], ["err"], 2)
    assert not mdblocks.match(["err"], ["err"], 2)           # a failing command must show [2]
    assert not mdblocks.match(["err", "[2]"], ["err"], 0)
    assert not mdblocks.match(["..."], ["err"], 3)            # `...` never takes the exit status


def test_the_three_masks():
    assert mdblocks.match(["ftforce [0-9]+\\.[0-9]+ (re)"], ["ftforce 0.1"])
    assert not mdblocks.match(["ftforce [0-9]+ (re)"], ["ftforce 0.1"])          # the whole line
    assert mdblocks.match(["took * s (glob)"], ["took 0.25 s"])
    assert not mdblocks.match(["took ? s (glob)"], ["took 0.25 s"])
    assert mdblocks.match(["a \\* b (glob)"], ["a * b"]) and not mdblocks.match(["a \\* b (glob)"], ["a x b"])
    assert mdblocks.match(["first", "...", "last"], ["first", "1", "2", "last"])
    assert mdblocks.match(["first", "...", "last"], ["first", "last"])
    assert not mdblocks.match(["first", "...", "last"], ["first", "1", "2"])
    assert mdblocks.match(["..."], [])


def test_the_rewrite_keeps_the_masks_that_still_match():
    expected = ["head", "took * s (glob)", "middle", "...", "[2]"]
    actual = ["head", "took 3 s", "x", "y", "new tail"]
    new = mdblocks.updated(expected, actual, 3)
    assert new == ["head", "took * s (glob)", "...", "[3]"]
    assert mdblocks.match(new, actual, 3)
    assert mdblocks.updated(["a", "b", "c"], ["a", "x", "c"]) == ["a", "x", "c"]
    # an output line that would read as a mask is escaped
    assert mdblocks.updated([], ["..."]) == ["\\.\\.\\. (re)"] and mdblocks.match(["\\.\\.\\. (re)"], ["..."])


def test_commands_a_test_must_not_run():
    assert mdblocks.unsafe_commands("make run   # builds\nftforce paper") == ["make"]
    assert mdblocks.unsafe_commands("CC=x sudo apt-get install ./x.deb") == ["sudo"]
    assert mdblocks.unsafe_commands("ftforce paper | head && /usr/bin/cmake --install b") == ["/usr/bin/cmake"]
    assert mdblocks.unsafe_commands("ftforce sweep x.yaml --output make.csv  # make gallery") == []
