"""Executing the jupytext notebooks of ``notebooks/`` and rendering them, byte for byte reproducibly.

The notebooks are percent-format ``.py`` files (jupytext).  :func:`execute`
runs one in a fresh IPython kernel (nbclient) with the working directory set
to the repository root; :func:`normalise` removes everything that changes
between two runs (timings, random cell ids, kernel versions) and refuses
outputs that would (memory addresses in a repr); :func:`to_html` renders the
executed notebook with markdown-it-py and Pygments (no nbconvert), with every
formula converted to MathML at build time (:func:`latex_to_mathml`), so the page
needs no script and no network; a code cell tagged ``answers`` (the answers
to a notebook's exercises) is rendered closed, in a ``<details>`` element.
Inside a notebook, :func:`setup` applies the project's figure style and returns
whether the fast variant was asked for (``QCAR_NOTEBOOK_FAST=1``, used by the
tests), and :func:`check_table` sets the values the notebook computed next to
the pipeline's and the thesis's, with the ledger's verdicts.

Examples
--------
>>> import nbformat
>>> nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("1 + 1")])
>>> nb.cells[0].outputs = [nbformat.v4.new_output("execute_result", {"text/plain": "2"}, execution_count=1)]
>>> nb.cells[0].metadata["execution"] = {"iopub.execute_input": "2026-01-01T00:00:00Z"}
>>> clean = normalise(nb, name="demo")
>>> clean.cells[0].id, dict(clean.cells[0].metadata)
('demo-1', {})
>>> "<pre" in to_html(clean, title="demo")
True
>>> latex_to_mathml("x^2", display=False)
'<math xmlns="http://www.w3.org/1998/Math/MathML" display="inline"><mrow><msup><mi>x</mi><mn>2</mn></msup></mrow></math>'
"""

from __future__ import annotations

import base64
import copy
import html
import os
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

from qcar.repro import paths, results

if TYPE_CHECKING:   # the repro extra, imported where used (qcar.repro's rule)
    import nbformat

__all__ = ["CSS", "FAST_ENV", "KERNEL", "NotebookMathError", "NotebookOutputError", "OUTPUT_WIDTH", "ANSWERS_TAG",
           "check_table", "claims_table", "execute", "fast",
           "latex_to_mathml", "normalise", "read", "setup", "sources", "title", "to_html", "val", "write"]

FAST_ENV = "QCAR_NOTEBOOK_FAST"
# Characters of a code or output line that show without scrolling in an 800 px window.
OUTPUT_WIDTH = 90
KERNEL = "python3"
# A repr with a memory address differs between runs: refuse it rather than strip it.
_ADDRESS = re.compile(r" at 0x[0-9a-fA-F]+")
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
# Operator names latex2mathml does not know; it would pass them through as ``<mi>\arg</mi>``.
_OPERATOR_NAMES = re.compile(r"\\(arg)(?![A-Za-z])")
# Function names latex2mathml writes as <mi>, which a browser sets flush against the argument
# ("lnOS"); TeX puts a thin space there (not before a parenthesis, and not inside the base of a
# script, where a third child would break the <msup>).
_FUNCTION_NAME = re.compile(r"(?<!<msup>)(?<!<msub>)(?<!<msubsup>)"
                            r"(<mi>(?:sin|cos|tan|cot|sec|csc|sinh|cosh|tanh|ln|log|exp|dim|ker|deg|hom)</mi>)"
                            r"(?=<m(?:i|n|row|frac|sqrt|sub|sup|subsup)\b)")


# Cell metadata that comes from the source, not from the run: kept by normalise.
_KEPT_METADATA = ("tags", "jupyter")
# The tag of a code cell holding the answers to exercises: rendered closed, in a <details> element.
ANSWERS_TAG = "answers"


class NotebookOutputError(ValueError):
    """An output that would make the executed notebook differ between runs."""


class NotebookMathError(ValueError):
    """A formula of a notebook that does not convert to MathML."""


def sources() -> list[Path]:
    """The notebook sources, ``notebooks/*.py``, in name order.

    Returns
    -------
    list of Path
        The files.
    """
    return sorted(paths.NOTEBOOKS.glob("*.py"))


