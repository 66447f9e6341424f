#!/usr/bin/env python3
"""tests/tools/compare_scenarios.py — runs two ftforce CLIs over the same scenario files and
reports every difference in stdout, stderr or exit status.

For a change that must not change behaviour (a refactor of the scenario reader, issue 25):
the example scenarios, the fuzz seed corpus, and a few hundred malformed files made from the
examples by seeded mutations (wrong types, unknown and duplicate keys, NaN, huge numbers,
tabs, a byte-order mark, bad units, cut files, a second document, ...). Each file is run as
`solve --format json|table|csv` (the valid ones also `faults`, and `simulate --summary` where
they have a simulation: section) by both binaries, from the
same temporary folder and under the same file name, so that messages naming the file agree.

    python3 tests/tools/compare_scenarios.py --old OLD/ftforce --new build/ftforce [--mutations 600]

Exit 0 when every output is the same; else the differences (at most 20, then a count) and 1.
The repository names no binary of a machine: both paths are arguments.
"""
import argparse
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

VALUES = ["x", "'5'", '"5"', ".nan", ".inf", "-.inf", "1e999", "1e-400", "-1", "0", "1e154", "-1e300",
          "[1]", "[]", "{a: 1}", "{}", "~", "true", "''", "none", "all", "deg", "rad", "0x10", "1_000",
          "+5", "-0", "5.", ".5", "1e3", "[1, 2]", "[.nan]", "[-5, 5, 5]", "{min: [1], max: [0]}",
          "{min: 5, max: 1}", "{up_to: 2}", "{up_to: 1.5}", "{up_to: 99}", "[[1], [1]]", "[[9]]", "[[]]",
          "robot_first", "optimal", "weld", "point", "wall", "brake", "[joint1]", "['2']", "1e308", "2e308"]
WORDS = ["robot", "angle_unit", "q", "task", "frame", "components", "joints", "weights", "manipulator",
         "force", "torque", "torque_limit", "human", "limit", "faults", "strategies", "prefer", "gravity",
         "on_unreachable", "tie_tolerance", "simulation", "duration", "timestep", "hold", "type", "stiffness",
         "damping", "normal", "friction", "fault", "at", "kind", "brake", "detection_delay", "strategy",
         "reaction_time", "time_constant", "controller", "gravity_compensation", "ramp", "rate", "null_space",
         "null_stiffness", "null_damping", "min", "max", "up_to", "urdf", "base", "tip", "name", "convention",
         "a", "alpha", "d", "theta", "offset", "q_min", "q_max", "mass", "com"]

# Values for a limit (human.limit, manipulator.torque_limit, an inline joint's torque_limit).
LIMITS = ["none", "'none'", "30", "-30", ".inf", "-.inf", ".nan", "[20, 20, 20]", "[20, -5, 20]", "[20, .inf, 20]",
          "[20, -.inf, 20]", "[20, 20]", "[20, 20, 20, 20, 20, 20]", "{min: [-20, -20, -20], max: [20, 20, 20]}",
          "{min: [-20, 30, -20], max: [20, 20, 20]}", "{min: -20, max: 20}", "{min: [-20, -20, -20]}",
          "{max: [20, 20, 20]}", "{min: [.inf, 0, 0], max: [1, 1, 1]}", "{min: [-1, -1, -1], max: [-.inf, 1, 1]}",
          "{min: [-1, -1, -1], max: [1, 1, 1], mid: 0}", "{min: 5, max: 1}", "{min: -5, max: .inf}",
          "{min: [-1, -1, -1, -1, -1, -1], max: [1, 1, 1, 1, 1, 1]}", "[]", "{}", "~", "''", "[[1]]", "{min: x, max: 1}",
          "[20, '5', 20]", "{min: .nan, max: 1}", "1e999", "[1e999, 1, 1]"]

# Entries for a flow map such as an inline joint row {type: revolute, a: 0.5, ...}.
FLOW_ENTRIES = ["theta: 0", "d: 0.1", "mass: -1", "mass: 0", "com: [0, 0]", "com: [0, 0, 0]", "q_min: 200",
                "q_max: -200", "type: prismatic", "type: hinge", "name: joint1", "name: ''", "offset: .inf",
                "torque_limit: -3", "torque_limit: {min: 3, max: -3}", "torque_limit: none", "alpha: x",
                "a: 1e200", "zzzzzz: 1", "type: revolute", "name: elbow", "q_min: -.inf", "q_max: .inf"]

