"""tests/docs (room: docs): the docs' reference tables against the program itself.

- JSON: every key the program writes (solve, faults, sweep's columns, simulate --summary and
  its series, robots, kinematics, paper; over runs that reach every optional key) is in the
  key table of its object, and every key a table names is written by some run;
- the command line: docs/cli.md has a section per subcommand of `ftforce --help`, whose
  options table names exactly the options of `ftforce CMD --help` (and their choices), and
  no doc names an option a command does not have;
- Python: every public function and class of `ftforce` (and ftforce.plot, ftforce.distributed)
  has an entry in docs/python.md and a stub, and every public member of its classes is named
  in the class's section and in the stub.
How the tables are written: docs/testing.md#reference-tables.
"""
from __future__ import annotations

import functools
import re
import subprocess

import pytest

import reference
from conftest import CLI, DOCUMENTS, SOURCE_DIR, WITH_MUJOCO, rel

SCENARIOS = SOURCE_DIR / "examples" / "scenarios"
CASE2 = (SCENARIOS / "paper_case2.yaml").read_text()


def _report(problems: list[str], header: str) -> None:
    if problems:
        pytest.fail((header + ":\n" if header else "") + "\n".join(f"  - {p}" for p in problems) +
                    "\n(how the reference tables are written and checked: docs/testing.md#reference-tables)",
                    pytrace=False)


# --- JSON: what the program writes ---------------------------------------------------------

def _case2_variant(tmp, name, old, new):
    assert old in CASE2, old
    path = tmp / name
    path.write_text(CASE2.replace(old, new))
    return path


@functools.lru_cache(maxsize=None)
def _observed(kind: str, tmp) -> tuple[dict[str, set[str]], list[str]]:
    """The object paths and keys of every run of a kind, and the runs (for messages)."""
    out: dict[str, set[str]] = {}
    runs: list[list[str]] = []

    def add(args, ok=(0,)):
        runs.append(args)
        reference.observe(reference.run_json(CLI, args, SOURCE_DIR, ok), reference.TOP, out)

    if kind == "solve":
        # every example; a result without an answer (a torque limit the state breaks); a state
        # before the fault without one (the human beyond its limit); the ranking's summary
        no_answer = _case2_variant(tmp, "no_answer.yaml", "  force: [45, 70, 5]\n",
                                   "  force: [45, 70, 5]\n  torque_limit: [100, 3, 100]\n")
        no_state = _case2_variant(tmp, "no_state.yaml", "force: [5, 10, 5]", "force: [5, 10, 25]")
        for scenario in sorted(SCENARIOS.glob("*.yaml")):
            add(["solve", str(scenario.relative_to(SOURCE_DIR)), "--format", "json"], ok=(0, 3))
        for scenario in (no_answer, no_state):
            add(["solve", str(scenario), "--format", "json"], ok=(3,))
            add(["faults", str(scenario), "--format", "json"], ok=(3,))
        add(["faults", "examples/scenarios/paper_case2.yaml", "--up-to", "2", "--format", "json"])
        add(["faults", "examples/scenarios/panda_wrench.yaml", "--format", "json"], ok=(0, 3))
    elif kind == "robots":
        add(["robots", "--format", "json"])
    elif kind == "kinematics":
        add(["kinematics", "--robot", "puma560", "--q", "25,60,10,0,0,0", "--deg", "--format", "json"])
        add(["kinematics", "--robot", "planar3", "--q", "0.1,0.2,0.3", "--frame", "base", "--format", "json"])
        add(["kinematics", "--urdf", "ur-noetic_ur5e.urdf", "--q", "0,-1.2,1.5,0,1.5,0", "--format", "json"])
        add(["kinematics", "--urdf", "robots/ur-noetic_ur5e.urdf", "--base", "base_link", "--tip", "flange",
             "--q", "0,-1.2,1.5,0,1.5,0", "--format", "json"])
    elif kind == "paper":
        add(["paper", "--format", "json"])
        add(["paper", "--format", "json", "--prefer", "human"])
    elif kind in ("simulate", "simulate-series"):
        # the examples, and a weighted wrench task (the moment and weighted keys, a weld hold)
        wrench = tmp / "simulate_wrench.yaml"
        text = (SCENARIOS / "panda_wrench.yaml").read_text()
        anchor = "  joints: [1, 2, 3, 4, 5, 6, 7]\n"
        assert anchor in text, "panda_wrench.yaml changed: update this test's weighted variant"
        wrench.write_text(text.replace(anchor, anchor + "  weights: [1, 1, 1, 10, 10, 10]\n") +
                          "simulation:\n  duration: 1.0\n  fault: {joints: [4], at: 0.5}\n")
        for scenario in sorted(SCENARIOS.glob("simulate_*.yaml")) + [wrench]:
            shown = scenario.relative_to(SOURCE_DIR) if scenario.is_relative_to(SOURCE_DIR) else scenario
            args = ["simulate", str(shown), "--format", "json"]
            runs.append(args)
            document = reference.run_json(CLI, args, SOURCE_DIR)
            if kind == "simulate":
                reference.observe(document["summary"], reference.TOP, out)
                summary = reference.run_json(CLI, args + ["--summary"], SOURCE_DIR)
                assert summary == document["summary"], f"{args}: --summary is not the JSON's summary"
            else:
                out.setdefault(reference.TOP, set()).update(
                    reference.series_names(list(document["series"]), document["summary"]["components"]))
    elif kind in ("sweep", "sweep-per-fault"):
        extra = ["--per-fault"] if kind == "sweep-per-fault" else []
        path = tmp / "path.csv"
        path.write_text("t,q1,q2,q3,q4,q5,q6\n0,25,60,10,0,0,0\n1,25,60,20,0,0,0\n")
        no_state = _case2_variant(tmp, "sweep_no_state.yaml", "force: [5, 10, 5]", "force: [5, 10, 25]")
        cartesian = tmp / "cartesian.csv"
        cartesian.write_text("t,x,y,z,qx,qy,qz,qw\n0,-0.4,-0.13,0.25,0.7071067811865476,0.7071067811865476,0,0\n")
        for args in (["examples/scenarios/paper_case2.yaml", "--grid", "2:0:90:2"],
                     ["examples/scenarios/paper_case2.yaml", "--path", str(path)],
                     [str(no_state), "--samples", "2"],
                     # Cartesian rows (x,y,z; qx..qw; joint_step, over_max_step): a path of TCP poses
                     ["examples/scenarios/ur5e_push_line.yaml", "--path", "examples/paths/ur5e_push_line.csv"],
                     ["examples/scenarios/ur5e_push_line.yaml", "--path", str(cartesian)]):
            runs.append(["sweep", *args, *extra, "--format", "json"])
            document = reference.run_json(CLI, runs[-1], SOURCE_DIR)
            out.setdefault(reference.TOP, set()).update(reference.column_names(document["columns"]))
    elif kind == "solve-csv":
        no_state = _case2_variant(tmp, "csv_no_state.yaml", "force: [5, 10, 5]", "force: [5, 10, 25]")
        for args in (["examples/scenarios/paper_case2.yaml"], ["examples/scenarios/panda_wrench.yaml"],
                     ["examples/scenarios/inline_dh_arm.yaml"], [str(no_state)]):
            runs.append(["solve", *args, "--format", "csv"])
            run = subprocess.run([str(CLI), *runs[-1]], cwd=SOURCE_DIR, capture_output=True, text=True, timeout=60)
            header = next(line for line in run.stdout.split("\n") if line and not line.startswith("#"))
            out.setdefault(reference.TOP, set()).update(reference.csv_names(header.split(",")))
    else:
        raise AssertionError(kind)
    return out, [" ".join(r) for r in runs]