def fast() -> bool:
    """Whether the fast (test) variant is asked for: ``QCAR_NOTEBOOK_FAST=1``.

    Returns
    -------
    bool
        True unless the variable is unset, empty or ``0``.
    """
    return os.environ.get(FAST_ENV, "") not in ("", "0")


def setup() -> bool:
    """Call at the top of a notebook: project figure style, stable PNGs; returns :func:`fast`.

    Sets the inline backend to PNG without the ``Software`` metadata entry and
    applies :data:`qcar.repro.plotting.STYLE` globally, so inline figures look like
    the pipeline's and their bytes do not depend on the matplotlib build.

    Returns
    -------
    bool
        Whether the fast variant was asked for.
    """
    import matplotlib
    import numpy as np

    from qcar.repro import plotting

    matplotlib.rcParams.update(plotting.STYLE)
    np.set_printoptions(precision=6, suppress=False, linewidth=OUTPUT_WIDTH)
    try:
        from IPython import get_ipython
        ip = get_ipython()
    except ImportError:  # pragma: no cover - IPython is a dependency
        ip = None
    if ip is not None:
        ip.run_line_magic("matplotlib", "inline")
        ip.run_line_magic("config", "InlineBackend.figure_formats = ['png']")
        ip.run_line_magic("config", "InlineBackend.print_figure_kwargs = "
                                    "{'bbox_inches': 'tight', 'metadata': {'Software': None}}")
        matplotlib.rcParams.update(plotting.STYLE)
    return fast()


def read(path: Path) -> nbformat.NotebookNode:
    """A jupytext percent-format ``.py`` notebook as an nbformat v4 notebook.

    Parameters
    ----------
    path : Path
        The notebook source.

    Returns
    -------
    nbformat.NotebookNode
        The notebook, not executed.
    """
    import jupytext
    return jupytext.read(path)


def execute(nb: nbformat.NotebookNode, *, fast_variant: bool, timeout_s: float = 600.0,
            cwd: Path = paths.ROOT) -> nbformat.NotebookNode:
    """Run every cell in a fresh kernel, with ``QCAR_NOTEBOOK_FAST`` set for the run.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The notebook (not changed; a copy is executed).
    fast_variant : bool
        Whether to run the fast (test) variant.
    timeout_s : float
        Time limit per cell, in seconds.
    cwd : Path
        The kernel's working directory (the checkout).

    Returns
    -------
    nbformat.NotebookNode
        The executed copy.

    Raises
    ------
    nbclient.exceptions.CellExecutionError
        If a cell raises (raised by nbclient).
    """
    from nbclient import NotebookClient

    nb = copy.deepcopy(nb)
    saved = os.environ.get(FAST_ENV)
    os.environ[FAST_ENV] = "1" if fast_variant else "0"
    os.environ.setdefault("MPLBACKEND", "agg")
    try:
        NotebookClient(nb, kernel_name=KERNEL, timeout=timeout_s, allow_errors=False,
                       resources={"metadata": {"path": str(cwd)}}).execute()
    finally:
        if saved is None:
            os.environ.pop(FAST_ENV, None)
        else:
            os.environ[FAST_ENV] = saved
    return nb


