"""tests/docs (room: docs): the Python package's public API against docs/python.md and the stubs.

Every name of `ftforce.__all__`, `ftforce.plot.__all__` and `ftforce.distributed.__all__` has a
heading of its own in docs/python.md (`### \\`ftforce.NAME...\\``) and a stub (python/ftforce/*.pyi);
every public member of the classes (Chain, Solver, Result, Scenario; Status's values) is named
in a section about its class (a heading that names the class) and in the class's stub; no
stub names what the package does not have; and every signature a heading shows
(`ftforce.sweep(scenario, grid=None, ...)`) has the function's parameters, defaults and `*`.
docs/testing.md#reference-tables.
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
        # A name with a leading underscore is a stub-only type (the namespace ik returns): no runtime object.
        for name in sorted(n for n in names - TYPE_ALIASES if not n.startswith("_")):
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


# --- signatures: the headings' parameters against the functions' ----------------------------

def _split_top(text: str) -> list[str]:
    """Splits at the commas outside brackets and quotes."""
    parts, depth, quote, current = [], 0, "", ""
    for c in text:
        if quote:
            quote = "" if c == quote else quote
        elif c in "'\"":
            quote = c
        elif c in "([{":
            depth += 1
        elif c in ")]}":
            depth -= 1
        elif c == "," and depth == 0:
            parts.append(current.strip())
            current = ""
            continue
        current += c
    if current.strip():
        parts.append(current.strip())
    return parts


def _params(text: str) -> list[tuple[str, str | None]]:
    """(name, default) of a parameter list (`*` as ("*", None)), annotations dropped."""
    out = []
    for part in _split_top(text):
        name, _, default = part.partition("=")
        name = name.split(":")[0].strip()
        if name != "self":
            out.append((name, default.strip() or None))
    return out


def _value(text):
    try:
        value = ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text.replace('"', "'")
    return list(value) if isinstance(value, tuple) else value


def _runtime_params(function) -> list[tuple[str, str | None]]:
    try:
        import inspect
        signature = inspect.signature(function)
        out, star = [], False
        for p in signature.parameters.values():
            if p.kind is p.KEYWORD_ONLY and not star:
                out.append(("*", None))
                star = True
            if p.name != "self":
                out.append((p.name, None if p.default is p.empty else repr(p.default)))
        return out
    except (TypeError, ValueError):       # pybind11: the signature is the docstring's first line
        first = (function.__doc__ or "").strip().split("\n")[0]
        m = re.match(r"^\w+\((.*)\)( -> .*)?$", first)
        assert m, f"no signature in the docstring of {function}: {first!r}"
        return _params(m.group(1))


def _documented_calls():
    for _, text, _, line in _headings():
        for span in re.findall(r"`([^`]+)`", text):
            m = re.match(r"^((?:ftforce\.)?[A-Za-z_][\w.]*)\(", span)
            if not m:
                continue
            depth, end = 0, None            # the parenthesis that closes the parameters
            for i in range(m.end() - 1, len(span)):
                depth += {"(": 1, ")": -1}.get(span[i], 0)
                if depth == 0:
                    end = i
                    break
            if end is not None:
                yield m.group(1), span[m.end():end], line


def _resolve(dotted: str):
    """`ftforce.X`, `Class.method` (a class of ftforce), or a bare name of ftforce.plot's section."""
    parts = dotted.split(".")
    if parts[0] == "ftforce":
        obj, parts = ftforce, parts[1:]
    else:
        obj = ftforce if hasattr(ftforce, parts[0]) else ftforce.plot
    for part in parts:
        obj = getattr(obj, part)
    return obj.__init__ if isinstance(obj, type) else obj


def test_the_documented_signatures_are_the_functions():
    problems = []
    for name, args, line in _documented_calls():
        try:
            function = _resolve(name)
        except AttributeError:
            problems.append(f"docs/python.md:{line}: `{name}` is not in the package")
            continue
        required = object()
        shown = [(n, required if d is None else _value(d)) for n, d in _params(args)]
        real = [(n, required if d is None else _value(d)) for n, d in _runtime_params(function)]
        if shown != real:
            problems.append(f"docs/python.md:{line}: `{name}({args})`: the function's parameters are "
                            f"({', '.join(n if d is required else f'{n}={d!r}' for n, d in real)})")
    if problems:
        pytest.fail("\n".join(problems), pytrace=False)