KINDS = ["solve", "solve-csv", "robots", "kinematics", "paper", "sweep", "sweep-per-fault"] + (
    ["simulate", "simulate-series"] if WITH_MUJOCO else [])
TABLES = reference.key_tables(DOCUMENTS)


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    return tmp_path_factory.mktemp("reference")


@pytest.mark.parametrize("kind", KINDS)
def test_json_keys_are_the_documented_ones(kind, scratch):
    observed, runs = _observed(kind, scratch)
    tables = [t for t in TABLES if t.kind == kind]
    if not tables:
        _report([f"no doc has a key table of `{kind}`: add one after a line `<!-- json keys: {kind} (top) -->`"], "")
    documented = reference.documented(tables)
    # A table of `X.<strategy>` also documents that X's keys are the strategies' names.
    for (_, path) in list(documented):
        if path.endswith(".<strategy>"):
            documented.setdefault((kind, path[:-len(".<strategy>")]), {}).setdefault("<strategy>", "")
    where = {t.object_path: f"{rel(t.path)}:{t.line}" for t in tables}
    problems = []
    for path in sorted(set(observed) | {p for (_, p) in documented}):
        shown = documented.get((kind, path), {})
        written = observed.get(path, set())
        table = where.get(path) or where.get(reference.TOP, "")
        for key in sorted(written - set(shown)):
            problems.append(f"the program writes `{key}` in `{path}`, which no table documents: add a row to "
                            f"{'the table at ' + where[path] if path in where else 'a table `<!-- json keys: ' + kind + ' ' + path + ' -->` (or a row `' + path + '.' + key + '` in ' + table + ')'}")
        for key in sorted(set(shown) - written):
            problems.append(f"{shown[key]} documents `{key}` in `{path}`, which no run writes: remove the row, or, "
                            "if the program still writes it in some case, add that case to tests/docs/test_reference.py")
    _report(problems, f"the `{kind}` JSON and its tables disagree (the runs: {'; '.join(runs)})")


def test_every_key_table_is_checked():
    """A marker whose kind no test produces, or with no table under it, is an error."""
    problems = [f"{rel(t.path)}:{t.line}: `json keys: {t.kind}` is not a kind the tests run ({', '.join(KINDS)})"
                for t in TABLES if t.kind not in KINDS and not (not WITH_MUJOCO and t.kind.startswith("simulate"))]
    problems += [f"{rel(t.path)}:{t.line}: no table follows the marker" for t in TABLES if not t.rows]
    _report(problems, "")


