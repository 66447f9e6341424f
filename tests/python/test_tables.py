"""The tables a paper can take: ``ftforce solve|faults --format markdown|latex`` and
``ftforce.to_markdown`` / ``ftforce.to_latex`` of a document, one C++ implementation
(report::document_to_*). The CLI's text equals Python's for every example scenario; the
Markdown is a pipe table that renders (every row with the header's cells, a delimiter row;
rendered to HTML <table>s where python3-markdown is installed); the LaTeX compiles with
pdflatex (with and without booktabs where it is installed, each in a temporary folder with
its own TeX cache), else it is checked structurally; bad documents are refused naming the key.
"""
import json
import os
import re
import shutil
import subprocess

import pytest

import ftforce
from conftest import CLI, SCENARIOS, SOURCE_DIR, builtin_scenarios

CASE2 = SCENARIOS / "paper_case2.yaml"


def cli_text(*args):
    if not CLI.exists():
        pytest.skip(f"the ftforce CLI is not built ({CLI})")
    out = subprocess.run([str(CLI), *args], capture_output=True, text=True, cwd=SOURCE_DIR)
    assert out.returncode in (0, 3), out.stderr
    return out.stdout


def split_row(line):
    """The cells of a pipe-table row: split at the '|' that are not escaped."""
    cells, cell, i = [], "", 1
    while i < len(line):
        if line[i] == "\\" and i + 1 < len(line):
            cell += line[i:i + 2]
            i += 2
            continue
        if line[i] == "|":
            cells.append(cell.strip())
            cell = ""
        else:
            cell += line[i]
        i += 1
    return cells


def pipe_tables(markdown):
    """Every pipe table of a Markdown text, checked to render as one: blank line before, a
    header row, a delimiter row of ---: / :---, rows with the header's number of cells."""
    tables, current, previous = [], None, ""
    for line in markdown.split("\n"):
        if line.startswith("|"):
            if current is None:
                assert previous == "", f"a table must follow a blank line: {line!r}"
                current = []
                tables.append(current)
            current.append(split_row(line))
        else:
            current = None
        previous = line
    for table in tables:
        assert len(table) >= 3
        assert all(re.fullmatch(r":?-{3,}:?", d) for d in table[1]), table[1]
        assert all(len(row) == len(table[0]) for row in table), table
    return tables


def latex_tabulars(tex):
    """The tabulars of a LaTeX text, each checked rectangular: every row's cells (a
    \\multicolumn{k} counts k) equal its column spec; the body (outside % comments) ASCII."""
    tabulars, current = [], None
    for line in tex.split("\n"):
        if line.startswith("%"):
            continue
        assert line.isascii(), line
        spec = re.fullmatch(r"\\begin\{tabular\}\{([lr]+)\}", line)
        if spec:
            current = {"columns": len(spec.group(1)), "rows": []}
            tabulars.append(current)
            continue
        if line == "\\end{tabular}":
            current = None
            continue
        if current is None or line in ("\\toprule", "\\midrule", "\\bottomrule"):
            continue
        assert line.endswith(" \\\\"), line
        count = 1 + len(re.findall(r"(?<!\\)&", line))
        count += sum(int(k) - 1 for k in re.findall(r"\\multicolumn\{(\d+)\}", line))
        assert count == current["columns"], line
        current["rows"].append(line)
    assert tabulars and current is None
    return tabulars


def compile_latex(tmp_path, tex, booktabs):
    """pdflatex on a minimal document that \\input's the table (nothing written outside tmp_path)."""
    folder = tmp_path / ("booktabs" if booktabs else "base")
    folder.mkdir()
    (folder / "table.tex").write_text(tex)
    (folder / "paper.tex").write_text("\\documentclass{article}\n" + ("\\usepackage{booktabs}\n" if booktabs else "") +
                                      "\\begin{document}\n\\begin{table}\n\\input{table.tex}\n\\end{table}\n"
                                      "\\end{document}\n")
    env = dict(os.environ, HOME=str(folder), TEXMFVAR=str(folder / "texmf-var"),
               TEXMFCONFIG=str(folder / "texmf-config"))
    out = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "-no-shell-escape", "paper.tex"],
                         cwd=folder, capture_output=True, text=True, env=env, timeout=120)
    assert out.returncode == 0, out.stdout[-3000:]
    assert (folder / "paper.pdf").stat().st_size > 1000
    return (folder / "paper.log").read_text(errors="replace")


@pytest.mark.parametrize("scenario", builtin_scenarios(), ids=lambda p: p.name)
def test_the_cli_and_python_share_one_implementation(scenario, monkeypatch):
    monkeypatch.chdir(SOURCE_DIR)  # both name the scenario as it was given
    path = str(scenario.relative_to(SOURCE_DIR))
    solved = ftforce.solve_scenario(path)
    assert cli_text("solve", path, "--format", "markdown") == ftforce.to_markdown(solved)
    assert cli_text("solve", path, "--format", "latex") == ftforce.to_latex(solved)
    table = ftforce.fault_table(path, up_to=2)
    assert cli_text("faults", path, "--up-to", "2", "--format", "markdown") == ftforce.to_markdown(table)
    assert cli_text("faults", path, "--up-to", "2", "--format", "latex") == ftforce.to_latex(table)
    for text in (ftforce.to_markdown(solved), ftforce.to_markdown(table)):
        assert len(pipe_tables(text)) == 2
    for text in (ftforce.to_latex(solved), ftforce.to_latex(table)):
        assert len(latex_tabulars(text)) == 2


