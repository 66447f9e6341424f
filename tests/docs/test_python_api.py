"""tests/docs (room: docs): the Python package's public API against docs/python.md and the stubs.

Every name of `ftforce.__all__`, `ftforce.plot.__all__` and `ftforce.distributed.__all__` has a
heading of its own in docs/python.md (`### \\`ftforce.NAME...\\``) and a stub (python/ftforce/*.pyi);
every public member of the classes (Chain, Solver, Result, Scenario; Status's values) is named
in a section about its class (a heading that names the class) and in the class's stub; and no
stub names what the package does not have. docs/testing.md#reference-tables.
"""
from __future__ import annotations

import ast
import enum
import importlib
import re

import pytest

from conftest import SOURCE_DIR

ftforce = pytest.importorskip("ftforce")
import ftforce.distributed  # noqa: E402
import ftforce.plot  # noqa: E402

PYTHON_MD = SOURCE_DIR / "docs" / "python.md"
STUBS = SOURCE_DIR / "python" / "ftforce"
MODULES = {"ftforce": ftforce, "ftforce.plot": ftforce.plot, "ftforce.distributed": ftforce.distributed}
STUB_FILES = {"ftforce": ["__init__.pyi", "_core.pyi"], "ftforce.plot": ["plot.pyi"],
              "ftforce.distributed": ["distributed.pyi"]}
# The module each stub file describes (a name of _core.pyi must exist in ftforce._core).
STUB_MODULES = {"__init__.pyi": "ftforce", "_core.pyi": "ftforce._core", "plot.pyi": "ftforce.plot",
                "distributed.pyi": "ftforce.distributed"}
# Said in the first lines of docs/python.md ("Build, import, install"), not an entry of its own.
NOT_AN_ENTRY = {"__version__"}
TYPE_ALIASES = {"PathLike", "Grid", "ArrayLike", "Vector", "Joints", "Forces", "Results"}


def _headings():
    """(level, text, section text up to the next heading of the same or a higher level, line)."""
    lines = PYTHON_MD.read_text(encoding="utf-8").split("\n")
    marks = []
    fence = False
    for i, line in enumerate(lines):
        if line.startswith("```"):
            fence = not fence
        m = re.match(r"^(#{1,6}) (.*)$", line)
        if m and not fence:
            marks.append((i, len(m.group(1)), m.group(2)))
    out = []
    for k, (i, level, text) in enumerate(marks):
        end = next((j for j, lv, _ in marks[k + 1:] if lv <= level), len(lines))
        out.append((level, text, "\n".join(lines[i:end]), i + 1))
    return out


def _public(module_name):
    return [n for n in MODULES[module_name].__all__ if n not in NOT_AN_ENTRY]


def _stub_tree(module_name, only=None):
    """Module-level names and {class: members} of a module's stubs (or of one stub file)."""
    names: set[str] = set()
    classes: dict[str, set[str]] = {}
    for file in [only] if only else STUB_FILES[module_name]:
        tree = ast.parse((STUBS / file).read_text(encoding="utf-8"))
        for node in tree.body:
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                names.add(node.name)
            elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                names.add(node.target.id)
            elif isinstance(node, ast.Assign):
                names.update(t.id for t in node.targets if isinstance(t, ast.Name))
            elif isinstance(node, ast.ImportFrom):
                names.update(a.asname for a in node.names if a.asname)   # `X as X`: a re-export
            if isinstance(node, ast.ClassDef):
                members = classes.setdefault(node.name, set())
                for item in node.body:
                    if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                        members.add(item.name)
                    elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                        members.add(item.target.id)
                    elif isinstance(item, ast.Assign):
                        members.update(t.id for t in item.targets if isinstance(t, ast.Name))
    return names, classes


def _members(cls):
    if isinstance(cls, enum.EnumMeta):
        return sorted(cls.__members__)
    return sorted(n for n in vars(cls) if not n.startswith("_"))


CLASSES = [("ftforce", n) for n in _public("ftforce")
           if isinstance(getattr(ftforce, n), type) and not issubclass(getattr(ftforce, n), Exception)]


@pytest.mark.parametrize("module_name", list(MODULES))
def test_every_public_name_has_an_entry_and_a_stub(module_name):
    headings = [(text, line) for _, text, _, line in _headings()]
    stub_names, _ = _stub_tree(module_name)
    problems = []
    for name in _public(module_name):
        qualified = f"{module_name}.{name}"
        pattern = re.compile(rf"`(?:{re.escape(qualified)}|{re.escape(name)})(?![\w.])")
        if not any(pattern.search(text) for text, _ in headings):
            problems.append(f"`{qualified}` has no entry in docs/python.md: a heading `### \\`{qualified}...\\`` "
                            "with what it does")
        if name not in stub_names:
            problems.append(f"`{qualified}` has no stub in python/ftforce/{' or '.join(STUB_FILES[module_name])}")
    for file in STUB_FILES[module_name]:
        described = importlib.import_module(STUB_MODULES[file])
        names, _ = _stub_tree(module_name, file)
        for name in sorted(names - TYPE_ALIASES):
            if not hasattr(described, name):
                problems.append(f"python/ftforce/{file} names `{name}`, which {described.__name__} does not have")
    if problems:
        pytest.fail("\n".join(problems), pytrace=False)


@pytest.mark.parametrize("module_name,class_name", CLASSES, ids=[c for _, c in CLASSES])
def test_every_member_of_a_class_is_documented_and_stubbed(module_name, class_name):
    cls = getattr(MODULES[module_name], class_name)
    sections = [(text, body, line) for _, text, body, line in _headings()
                if re.search(rf"(?<!\w){class_name}(?!\w)", text)]
    _, stub_classes = _stub_tree(module_name)
    problems = []
    if not sections:
        problems.append(f"docs/python.md has no heading that names `{class_name}`")
    body = "\n".join(b for _, b, _ in sections)
    for member in _members(cls):
        if not re.search(rf"`(?:[\w.]*\.)?{re.escape(member)}(?![\w])", body):
            where = ", ".join(f"line {line}" for _, _, line in sections)
            problems.append(f"`{class_name}.{member}` is not named in docs/python.md's sections about {class_name} "
                            f"({where}): name it there, in backticks")
        if member not in stub_classes.get(class_name, set()):
            problems.append(f"`{class_name}.{member}` has no stub in class {class_name} of python/ftforce/_core.pyi")
    for member in sorted(stub_classes.get(class_name, set()) - set(_members(cls)) - {"__init__"}):
        if not hasattr(cls, member):
            problems.append(f"the stub of {class_name} names `{member}`, which the class does not have")
    if problems:
        pytest.fail("\n".join(problems), pytrace=False)
