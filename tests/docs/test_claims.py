"""tests/docs (room: docs): claims of the docs that are about the project itself, checked
against it (issue 27's rows that no example can show):

- benchmark figures come from one place: each `<!-- figures: NAME -->` block of BENCHMARKS.md
  sits in the newest dated section that measures it, every number in it is that section's,
  and every copy in README.md and docs/*.md is the same text; no other timing is quoted;
- BENCHMARKS.md's Targets start with the status of that newest run;
- the test tables of docs/testing.md and docs/python.md name every test file;
- counts the docs give of the tree (the fuzz seed corpus) are the tree's.
"""
from __future__ import annotations

import os
import re
import subprocess

import pytest

from conftest import CLI, DOCUMENTS, SOURCE_DIR, rel

BENCHMARKS = SOURCE_DIR / "BENCHMARKS.md"
BLOCK = re.compile(r"<!-- figures: (?P<name>[a-z-]+) -->\n(?P<text>.*?)\n<!-- end figures -->", re.S)
# What a section must mention to have measured a block's figures.
MEASURES = {"solve": "panda_wrench", "simulate": "simulate/"}
DATED = re.compile(r"\(\D*(?P<day>\d{1,2}) (?P<month>[A-Z][a-z]{2}) (?P<year>20\d\d)(?:\s+(?P<time>\d\d:\d\d))?")
NUMBER = re.compile(r"\d+(?:[.,:]\d+)*")


def _sections(text: str):
    """(heading, start offset, end offset) of every `## ` section."""
    marks = [m for m in re.finditer(r"^## (.*)$", text, re.M)]
    return [(m.group(1), m.start(), marks[i + 1].start() if i + 1 < len(marks) else len(text))
            for i, m in enumerate(marks)]


def _fail(problems, header):
    if problems:
        pytest.fail(header + ":\n" + "\n".join(f"  - {p}" for p in problems), pytrace=False)


def _sources():
    """name -> (text, section heading, section text without the block) of BENCHMARKS.md."""
    text = BENCHMARKS.read_text(encoding="utf-8")
    out, problems = {}, []
    sections = _sections(text)
    for m in BLOCK.finditer(text):
        heading, start, end = next(s for s in sections if s[1] <= m.start() < s[2])
        if not DATED.search(heading):
            continue                                   # a copy in a topic section
        if m.group("name") in out:
            problems.append(f"BENCHMARKS.md: two dated sections hold `figures: {m.group('name')}`")
        out[m.group("name")] = (m.group("text"), heading, text[start:m.start()] + text[m.end():end])
    return out, problems, sections, text


def test_benchmark_figures_come_from_the_newest_run():
    sources, problems, sections, text = _sources()
    for name, keyword in MEASURES.items():
        if name not in sources:
            problems.append(f"BENCHMARKS.md has no `<!-- figures: {name} -->` block in a dated section")
            continue
        block, heading, section = sources[name]
        newest = next((h for h, a, b in sections if DATED.search(h) and keyword in text[a:b]), None)
        if heading != newest:
            problems.append(f"the `{name}` figures are in BENCHMARKS.md's section \"{heading}\", but the newest run "
                            f"that measures them is \"{newest}\": write the block there from that run, and copy it")
        tokens = set(NUMBER.findall(section))
        missing = [n for n in NUMBER.findall(block) if n not in tokens]
        if missing:
            problems.append(f"the `{name}` figures quote {', '.join(missing)}, which their section \"{heading}\" "
                            "does not have: every figure must be that run's")
        if "EPYC" not in block or not re.search(r"\d{1,2} [A-Z][a-z]{2} 20\d\d", block):
            problems.append(f"the `{name}` figures must state the machine and the date")
    _fail(problems, "BENCHMARKS.md's figures")


