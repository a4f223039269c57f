"""The notebooks: each one runs (fast variant), none defines a model of its own, the stage is complete,
and the rendered pages show their formulas offline (MathML, no script, nothing from the network)."""

from __future__ import annotations

import ast
import json
import re

import nbformat
import pytest
import yaml

from qcar.repro import notebooks, paths

SOURCES = notebooks.sources()
NAMES = [s.stem for s in SOURCES]

# Calls that build an LTI system; in a notebook they would be a model defined outside qcar.science.models.
SYSTEM_BUILDERS = {"ss", "tf", "StateSpace", "TransferFunction", "zpk", "lti", "ss2tf", "tf2ss"}
# Calls whose numeric literal arguments would be a parameter set typed into the notebook.
PARAMETER_BUILDERS = {"QuarterCarParams", "single_dof", "RigConfig"}


def _code(src) -> str:
    nb = notebooks.read(src)
    return "\n".join(c.source for c in nb.cells if c.cell_type == "code" and not c.source.lstrip().startswith("%"))


def _is_number(node: ast.AST) -> bool:
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        node = node.operand
    return isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool)


def _is_matrix_literal(node: ast.AST) -> bool:
    """A nested list/tuple literal of numbers with at least two rows of at least two entries."""
    if not isinstance(node, (ast.List, ast.Tuple)) or len(node.elts) < 2:
        return False
    rows = [e for e in node.elts if isinstance(e, (ast.List, ast.Tuple))]
    return len(rows) == len(node.elts) and all(len(r.elts) >= 2 and all(_is_number(x) for x in r.elts) for r in rows)


def model_definitions(code: str) -> list[str]:
    """What in ``code`` defines a model instead of taking it from qcar: one message per finding."""
    found = []
    for node in ast.walk(ast.parse(code)):
        if isinstance(node, ast.Call):
            fn = node.func
            name = fn.attr if isinstance(fn, ast.Attribute) else fn.id if isinstance(fn, ast.Name) else ""
            # without arguments it is a conversion of a model made elsewhere (IdentifiedModel.ss())
            if name in SYSTEM_BUILDERS and (node.args or node.keywords):
                found.append(f"line {node.lineno}: builds a system with {name}(...)")
            args = list(node.args) + [k.value for k in node.keywords]
            if name in PARAMETER_BUILDERS and any(_is_number(a) for a in args):
                found.append(f"line {node.lineno}: {name}(...) with numeric literals")
            if any(_is_matrix_literal(a) for a in args):
                found.append(f"line {node.lineno}: a matrix literal passed to {name or 'a call'}(...)")
        elif isinstance(node, ast.Assign) and _is_matrix_literal(node.value):
            found.append(f"line {node.lineno}: a matrix literal assigned")
    return found


def test_the_guard_catches_a_model_typed_into_a_notebook():
    bad = ("import numpy as np, control as ct\n"
           "A = np.array([[0, 1], [-5, -1]])\n"
           "G = ct.ss(A, [[0], [1]], [[1, 0]], 0)\n"
           "p = models.QuarterCarParams(m_s=20, m_u=10, k_s=100, k_t=100, c=20)\n"
           "M = [[1.0, 0.0], [0.0, 2.0]]\n")
    found = model_definitions(bad)
    assert any("np.array" in f or "matrix literal passed" in f for f in found), found
    assert any("ss(...)" in f for f in found), found
    assert any("QuarterCarParams" in f for f in found), found
    assert any("matrix literal assigned" in f for f in found), found
    assert model_definitions("G = models.physical_model(models.QuarterCarParams.tuned())\nx = np.array([1.0, 2.0])\n") == []
    assert model_definitions("sysd = ident.n4sid(u, y, order=4).ss()\n") == []
    assert model_definitions("G = ct.ss(A, B, C, D)\n") != []