KEY_LINE = re.compile(r"^(\s*(?:- )?)([A-Za-z_][A-Za-z_0-9]*)(:\s*)(.*)$")


def typo(word, rng):
    if len(word) < 2:
        return word + "x"
    i = rng.randrange(len(word) - 1)
    choice = rng.randrange(4)
    if choice == 0:
        return word[:i] + word[i + 1] + word[i] + word[i + 2:]   # transposition
    if choice == 1:
        return word[:i] + word[i + 1:]                           # deletion
    if choice == 2:
        return word[:i] + "z" + word[i:]                         # insertion
    return word[:i] + "q" + word[i + 1:]                         # substitution


def mutate(text, rng):
    """One seeded mutation of a scenario text."""
    lines = text.split("\n")
    content = [i for i, line in enumerate(lines) if line.strip() and not line.lstrip().startswith("#")]
    keyed = [i for i in content if KEY_LINE.match(lines[i])]
    kind = rng.randrange(26)
    i = rng.choice(content) if content else 0
    if kind == 0:                                   # drop a line
        del lines[i]
    elif kind == 1:                                 # duplicate a line (duplicate keys)
        lines.insert(i, lines[i])
    elif kind in (2, 3, 4, 5, 6) and keyed:         # replace a value
        i = rng.choice(keyed)
        m = KEY_LINE.match(lines[i])
        lines[i] = m.group(1) + m.group(2) + m.group(3) + rng.choice(VALUES)
    elif kind == 7 and keyed:                       # a typo in a key
        i = rng.choice(keyed)
        m = KEY_LINE.match(lines[i])
        lines[i] = m.group(1) + typo(m.group(2), rng) + m.group(3) + m.group(4)
    elif kind == 8 and keyed:                       # another valid word as the key
        i = rng.choice(keyed)
        m = KEY_LINE.match(lines[i])
        lines[i] = m.group(1) + rng.choice(WORDS) + m.group(3) + m.group(4)
    elif kind == 9:                                 # a tab in the indentation
        lines[i] = "\t" + lines[i]
    elif kind == 10:                                # a byte-order mark
        return "\ufeff" + text
    elif kind == 11:                                # cut the file
        return text[: rng.randrange(len(text) + 1)]
    elif kind == 12:                                # a second document
        return text + "\n---\nrobot: planar3\n"
    elif kind == 13:                                # CRLF line ends
        return text.replace("\n", "\r\n")
    elif kind == 14:                                # change a number inside a flow list
        numbers = [(k, mm) for k in content for mm in re.finditer(r"-?\d+(\.\d+)?(e-?\d+)?", lines[k])]
        if numbers:
            k, mm = rng.choice(numbers)
            lines[k] = lines[k][: mm.start()] + rng.choice(VALUES) + lines[k][mm.end():]
    elif kind == 15:                                # drop an element of a flow list
        lists = [k for k in content if re.search(r"\[[^\[\]]*,[^\[\]]*\]", lines[k])]
        if lists:
            k = rng.choice(lists)
            lines[k] = re.sub(r"\[([^\[\],]*),", "[", lines[k], count=1)
    elif kind == 16:                                # add an element to a flow list
        lists = [k for k in content if "]" in lines[k]]
        if lists:
            k = rng.choice(lists)
            lines[k] = lines[k].replace("]", ", 1]", 1)
    elif kind == 17:                                # an unknown key beside a known one
        m = KEY_LINE.match(lines[i])
        indent = m.group(1).replace("-", " ") if m else ""
        lines.insert(i + 1, indent + rng.choice(["zzzzzz", "limt", "frmae", "up_to", "extra"]) + ": 1")
    elif kind == 18:                                # a control character or non-UTF-8 text
        lines[i] = lines[i] + rng.choice(["\x01", "\x7f", "\u00e9", "\x00"])
    elif kind == 19:                                # a key of another section appended at top level
        lines.append(rng.choice(["strategies: [optimal, robot_first]", "prefer: human", "gravity: true",
                                 "gravity: false", "on_unreachable: error", "tie_tolerance: 0",
                                 "task: {joints: all}", "faults: all", "faults: {up_to: 2}",
                                 "simulation: {fault: {joints: [2]}}", "prefer: robot", "strategies: [optimal]"]))
    elif kind == 20:                                # huge numbers
        return re.sub(r"(?<![\w.])(\d+)(?![\w.])", lambda mm: mm.group(1) + "e200" if rng.random() < 0.3 else mm.group(1), text)
    elif kind in (21, 22):                          # a limit's value
        limited = [k for k in content if re.search(r"\blimit: |\btorque_limit: ", lines[k])]
        if limited:
            k = rng.choice(limited)
            m = re.search(r"(\b(?:torque_)?limit: )(\{[^{}]*\}|\[[^\[\]]*\]|[^,}\s]+)", lines[k])
            if m:
                lines[k] = lines[k][: m.start(2)] + rng.choice(LIMITS) + lines[k][m.end(2):]
        else:
            lines.insert(i, "  torque_limit: " + rng.choice(LIMITS))
    elif kind in (23, 24):                          # an entry of a flow map added, or one dropped
        flows = [k for k in content if re.search(r"\{[^{}]*:[^{}]*\}", lines[k])]
        if flows:
            k = rng.choice(flows)
            if rng.random() < 0.7:
                lines[k] = re.sub(r"\}", ", " + rng.choice(FLOW_ENTRIES) + "}", lines[k], count=1)
            else:
                lines[k] = re.sub(r"\{\s*[A-Za-z_]+: [^,{}]+,\s*", "{", lines[k], count=1)
    else:                                           # two mutations
        return mutate(mutate(text, rng), rng)
    return "\n".join(lines)