@pytest.mark.parametrize("document", [SOURCE_DIR / "README.md", *DOCUMENTS[1:], BENCHMARKS], ids=rel)
def test_quoted_figures_are_copies(document):
    sources, _, _, _ = _sources()
    text = document.read_text(encoding="utf-8")
    problems = []
    for m in BLOCK.finditer(text):
        name = m.group("name")
        if name not in sources:
            problems.append(f"`figures: {name}` is no block of BENCHMARKS.md")
        elif m.group("text") != sources[name][0]:
            line = text[:m.start()].count("\n") + 1
            problems.append(f"{rel(document)}:{line}: the `{name}` figures differ from BENCHMARKS.md's: copy them "
                            "from there (the block between `<!-- figures: NAME -->` and `<!-- end figures -->`)")
    if document != BENCHMARKS:
        # A paragraph that records a run with its date (testing.md's results) is a record, not a quote.
        for paragraph in re.split(r"\n\s*\n", BLOCK.sub("", text)):
            if re.search(r"\b\d{1,2} [A-Z][a-z]{2} 20\d\d\b|\b20\d\d-\d\d-\d\d\b", paragraph):
                continue
            for line in paragraph.split("\n"):
                if re.search(r"\b\d[\d.,]* (?:us|ns)\b(?! target)|real-time factor of \d", line):
                    problems.append(f"{rel(document)}: a timing outside a figures block and without a date "
                                    f"({line.strip()[:70]!r}): quote BENCHMARKS.md's `<!-- figures: NAME -->` block, "
                                    "or say when and where it was measured")
    _fail(problems, f"{rel(document)}'s benchmark figures")


def test_the_readme_and_the_simulation_page_quote_the_figures():
    wanted = {SOURCE_DIR / "README.md": "solve", SOURCE_DIR / "docs" / "simulation.md": "simulate",
              BENCHMARKS: "simulate"}
    problems = [f"{rel(path)} has no `<!-- figures: {name} -->` block" for path, name in wanted.items()
                if f"<!-- figures: {name} -->" not in path.read_text(encoding="utf-8")]
    _fail(problems, "the pages that quote benchmark figures")


def test_the_targets_start_with_the_newest_run():
    sources, _, sections, text = _sources()
    heading = sources["solve"][1]
    m = DATED.search(heading)
    targets = next(text[a:b] for h, a, b in sections if h.startswith("Targets"))
    first = re.search(r"^Status after .*$", targets, re.M)
    stamp = f"{int(m.group('day'))} {m.group('month')} {m.group('time')}"
    problems = []
    if not first or stamp not in first.group(0):
        problems.append(f"BENCHMARKS.md's Targets must start with the status of the newest run ({stamp}, "
                        f"\"{heading}\"); it starts with {first.group(0) if first else 'no status'!r}")
    simulation = next(text[a:b] for h, a, b in sections if h.startswith("Simulation"))
    if "still to be made" in simulation or "<!-- figures: simulate -->" not in simulation:
        problems.append("BENCHMARKS.md's Simulation section must quote the newest run (the `figures: simulate` block)")
    _fail(problems, "BENCHMARKS.md's Targets and Simulation sections")


def test_the_test_tables_name_every_test_file():
    """docs/testing.md's table names every test file of tests/ (a row may name several with a
    `*`), docs/python.md's Tests table every file of tests/python."""
    problems = []
    testing = (SOURCE_DIR / "docs" / "testing.md").read_text(encoding="utf-8")
    rows = [line.split("|")[1] for line in testing.split("\n") if line.startswith("| `")]
    named = [name for row in rows for name in re.findall(r"`([^`]+)`", row)]
    files = sorted(str(p.relative_to(SOURCE_DIR / "tests")) for pattern in
                   ("test_*.cpp", "paper/test_*.cpp", "python/test_*.py", "docs/test_*.py", "*.cmake")
                   for p in (SOURCE_DIR / "tests").glob(pattern))
    for file in files:
        if not any(file == n or (("*" in n) and re.fullmatch(re.escape(n).replace(r"\*", r"[^/]*"), file))
                   for n in named):
            problems.append(f"docs/testing.md's table \"What the suite checks\" has no row for tests/{file}")
    python = (SOURCE_DIR / "docs" / "python.md").read_text(encoding="utf-8")
    tests = python[python.index("\n## Tests\n"):]
    listed = set(re.findall(r"^\| `(test_\w+\.py)`", tests, re.M))
    for file in sorted(p.name for p in (SOURCE_DIR / "tests" / "python").glob("test_*.py")):
        if file not in listed:
            problems.append(f"docs/python.md's Tests table has no row for tests/python/{file}")
    for file in sorted(listed - {p.name for p in (SOURCE_DIR / "tests" / "python").glob("test_*.py")}):
        problems.append(f"docs/python.md's Tests table names tests/python/{file}, which does not exist")
    _fail(problems, "the tables of the test files")