def normalise(nb: nbformat.NotebookNode, *, name: str) -> nbformat.NotebookNode:
    """A copy without run-dependent fields: cell ids ``<name>-<i>``, no kernel metadata.

    Of a cell's metadata only what the source sets is kept: its ``tags`` and
    ``jupyter`` (collapsed input or output) entries.

    Consecutive outputs of one stream are merged (where the kernel splits them
    depends on timing).

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The executed notebook.
    name : str
        The notebook's name, the prefix of the cell ids.

    Returns
    -------
    nbformat.NotebookNode
        The normalised, validated copy.

    Raises
    ------
    NotebookOutputError
        If an output text holds a memory address (end the line with ``;`` or
        call ``plt.show()``).
    """
    import nbformat

    nb = copy.deepcopy(nb)
    nb.metadata = nbformat.from_dict({
        "kernelspec": {"display_name": "Python 3", "language": "python", "name": KERNEL},
        "language_info": {"name": "python"},
    })
    for i, cell in enumerate(nb.cells, start=1):
        cell.id = f"{name}-{i}"
        # tags and the collapsed state are part of the source (an answers cell stays hidden)
        cell.metadata = nbformat.from_dict({k: cell.metadata[k] for k in _KEPT_METADATA if k in cell.metadata})
        if "outputs" in cell:
            cell.outputs = _coalesce_streams(cell.outputs)
        for out in cell.get("outputs", []):
            if "metadata" in out:
                out.metadata = nbformat.from_dict({})
            texts = [out.get("text", "")] + [v for k, v in out.get("data", {}).items() if k.startswith("text/")]
            for t in texts:
                t = "".join(t) if isinstance(t, list) else t
                if _ADDRESS.search(t):
                    raise NotebookOutputError(f"{name}, cell {i}: output has a memory address: "
                                              f"{_ADDRESS.search(t).group(0)!r} in {t[:120]!r}")
    nbformat.validate(nb)
    return nb


def latex_to_mathml(tex: str, *, display: bool) -> str:
    """One LaTeX formula as a MathML ``<math>`` element (latex2mathml), checked to be complete.

    latex2mathml does not raise on everything it cannot do: an unknown command
    comes out as text (``<mi>\\foo</mi>``) and a ``<`` or ``&`` it does not
    escape makes the markup invalid.  Both are refused here, so that a formula
    either renders or stops the build.

    Parameters
    ----------
    tex : str
        The formula, without its ``$`` delimiters.
    display : bool
        A display formula (``display="block"``) rather than one in the text.

    Returns
    -------
    str
        The ``<math>`` element.

    Raises
    ------
    NotebookMathError
        If latex2mathml fails, or its output is not well-formed XML or still
        holds a LaTeX command.
    """
    import xml.etree.ElementTree as ET

    from latex2mathml.converter import convert

    try:
        out = convert(_OPERATOR_NAMES.sub(r"\\operatorname{\1}", tex), display="block" if display else "inline")
    except Exception as exc:   # latex2mathml has no common base class for its errors
        raise NotebookMathError(f"latex2mathml failed: {type(exc).__name__}: {exc}") from exc
    try:
        root = ET.fromstring(out)
    except ET.ParseError as exc:
        raise NotebookMathError(f"the MathML is not well-formed ({exc})") from exc
    left = sorted({m for t in root.itertext() for m in re.findall(r"\\[A-Za-z]+", t)})
    if left:
        raise NotebookMathError(f"not converted: {', '.join(left)}")
    return _FUNCTION_NAME.sub(r'\1<mspace width="0.167em" />', out)


def _math_rule(display: bool):
    """A markdown-it render rule writing a formula as MathML; ``env["where"]`` names the cell in an error."""
    def rule(self, tokens, idx, options, env) -> str:
        tex = tokens[idx].content
        try:
            mathml = latex_to_mathml(tex, display=display)
        except NotebookMathError as exc:
            raise NotebookMathError(f"{env.get('where', 'markdown')}: formula {tex.strip()!r}: {exc}") from exc
        return f"<div class=\"math\">{mathml}</div>\n" if display else mathml
    return rule


def _markdown():
    from markdown_it import MarkdownIt
    from mdit_py_plugins.dollarmath import dollarmath_plugin

    md = MarkdownIt("commonmark", {"html": True}).use(dollarmath_plugin).enable("table")
    md.add_render_rule("math_inline", _math_rule(display=False))
    md.add_render_rule("math_block", _math_rule(display=True))
    md.add_render_rule("math_block_label", _math_rule(display=True))
    return md


def _join(x: Any) -> str:
    return "".join(x) if isinstance(x, list) else str(x)