def test_there_are_four_notebooks_and_the_stage_runs_and_writes_each():
    assert NAMES == ["01_modelling", "02_identification", "03_hinf_control", "04_mujoco_rig"]
    stage = yaml.safe_load(paths.DVC_YAML.read_text())["stages"]["notebooks"]
    outs = {next(iter(o)) if isinstance(o, dict) else o for o in stage["outs"]}
    for src in SOURCES:
        rel = src.relative_to(paths.ROOT).as_posix()
        assert rel in stage["deps"], f"{rel} is not a dependency of the notebooks stage"
        for ext in (".ipynb", ".html"):
            out = (paths.NOTEBOOKS_EXECUTED / f"{src.stem}{ext}").relative_to(paths.ROOT).as_posix()
            assert out in outs, f"{out} is not an output of the notebooks stage"
    for dep in stage["deps"]:
        assert (paths.ROOT / dep).exists(), f"notebooks stage dependency {dep} is missing"



def test_every_result_and_figure_a_notebook_reads_is_a_dependency_of_the_stage():
    """A notebook that reads a stage's output must re-run when it changes (dvc.yaml lists these by hand)."""
    deps = set(yaml.safe_load(paths.DVC_YAML.read_text())["stages"]["notebooks"]["deps"])
    found = 0
    for src in SOURCES:
        text = src.read_text()
        read = {f"results/{n}.json" for n in re.findall(r"paths\.result\(\s*[\"']([A-Za-z0-9_]+)[\"']", text)}
        read |= {f"figures/{n}.png" for n in re.findall(r"paths\.figure\(\s*[\"']([A-Za-z0-9_]+)[\"']", text)}
        found += len(read)
        missing = sorted(read - deps)
        assert not missing, f"{src.name} reads {missing}: add them to the notebooks stage's deps in dvc.yaml"
    assert found >= 4, "the pattern no longer matches how the notebooks read stage outputs"

@pytest.mark.parametrize("src", SOURCES, ids=NAMES)
def test_notebook_defines_no_model(src):
    assert model_definitions(_code(src)) == []


@pytest.mark.parametrize("src", SOURCES, ids=NAMES)
def test_notebook_runs(src):
    nb = notebooks.normalise(notebooks.execute(notebooks.read(src), fast_variant=True, timeout_s=300), name=src.stem)
    codes = [c for c in nb.cells if c.cell_type == "code"]
    assert all(c.execution_count is not None for c in codes)
    assert any("image/png" in o.get("data", {}) for c in codes for o in c.outputs), "no figure shown inline"
    assert not any(o.get("output_type") == "error" for c in codes for o in c.outputs)
    html = notebooks.to_html(nb, title=src.stem)
    assert html.count("<img class=\"output\"") >= 1
    assert offline_page_defects(html) == []


# What a page may not load from elsewhere: scripts, style sheets, fonts, images (any src/href/url() off the page).
_REMOTE = re.compile(r"""(?:\b(?:src|href)\s*=\s*["']?|url\(\s*["']?|@import\s+["']?)(?:https?:)?//[^\s"')>]*""", re.I)
# Where text is not prose: code, outputs, formulas.
_NOT_PROSE = re.compile(r"<pre\b.*?</pre>|<code\b.*?</code>|<math\b.*?</math>|<style\b.*?</style>", re.S)


def offline_page_defects(page: str) -> list[str]:
    """What in a rendered notebook page would not show offline, or shows LaTeX or Markdown source: one line each."""
    found = []
    if "<math" not in page:
        found.append("no <math> element")
    if "<script" in page:
        found.append("a <script> element")
    found += [f"loads from the network: {m.group(0)!r}" for m in _REMOTE.finditer(page)]
    if '<meta name="viewport" content="width=device-width, initial-scale=1">' not in page:
        found.append("no viewport meta tag")
    prose = _NOT_PROSE.sub("", page)
    for pattern, what in ((r"\\\(|\\\)|\\\[|\\\]", "a LaTeX delimiter"), (r"\$", "a dollar sign"),
                          (r"^\|.*\|$", "a Markdown table row"), (r"\\[A-Za-z]+", "a LaTeX command")):
        found += [f"{what} left in the prose: {m.group(0)[:80]!r}" for m in re.finditer(pattern, prose, re.M)]
    return found