def test_the_markdown_holds_the_documents_numbers():
    table = ftforce.fault_table(CASE2, up_to=2)
    ranking, summary = pipe_tables(ftforce.to_markdown(table))
    assert ranking[0][:3] == ["locked", "\\|dF0\\| (N)", "robot first \\|dF\\| (N)"]
    assert len(ranking) == 2 + len(table["faults"])
    for row, fault in zip(ranking[2:], table["faults"]):
        assert row[0] == "+".join(map(str, fault["locked"]))
        assert row[1] == f"{fault['jump_at_fault_norm']:.4f}"
        optimal = fault["strategies"]["optimal"]
        assert row[6] == f"{optimal['final_jump_norm']:.4f}" and row[7] == optimal["status"].replace("_", " ")
    counts = {row[0]: row for row in summary[2:]}
    for name, entry in table["summary"]["strategies"].items():
        assert counts[name.replace("_", " ")][1] == str(entry["recoverable"])


def test_the_markdown_renders_as_tables_where_a_renderer_is_installed():
    markdown = pytest.importorskip("markdown")
    html = markdown.markdown(ftforce.to_markdown(ftforce.solve_scenario(CASE2)), extensions=["tables"])
    assert html.count("<table>") == 2


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex is not installed (texlive-latex-base)")
def test_the_latex_compiles(tmp_path):
    texts = [ftforce.to_latex(ftforce.solve_scenario(CASE2)),
             ftforce.to_latex(ftforce.fault_table(SCENARIOS / "panda_wrench.yaml", up_to=2)),
             cli_text("solve", "examples/scenarios/inline_dh_arm.yaml", "--format", "latex")]
    tex = "\n\\medskip\n".join(texts)
    log = compile_latex(tmp_path, tex, booktabs=False)
    assert "Undefined control sequence" not in log
    found = subprocess.run(["kpsewhich", "booktabs.sty"], capture_output=True, text=True)
    if found.returncode == 0 and found.stdout.strip():
        compile_latex(tmp_path, tex, booktabs=True)


def test_units_follow_the_task():
    solved = ftforce.solve_scenario(SCENARIOS / "panda_wrench.yaml")
    forces, torques = pipe_tables(ftforce.to_markdown(solved))
    assert forces[0][2:] == ["fx (N)", "fy (N)", "fz (N)", "mx (N m)", "my (N m)", "mz (N m)", "norm (N and N m added)"]
    assert all(h.endswith("(N m)") for h in torques[0][2:])
    solved["weights"] = [1, 1, 1, 10, 10, 10]
    text = ftforce.to_markdown(solved)
    assert pipe_tables(text)[0][0][-1] == "weighted norm"
    assert "norms \\|\\|W dF\\|\\|, W = diag(1, 1, 1, 10, 10, 10)" in text
    tex = ftforce.to_latex(solved)
    assert "$M_x$ (N\\,m)" in tex and "% task fx, fy, fz, mx, my, mz in the tool frame" in tex


def test_bad_documents_are_refused_by_key():
    solved = ftforce.solve_scenario(CASE2)
    with pytest.raises(TypeError, match="to_latex: document: expected the dict"):
        ftforce.to_latex(json.dumps(solved))
    with pytest.raises(ValueError, match="document: no key 'robot'"):
        ftforce.to_markdown({})
    broken = json.loads(json.dumps(solved))
    broken["faults"][0]["locked"] = "2"
    with pytest.raises(ValueError, match=r"document.faults\[0\].locked: expected a non-empty array"):
        ftforce.to_latex(broken)
    broken = json.loads(json.dumps(solved))
    broken["task_force"][0] = float("nan")
    with pytest.raises(ValueError, match="document: holds NaN"):
        ftforce.to_markdown(broken)
    broken = json.loads(json.dumps(solved))
    broken["human_limit"]["max"] = [1, 2]
    with pytest.raises(ValueError, match=r"document.human_limit.max: expected an array of 3 numbers"):
        ftforce.to_latex(broken)
    with pytest.raises(TypeError, match="not JSON data"):
        ftforce.to_latex({"robot": object()})


def test_a_state_without_an_answer_is_a_table_that_says_so(tmp_path):
    path = tmp_path / "outside.yaml"
    path.write_text(CASE2.read_text().replace("force: [5, 10, 5]", "force: [5, 10, 25]"))
    solved = ftforce.solve_scenario(path)
    assert solved["status"] == "infeasible_before_fault"
    text = ftforce.to_markdown(solved)
    forces, torques = pipe_tables(text)
    assert forces[2][:2] == ["before the fault", "no answer: infeasible before fault"]
    assert "no answer before the fault: infeasible\\_before\\_fault: the pre-fault human force fz" in text
    latex_tabulars(ftforce.to_latex(solved))


def test_the_gallery_shows_the_commands_output():
    """docs/gallery.md's Markdown table is what its command prints today."""
    gallery = (SOURCE_DIR / "docs" / "gallery.md").read_text()
    start = "<!-- output of: ftforce faults examples/scenarios/paper_case2.yaml --up-to 2 --format markdown -->\n"
    shown = gallery[gallery.index(start) + len(start):gallery.index("<!-- end of output -->")]
    assert shown == cli_text("faults", "examples/scenarios/paper_case2.yaml", "--up-to", "2", "--format", "markdown")
    assert len(pipe_tables(shown)) == 2