def _output_html(out: dict[str, Any], md, where: str) -> str:
    kind = out.get("output_type")
    if kind == "stream":
        cls = "stderr" if out.get("name") == "stderr" else "stdout"
        return f"<pre class=\"output {cls}\">{html.escape(_ANSI.sub('', _join(out.get('text', ''))))}</pre>\n"
    if kind == "error":
        tb = _ANSI.sub("", "\n".join(out.get("traceback", [])))
        return f"<pre class=\"output error\">{html.escape(tb)}</pre>\n"
    data = out.get("data", {})
    if "image/png" in data:
        b64 = _join(data["image/png"]).replace("\n", "")
        base64.b64decode(b64, validate=True)
        return f"<img class=\"output\" alt=\"figure\" src=\"data:image/png;base64,{b64}\">\n"
    if "text/html" in data:
        return f"<div class=\"output html\">{_join(data['text/html'])}</div>\n"
    if "text/markdown" in data:
        return f"<div class=\"output markdown\">{md.render(_join(data['text/markdown']), {'where': where})}</div>\n"
    if "text/plain" in data:
        return f"<pre class=\"output\">{html.escape(_join(data['text/plain']))}</pre>\n"
    return ""


CSS = """
body { max-width: 60rem; margin: 2rem auto; padding: 0 1rem; font-family: Georgia, serif; line-height: 1.5; color: #222; }
pre, code { font-family: Menlo, Consolas, monospace; font-size: 0.85rem; }
.cell { margin: 1rem 0; }
.input .highlight { background: #f6f8fa; border-left: 3px solid #4a7ab5; padding: 0.4rem 0.8rem; overflow-x: auto; }
.input .highlight pre { margin: 0; }
pre.output { background: #fff; border-left: 3px solid #ccc; padding: 0.4rem 0.8rem; overflow-x: auto; margin: 0.3rem 0; }
pre.stderr { border-left-color: #d9a400; }
pre.error { border-left-color: #c00; }
img.output { max-width: 100%; }
table { border-collapse: collapse; margin: 0.5rem 0; }
th, td { border: 1px solid #ccc; padding: 0.2rem 0.5rem; text-align: left; }
.prompt { color: #888; font-size: 0.75rem; font-family: Menlo, Consolas, monospace; }
math { font-family: "STIX Two Math", "Latin Modern Math", "Cambria Math", math; }
div.math { overflow-x: auto; overflow-y: hidden; }
div.output.markdown { overflow-x: auto; }
td:first-child { overflow-wrap: anywhere; }
details.answers { border-top: 1px solid #c9d6e8; border-bottom: 1px solid #c9d6e8; padding: 0.3rem 0; margin: 1rem 0; }
details.answers summary { cursor: pointer; color: #4a7ab5; font-weight: bold; padding: 0 0.8rem; }
"""


def to_html(nb: nbformat.NotebookNode, *, title: str, name: str | None = None) -> str:
    """A self-contained HTML page of an executed notebook: figures inline, formulas as MathML.

    The page loads nothing: no script, style sheet or font from elsewhere.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The executed notebook.
    title : str
        The page title.
    name : str, optional
        The notebook's name, for error messages (default: the title).

    Returns
    -------
    str
        The HTML page.

    Raises
    ------
    NotebookMathError
        If a formula of a Markdown cell or of a Markdown output does not convert
        (:func:`latex_to_mathml`); the message names the notebook, the cell
        (counted from 1, as the cell ids of :func:`normalise`) and the formula.
    """
    from pygments import highlight
    from pygments.formatters import HtmlFormatter
    from pygments.lexers import PythonLexer

    md = _markdown()
    fmt = HtmlFormatter(cssclass="highlight")
    parts = []
    for i, cell in enumerate(nb.cells, start=1):
        where = f"{name or title}, cell {i}"
        src = _join(cell.source)
        if cell.cell_type == "markdown":
            parts.append(f"<div class=\"cell markdown\">\n{md.render(src, {'where': where})}</div>\n")
        elif cell.cell_type == "code":
            count = cell.get("execution_count")
            prompt = f"<div class=\"prompt\">In [{count if count is not None else ' '}]:</div>\n"
            body = "".join(_output_html(o, md, f"{where} (output)") for o in cell.get("outputs", []))
            cell_html = (f"<div class=\"cell code\">\n{prompt}<div class=\"input\">"
                         f"{highlight(src, PythonLexer(), fmt)}</div>\n{body}</div>\n")
            if ANSWERS_TAG in cell.get("metadata", {}).get("tags", []):
                cell_html = (f"<details class=\"answers\">\n<summary>Answers (click to open)</summary>\n"
                             f"{cell_html}</details>\n")
            parts.append(cell_html)
        else:
            parts.append(f"<pre class=\"raw\">{html.escape(src)}</pre>\n")
    return (
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        f"<title>{html.escape(title)}</title>\n<style>{CSS}{fmt.get_style_defs('.highlight')}\n</style>\n"
        "</head>\n<body>\n"
        + "".join(parts) + "</body>\n</html>\n"
    )