def run(cli, args, cwd):
    # Both read the bundled robots of this tree, so that messages naming a bundled file agree.
    env = dict(os.environ, FTFORCE_ROBOTS_DIR=str(ROOT / "robots"))
    try:
        p = subprocess.run([cli] + args, cwd=cwd, env=env, capture_output=True, timeout=120)
        return p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        return "timeout", b"", b""


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--old", required=True, help="the reference ftforce binary")
    parser.add_argument("--new", required=True, help="the ftforce binary under test")
    parser.add_argument("--mutations", type=int, default=600, help="malformed files made from the examples")
    parser.add_argument("--seed", type=int, default=25)
    parser.add_argument("--keep", help="write the generated files to this folder")
    options = parser.parse_args()
    old, new = os.path.abspath(options.old), os.path.abspath(options.new)

    examples = sorted((ROOT / "examples" / "scenarios").glob("*.yaml"))
    corpus = sorted((ROOT / "tests" / "fuzz" / "scenario").iterdir())
    cases = []  # (name, bytes)
    for path in examples + corpus:
        cases.append((path.parent.name + "_" + path.name, path.read_bytes()))
    rng = random.Random(options.seed)
    texts = [p.read_text() for p in examples]
    for k in range(options.mutations):
        text = mutate(rng.choice(texts), rng)
        cases.append((f"mutation_{k:04d}.yaml", text.encode("utf-8", "surrogateescape")))

    work = Path(tempfile.mkdtemp(prefix="ftforce-compare-"))
    # Relative URDF paths of the examples resolve against the scenario's folder.
    for urdf in (ROOT / "examples" / "scenarios").glob("*.urdf"):
        shutil.copy(urdf, work)
    differences = []
    runs = 0
    try:
        for name, data in cases:
            path = work / name
            path.write_bytes(data)
            commands = [["solve", name, "--format", f] for f in ("json", "table", "csv")]
            first_old = run(old, commands[0], work)
            if first_old[0] in (0, 3):
                commands.append(["faults", name, "--format", "json"])
                if b"simulation:" in data:  # solve ignores the section's values: simulate reads them
                    commands.append(["simulate", name, "--format", "json", "--summary"])
            for args in commands:
                a = first_old if args is commands[0] else run(old, args, work)
                b = run(new, args, work)
                runs += 1
                if a != b:
                    differences.append((args, a, b))
            if options.keep:
                Path(options.keep).mkdir(parents=True, exist_ok=True)
                shutil.copy(path, Path(options.keep) / name)
            path.unlink()
    finally:
        shutil.rmtree(work)
    print(f"{len(cases)} files, {runs} runs of each binary, {len(differences)} differences")
    for args, a, b in differences[:20]:
        print("== ftforce " + " ".join(args))
        for label, x, y in (("exit", a[0], b[0]), ("stdout", a[1], b[1]), ("stderr", a[2], b[2])):
            if x != y:
                print(f"  {label}: old {x[:400]!r}\n  {' ' * len(label)}  new {y[:400]!r}")
    if len(differences) > 20:
        print(f"... and {len(differences) - 20} more")
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