def test_the_page_check_finds_what_an_offline_reader_would_see():
    good = notebooks.to_html(nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("$x^2$")]), title="t")
    assert offline_page_defects(good) == []
    bad = good.replace("</head>", '<script src="https://cdn.example/tex.js"></script>'
                                  '<link rel="stylesheet" href="//fonts.example/f.css"></head>')
    bad = bad.replace('<meta name="viewport"', '<meta name="x"').replace("</body>", "<p>\\(a\\) $$b$$ \\alpha</p>\n"
                                                                                      "| a | b |\n</body>")
    found = "\n".join(offline_page_defects(bad.replace("<math", "<mth")))
    for what in ("no <math>", "<script>", "https://cdn.example", "//fonts.example", "viewport", "LaTeX delimiter",
                 "dollar sign", "table row", "LaTeX command"):
        assert what in found, (what, found)


@pytest.mark.parametrize("src", SOURCES, ids=NAMES)
def test_committed_page_shows_its_formulas_offline(src):
    page = (paths.NOTEBOOKS_EXECUTED / f"{src.stem}.html").read_text(encoding="utf-8")
    assert offline_page_defects(page) == []
    md_sources = [c.source for c in notebooks.read(src).cells if c.cell_type == "markdown"]
    # every $...$ and $$...$$ of the Markdown cells became one <math> element (none split, none lost)
    formulas = sum(len(re.findall(r"\$\$.*?\$\$|\$[^$]+\$", s, re.S)) for s in md_sources)
    assert formulas > 0 and page.count("<math") >= formulas
    assert page.count('<math xmlns="http://www.w3.org/1998/Math/MathML" display="block">') == \
        sum(s.count("$$") // 2 for s in md_sources)


def test_a_table_header_with_pipes_and_a_formula_line_starting_with_plus_render_whole():
    h = (paths.NOTEBOOKS_EXECUTED / "03_hinf_control.html").read_text(encoding="utf-8")
    assert "<th>recomputed peak |T_zw|</th>" in h
    h = (paths.NOTEBOOKS_EXECUTED / "01_modelling.html").read_text(encoding="utf-8")
    eq_4_1 = re.search(r"and eq\. 4\.1, (<math\b.*?</math>), gives", h, re.S)
    assert eq_4_1 and eq_4_1.group(1).count("<math") == 1 and eq_4_1.group(1).count("&#x02202;") == 8
    assert "<ul>" not in h


def test_latex_to_mathml_converts_or_refuses():
    out = notebooks.latex_to_mathml(r"\hat\theta = \arg\min_\theta \tfrac12 \lVert y \rVert^2", display=True)
    assert out.startswith('<math xmlns="http://www.w3.org/1998/Math/MathML" display="block">') and "arg" in out
    assert "\\" not in out
    # a thin space after a function name before its argument, as TeX sets it; none before "(" or in a script base
    thin = '<mspace width="0.167em" />'
    assert f"<mi>ln</mi>{thin}<mi>O</mi>" in notebooks.latex_to_mathml(r"\ln OS", display=False)
    assert thin not in notebooks.latex_to_mathml(r"\sin(x) + \sin^2 x", display=False)
    for tex, why in ((r"\foo x", r"not converted: \\foo"), (r"\frac{a}{", "latex2mathml failed"),
                     (r"\text{a < b}", "not well-formed")):
        with pytest.raises(notebooks.NotebookMathError, match=why):
            notebooks.latex_to_mathml(tex, display=False)


def test_a_formula_that_does_not_convert_stops_the_rendering_naming_notebook_cell_and_formula(tmp_path):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# t\n\n$x$"),
                                         nbformat.v4.new_code_cell("display(Markdown(...))"),
                                         nbformat.v4.new_markdown_cell("ok $y$ and $\\nosuch{z}$")])
    with pytest.raises(notebooks.NotebookMathError, match=r"^demo, cell 3: formula '\\\\nosuch\{z\}'"):
        notebooks.to_html(nb, title="t", name="demo")
    nb.cells[2].source = "ok"
    nb.cells[1].outputs = [nbformat.v4.new_output("display_data", {"text/markdown": "$$a^{$$"})]
    with pytest.raises(notebooks.NotebookMathError, match=r"^t, cell 2 \(output\): formula 'a\^\{'"):
        notebooks.to_html(nb, title="t")
    ipynb, page = tmp_path / "demo.ipynb", tmp_path / "demo.html"
    with pytest.raises(notebooks.NotebookMathError, match="^demo, cell 2"):
        notebooks.write(nb, ipynb, page, title="t")
    assert not ipynb.exists() and not page.exists()