def write(nb: nbformat.NotebookNode, ipynb: Path, html_path: Path, *, title: str) -> None:
    """Write the executed notebook (sorted-key JSON) and its HTML rendering.

    The page is rendered first, so a formula that does not convert leaves
    both files as they were.

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The executed, normalised notebook.
    ipynb : Path
        The ``.ipynb`` file to write (its folder is created).
    html_path : Path
        The HTML file to write.
    title : str
        The page title.

    Raises
    ------
    NotebookMathError
        If a formula does not convert (raised by :func:`to_html`, named after
        ``ipynb``'s stem).
    """
    import nbformat

    page = to_html(nb, title=title, name=ipynb.stem)
    results.write_bytes(ipynb, (nbformat.writes(nb) + "\n").encode("utf-8"))
    results.write_bytes(html_path, page.encode("utf-8"))


def claims_table(ids_or_prefixes: list[str]) -> str:
    """A Markdown table of the ledger rows (``results/claims.json``) whose id starts with one of the prefixes.

    The verdicts are the ones ``analysis/claims.py`` computed; nothing is re-judged here.

    Parameters
    ----------
    ids_or_prefixes : list of str
        Claim ids, or prefixes of them.

    Returns
    -------
    str
        The table (claim, source, thesis, reproduced, range, verdict).
    """
    from qcar.repro import results

    rows = [r for r in results.read_json(paths.CLAIMS_JSON)["claims"]
            if any(r["id"].startswith(p) for p in ids_or_prefixes)]

    from qcar.repro.claims import _short as short, range_text   # the ledger's own formats (as in the report)

    def reproduced(r: dict) -> str:
        if r.get("surrogate_value") is not None:
            return f"{short(r['surrogate_value'])} (simulated surrogate)"
        return short(r["reproduced_value"])

    return results.markdown_table(["claim", "source", "thesis", "reproduced", "range the inputs allow", "verdict"],
                                  [[r["id"], r["source"], short(r["thesis_value"]), reproduced(r), range_text(r),
                                    f"**{r['verdict']}**"] for r in rows])


def _cell(v: Any, n: int = 3) -> str:
    """A value short enough for a table cell: 4 significant digits, at most ``n`` entries of a list."""
    if v is None:
        return "–"
    if isinstance(v, (list, tuple)) or getattr(v, "ndim", 0) > 0:
        import numpy as np
        flat = np.ravel(np.array(v, dtype=object))
        body = ", ".join(_cell(x) for x in flat[:n])
        return f"[{body}{f', … ({flat.size})' if flat.size > n else ''}]"
    if isinstance(v, bool) or getattr(v, "dtype", None) == bool:
        return str(bool(v))
    try:
        x = float(v)
    except (TypeError, ValueError):
        return str(v)
    return "∞" if x == float("inf") else f"{x:.4g}"


def _difference(a: Any, b: Any, rtol: float) -> str:
    """How a value computed in a notebook compares with the pipeline's: "=" within ``rtol``, else the
    largest relative difference (or "≠" for values that are not numbers)."""
    import numpy as np
    if np.asarray(a).dtype == bool or np.asarray(b).dtype == bool:   # a verdict, not a quantity
        return "=" if np.array_equal(np.asarray(a), np.asarray(b)) else "**≠**"
    try:
        x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    except (TypeError, ValueError):
        return "=" if a == b else "**≠**"
    if x.shape != y.shape:
        return "**≠** (shape)"
    if np.allclose(x, y, rtol=rtol, atol=0.0, equal_nan=True):
        return "="
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.abs(x - y) / np.abs(y)
    if not np.all(np.isfinite(rel)):
        return "**≠**"
    return f"{np.max(rel):.2g}"