def test_the_seed_corpus_counts_are_the_trees():
    testing = (SOURCE_DIR / "docs" / "testing.md").read_text(encoding="utf-8")
    problems = []
    for folder, ext in (("scenario", "yaml"), ("urdf", "urdf")):
        m = re.search(rf"`tests/fuzz/{folder}/\*\.{ext}` \((\d+) files", testing)
        count = len(list((SOURCE_DIR / "tests" / "fuzz" / folder).glob(f"*.{ext}")))
        if not m:
            problems.append(f"docs/testing.md does not say how many files tests/fuzz/{folder}/ holds "
                            f"(`tests/fuzz/{folder}/*.{ext}` (N files: ...)")
        elif int(m.group(1)) != count:
            problems.append(f"docs/testing.md says tests/fuzz/{folder}/ holds {m.group(1)} files; it holds {count}")
    _fail(problems, "docs/testing.md's seed corpus")


@pytest.mark.parametrize("document", [*DOCUMENTS, BENCHMARKS], ids=rel)
def test_no_doc_counts_the_suites_tests(document):
    """A count of the suite's tests is stale with the next test: the docs say what passed."""
    problems = []
    for number, line in enumerate(document.read_text(encoding="utf-8").split("\n"), start=1):
        m = re.search(r"\b\d+/\d+ tests passed|whole binary \d+|\b\d{3,} tests\b", line)
        if m:
            problems.append(f"{rel(document)}:{number}: {m.group(0)!r}: say that every test passed, not how many")
    _fail(problems, "counts of the tests")


@pytest.mark.parametrize("document", [*DOCUMENTS, BENCHMARKS], ids=rel)
def test_no_table_is_split_by_a_blank_line(document):
    """A row after a blank line under a table renders as text, outside the table (issue 27,
    row 10: scenario-format.md's `simulation` key)."""
    lines = document.read_text(encoding="utf-8").split("\n")
    problems = []
    fence = False
    for i, line in enumerate(lines):
        if re.match(r"^ {0,3}(```|~~~)", line):
            fence = not fence
        if fence or i < 2 or not line.startswith("|") or lines[i - 1].strip() or not lines[i - 2].startswith("|"):
            continue
        if not (i + 1 < len(lines) and re.match(r"^\|\s*:?-{3,}", lines[i + 1])):
            problems.append(f"{rel(document)}:{i + 1}: a table row after a blank line, outside its table: "
                            "remove the blank line above it")
    _fail(problems, "tables split by a blank line")


def test_sweep_memory_stays_flat_in_the_number_of_poses(tmp_path):
    """analysis.md: the rows go out through a bounded window, so 40,000 poses need no more memory
    than 5,000 (had the rows been kept, 35,000 more rows of Case II would add megabytes)."""
    peaks = {}
    for samples in (5000, 40000):
        child = subprocess.Popen([str(CLI), "sweep", "examples/scenarios/paper_case2.yaml", "--samples", str(samples),
                                  "--threads", "2", "--output", str(tmp_path / "rows.csv")], cwd=SOURCE_DIR)
        _, status, usage = os.wait4(child.pid, 0)
        assert status == 0
        peaks[samples] = usage.ru_maxrss  # kB
        assert sum(1 for _ in open(tmp_path / "rows.csv")) == samples + 1
    assert peaks[40000] <= peaks[5000] + 1024, f"peak resident kB by sample count: {peaks}"


def test_the_examples_list_says_what_the_scripts_do():
    """docs/python.md's list of examples/python: every script listed, and every number an entry
    gives (poses, grid sizes, chunks) is in the script (row 22: 20 000 poses, 2 000 checked)."""
    python = (SOURCE_DIR / "docs" / "python.md").read_text(encoding="utf-8")
    examples = python[python.index("\n## Examples\n"):python.index("\n## Tests\n")]
    entries = dict(re.findall(r"^- `(\d\d_\w+\.py)[^`]*`: (.*?)(?=^- `|\Z)", examples, re.M | re.S))
    problems = []
    scripts = sorted(p.name for p in (SOURCE_DIR / "examples" / "python").glob("*.py"))
    for script in scripts:
        if script not in entries:
            problems.append(f"docs/python.md's Examples list has no entry for examples/python/{script}")
            continue
        source = (SOURCE_DIR / "examples" / "python" / script).read_text(encoding="utf-8").replace("_", "")
        for number in re.findall(r"\b\d{1,3}(?: \d{3})+\b|\b\d{3,}\b", re.sub(r"`[^`]*\.py[^`]*`", "", entries[script])):
            if number.replace(" ", "") not in source:
                problems.append(f"docs/python.md: the entry of {script} says {number!r}, which the script does not have")
    for script in sorted(set(entries) - set(scripts)):
        problems.append(f"docs/python.md lists {script}, which examples/python does not have")
    _fail(problems, "docs/python.md's list of examples")