def test_the_stage_refuses_an_unknown_notebook_name(load_stage, capsys):
    stage = load_stage("notebooks")
    assert stage.main(["01_modelling", "nosuch"]) == 2
    err = capsys.readouterr().err
    assert "'nosuch'" in err and all(n in err for n in NAMES), err
    assert stage.select(SOURCES, []) == SOURCES
    assert [s.stem for s in stage.select(SOURCES, ["03_hinf_control", "01_modelling"])] == \
        ["01_modelling", "03_hinf_control"]


def test_converted_notebooks_are_ignored_but_not_the_executed_ones():
    import subprocess
    probe = ["notebooks/01_modelling.ipynb", "notebooks/executed/01_modelling.ipynb", "notebooks/executed/x.html"]
    proc = subprocess.run(["git", "check-ignore", "--no-index", *probe], cwd=paths.ROOT, capture_output=True, text=True)
    assert proc.stdout.split() == probe[:1], proc


def test_normalise_strips_what_changes_between_runs():
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# t"), nbformat.v4.new_code_cell("x")])
    nb.metadata["language_info"] = {"name": "python", "version": "3.11.7"}
    nb.cells[1].metadata["execution"] = {"iopub.status.busy": "2026-12-14T15:00:00.000Z"}
    nb.cells[1].outputs = [nbformat.v4.new_output("display_data", {"text/plain": "ok"}, metadata={"isolated": True})]
    a = notebooks.normalise(nb, name="n")
    nb.cells[1].metadata["execution"] = {"iopub.status.busy": "2026-12-14T16:00:00.000Z"}
    nb.cells[0].id = "random-id"
    b = notebooks.normalise(nb, name="n")
    assert nbformat.writes(a) == nbformat.writes(b)
    assert json.loads(nbformat.writes(a))["metadata"]["language_info"] == {"name": "python"}
    # stdout split across messages at a timing-dependent place gives the same notebook
    nb.cells[1].outputs = [nbformat.v4.new_output("stream", name="stdout", text="ab\n")]
    one = nbformat.writes(notebooks.normalise(nb, name="n"))
    nb.cells[1].outputs = [nbformat.v4.new_output("stream", name="stdout", text="a"),
                           nbformat.v4.new_output("stream", name="stdout", text=["b\n"])]
    assert nbformat.writes(notebooks.normalise(nb, name="n")) == one
    nb.cells[1].outputs = [nbformat.v4.new_output("execute_result", {"text/plain": "<Line2D at 0x7f00deadbeef>"},
                                                  execution_count=1)]
    with pytest.raises(notebooks.NotebookOutputError, match="memory address"):
        notebooks.normalise(nb, name="n")


@pytest.mark.parametrize("src", SOURCES, ids=NAMES)
def test_executed_notebook_is_committed_and_normalised(src):
    path = paths.NOTEBOOKS_EXECUTED / f"{src.stem}.ipynb"
    assert path.exists(), f"{path} missing: run `dvc repro -s notebooks`"
    nb = nbformat.read(path, as_version=4)
    assert [c.source for c in nb.cells] == [c.source for c in notebooks.read(src).cells], \
        f"{path.name} is stale against {src.name}: run `dvc repro -s notebooks`"
    assert nbformat.writes(notebooks.normalise(nb, name=src.stem)) + "\n" == path.read_text(encoding="utf-8")
    html = path.with_suffix(".html")
    assert html.exists() and html.read_text(encoding="utf-8") == notebooks.to_html(nb, title=notebooks.title(src)), \
        f"{html.name} is not the rendering of {path.name}"