# --- the command line ---------------------------------------------------------------------

def _help(*command: str) -> str:
    run = subprocess.run([str(CLI), *command, "--help"], capture_output=True, text=True, timeout=30)
    assert run.returncode == 0, run.stderr
    return run.stdout


@functools.lru_cache(maxsize=None)
def subcommands() -> list[str]:
    text = _help()
    block = text.split("Subcommands:", 1)[1]
    return re.findall(r"^  ([a-z][a-z-]*)\s", block, re.M)


@functools.lru_cache(maxsize=None)
def options(command: str) -> dict[str, set[str] | None]:
    """--option -> its choices (from CLI11's `{a,b}`), or None; without --help."""
    out: dict[str, set[str] | None] = {}
    for line in _help(*([command] if command else [])).split("\n"):
        m = re.match(r"^\s{2}(?:-[a-zA-Z],)?(--[a-z][a-z0-9-]*)(\S*)", line)
        if not m or m.group(1) == "--help":
            continue
        choices = re.search(r":\{([^}]*)\}", line)
        out[m.group(1)] = set(choices.group(1).split(",")) if choices else None
    return out


def _cli_sections():
    """docs/cli.md: `## \\`ftforce CMD\\`` -> (line, the first table's rows)."""
    path = SOURCE_DIR / "docs" / "cli.md"
    lines = path.read_text(encoding="utf-8").split("\n")
    out = {}
    for index, line in enumerate(lines):
        m = re.match(r"^##+ `ftforce(?: ([a-z-]+))?`", line)
        if m:
            # the first table of the section
            j = index + 1
            while j < len(lines) and not lines[j].startswith("|") and not lines[j].startswith("## "):
                j += 1
            rows, numbers = reference.table_after(lines, j - 1) if j < len(lines) and lines[j].startswith("|") else ([], [])
            out[m.group(1) or ""] = (index + 1, rows, numbers)
    return out


def test_cli_md_has_every_command_and_option():
    sections = _cli_sections()
    problems = []
    for command in ["", *subcommands()]:
        name = f"ftforce {command}".strip()
        if command not in sections:
            problems.append(f"docs/cli.md has no section `## \\`{name}\\``, with a table of its options "
                            f"(`{name} --help`)")
            continue
        line, rows, numbers = sections[command]
        shown: dict[str, tuple[int, str]] = {}
        for cells, number in zip(rows, numbers):
            for text in reference.names_in(cells[0]):
                m = re.match(r"^(--[a-z][a-z0-9-]*)(?:[ =](\S+))?", text)
                if m and m.group(1) != "--help":
                    shown[m.group(1)] = (number, m.group(2) or "")
        real = options(command)
        for option in sorted(set(real) - set(shown)):
            problems.append(f"docs/cli.md:{line}: `{name} {option}` is an option (`{name} --help`) that the table "
                            "does not document")
        for option in sorted(set(shown) - set(real)):
            problems.append(f"docs/cli.md:{shown[option][0]}: `{name} {option}` is not an option of `{name}` "
                            "(removed or renamed?)")
        for option in sorted(set(shown) & set(real)):
            number, value = shown[option]
            if real[option] and "|" in value and set(value.split("|")) != real[option]:
                problems.append(f"docs/cli.md:{number}: `{name} {option}` takes {{{', '.join(sorted(real[option]))}}}, "
                                f"the table says {value}")
    for command in sections:
        if command and command not in subcommands():
            problems.append(f"docs/cli.md:{sections[command][0]}: `ftforce {command}` is not a command of "
                            "`ftforce --help`")
    _report(problems, "")


def _mentions(document):
    """(line, command, option) for every `ftforce CMD ... --option` of a code span or block."""
    text = document.read_text(encoding="utf-8")
    lines = text.split("\n")
    in_block = False
    for number, line in enumerate(lines, start=1):
        if re.match(r"^ {0,3}(`{3,}|~{3,})", line):
            in_block = not in_block
            continue
        pieces = [line] if in_block else re.findall(r"`([^`]+)`", line)
        for piece in pieces:
            for m in re.finditer(r"(?:^|[\s$(|;&])ftforce ([a-z][a-z-]*)((?:[^|;&#`)]|\|(?=[a-z]|\s+-))*)", piece):
                for option in re.findall(r"(?<![\w-])(--[a-z][a-z0-9-]*)", m.group(2)):
                    yield number, m.group(1), option


@pytest.mark.parametrize("document", DOCUMENTS, ids=rel)
def test_the_options_the_docs_name_exist(document):
    known = set(subcommands())
    problems = []
    for number, command, option in _mentions(document):
        if command not in known:
            if command in ("solve", "faults", "sweep", "simulate", "robots", "kinematics", "paper", "ik"):
                problems.append(f"{rel(document)}:{number}: `ftforce {command}` is not a command (`ftforce --help`)")
            continue
        if option not in options(command) and option != "--help":
            problems.append(f"{rel(document)}:{number}: `ftforce {command} {option}`: `{command}` has no option "
                            f"{option} (`ftforce {command} --help`)")
    _report(problems, "")