def _entries_differing(a: Any, b: Any, rtol: float) -> tuple[int, int] | None:
    """How many entries of two equally long numeric lists (more than 3) differ, of how many."""
    import numpy as np
    try:
        x, y = np.ravel(np.asarray(a, dtype=float)), np.ravel(np.asarray(b, dtype=float))
    except (TypeError, ValueError):
        return None
    if x.size != y.size or x.size <= 3:
        return None
    return int(np.sum(~np.isclose(x, y, rtol=rtol, atol=rtol))), int(x.size)


def check_table(here: dict[str, Any], *, rtol: float = 1e-6) -> str:
    """The closing check of a notebook: each claim's value computed in the notebook next to the pipeline's and the thesis's.

    Rows are the ledger rows of ``results/claims.json`` named in ``here``, in
    that order; the verdict column is the ledger's (``analysis/claims.py``),
    nothing is re-judged.  The last column compares the notebook's value with
    the pipeline's: "=" (numbers to ``rtol``), else the largest relative
    difference, or "≠".  It moves off "=" when a reader changes a parameter,
    or where the notebook runs a shorter or noise-free version of the
    pipeline's experiment.

    Parameters
    ----------
    here : dict
        Claim id to the value the notebook computed (``None``: not recomputed
        here, e.g. a long simulation the pipeline runs).
    rtol : float
        Relative tolerance of the comparison with the pipeline's value.

    Returns
    -------
    str
        A Markdown table (claim, thesis, pipeline, here, here vs pipeline, verdict).

    Raises
    ------
    KeyError
        If a claim id is not in the ledger (the message names it).
    """
    from qcar.repro import results

    ledger = {r["id"]: r for r in results.read_json(paths.CLAIMS_JSON)["claims"]}
    missing = [k for k in here if k not in ledger]
    if missing:
        raise KeyError(f"not a claim of {paths.CLAIMS_JSON.name}: {', '.join(missing)}")
    rows = []
    for cid, value in here.items():
        r = ledger[cid]
        piped = r["surrogate_value"] if r.get("surrogate_value") is not None else r["reproduced_value"]
        same = "–" if value is None or piped is None else _difference(value, piped, rtol)
        unit = "" if r["unit"] in ("-", "") else f" [{r['unit']}]"
        thesis_cell = _cell(r["thesis_value"])
        n_differ = _entries_differing(r["thesis_value"], piped, rtol)
        if n_differ is not None:
            thesis_cell += f" ({n_differ[0]}/{n_differ[1]} entries ≠ pipeline)"
        rows.append([f"`{cid}`{unit}", thesis_cell, _cell(piped), _cell(value), same,
                     f"**{r['verdict']}**"])
    return results.markdown_table(["claim", "thesis", "pipeline", "here", "here vs pipeline", "verdict"], rows)


def val(x: Any) -> Any:
    """A result leaf's value: ``x["value"]`` for the ``{"value", "note"}`` form the stages write, else ``x``.

    Parameters
    ----------
    x : Any
        A node of a result file's values.

    Returns
    -------
    Any
        Its value.
    """
    return x["value"] if isinstance(x, dict) and "value" in x else x


def title(src: Path) -> str:
    """The notebook's title: its first Markdown heading (``# ...``), else the file name.

    Parameters
    ----------
    src : Path
        The notebook source.

    Returns
    -------
    str
        The title.
    """
    for cell in read(src).cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return src.stem


def _coalesce_streams(outputs: list) -> list:
    """Merge consecutive stream outputs of the same stream.

    The kernel flushes stdout on a timer, so where one ``print`` ends and the
    next message starts depends on timing; the merged text does not.
    """
    merged: list = []
    for out in outputs:
        if (out.get("output_type") == "stream" and merged and merged[-1].get("output_type") == "stream"
                and merged[-1].get("name") == out.get("name")):
            merged[-1]["text"] = _join(merged[-1]["text"]) + _join(out["text"])
        else:
            merged.append(copy.deepcopy(out))
    for out in merged:
        if out.get("output_type") == "stream":
            out["text"] = _join(out["text"])
    return merged
