"""tests/docs (room: docs): the links and pictures of README.md and docs/*.md.

Every relative link names a file of the tree and, after `#`, an anchor that file's headings
(or an explicit `<a id="...">` line) make (GitHub's rule: lower case, punctuation but `-` and `_` dropped, spaces as `-`, a repeated
heading `-1`, `-2`, ...); every picture is drawn by a script of the Makefile's GALLERY, so
`make gallery` redraws it (issue 27, and row 7: a link to an anchor that did not exist).
"""
from __future__ import annotations

import functools
import re
from pathlib import Path

import pytest

from conftest import DOCUMENTS, SOURCE_DIR, rel

LINK = re.compile(r"(!?)\[(?:[^\]\[]|\[[^\]]*\])*\]\(([^)\s]+)\)")


def _outside_code(text: str) -> str:
    """The text with fenced blocks and code spans blanked (their brackets are not links)."""
    out, fence = [], False
    for line in text.split("\n"):
        if re.match(r"^ {0,3}(```|~~~)", line):
            fence = not fence
            out.append("")
            continue
        out.append("" if fence else re.sub(r"`[^`]*`", lambda m: " " * len(m.group(0)), line))
    return "\n".join(out)


def slug(heading: str) -> str:
    text = heading.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


@functools.lru_cache(maxsize=None)
def anchors(path: Path) -> set[str]:
    seen: dict[str, int] = {}
    out = set()
    fence = False
    for line in path.read_text(encoding="utf-8").split("\n"):
        if re.match(r"^ {0,3}(```|~~~)", line):
            fence = not fence
        m = re.match(r"^#{1,6} (.*?)#*\s*$", line)
        if m and not fence:
            base = slug(m.group(1))
            n = seen.get(base, 0)
            out.add(base if n == 0 else f"{base}-{n}")
            seen[base] = n + 1
        # An explicit anchor, `<a id="name"></a>` on a line of its own (GitHub keeps it as
        # user-content-name and follows #name to it), for a name no heading makes.
        explicit = re.match(r'^\s*<a id="([^"]+)"></a>\s*$', line)
        if explicit and not fence:
            out.add(explicit.group(1))
    return out


@pytest.mark.parametrize("document", DOCUMENTS, ids=rel)
def test_relative_links_and_anchors_exist(document):
    problems = []
    text = _outside_code(document.read_text(encoding="utf-8"))
    for m in LINK.finditer(text):
        target = m.group(2)
        if re.match(r"^[a-z]+:", target):
            continue                                  # http:, https:, mailto:
        line = text[:m.start()].count("\n") + 1
        file, _, anchor = target.partition("#")
        path = (document.parent / file).resolve() if file else document
        if not path.exists():
            problems.append(f"{rel(document)}:{line}: the link {target!r} names {file!r}, which does not exist")
            continue
        if anchor and path.suffix == ".md" and anchor not in anchors(path):
            problems.append(f"{rel(document)}:{line}: the link {target!r}: {path.name} has no heading with the "
                            f"anchor #{anchor}")
    if problems:
        pytest.fail("\n".join(problems), pytrace=False)


def test_every_picture_is_drawn_by_make_gallery():
    makefile = (SOURCE_DIR / "Makefile").read_text(encoding="utf-8")
    gallery = re.search(r"^GALLERY := ((?:.*\\\n)*.*)$", makefile, re.M)
    assert gallery, "the Makefile has no GALLERY list (make gallery)"
    scripts = gallery.group(1).replace("\\\n", " ").split()
    sources = "\n".join((SOURCE_DIR / "examples" / "python" / s).read_text(encoding="utf-8") for s in scripts)
    problems = []
    for document in DOCUMENTS:
        text = _outside_code(document.read_text(encoding="utf-8"))
        for m in LINK.finditer(text):
            if m.group(1) != "!" or re.match(r"^[a-z]+:", m.group(2)):
                continue
            name = Path(m.group(2)).name
            if not (document.parent / m.group(2)).exists():
                problems.append(f"{rel(document)}: the picture {m.group(2)} does not exist")
            if f'"{name}"' not in sources:
                problems.append(f"{rel(document)}: the picture {name} is drawn by no script of the Makefile's GALLERY "
                                f"({', '.join(scripts)}): `make gallery` would not redraw it")
    if problems:
        pytest.fail("\n".join(problems), pytrace=False)
