"""The report's figures: ``figures/NAME.png`` palette-compressed, embedded as a ``data:`` URI, with the thesis's captions.

Pillow (the ``repro`` extra) is imported only when a figure is encoded.

Examples
--------
>>> expand_figure_numbers("5.4-5.6,4.1")
['5.4', '5.5', '5.6', '4.1']
>>> figure_numbers_from_name("fig_5_4_to_5_9_mathematical"), figure_numbers_from_name("fig_4_12_n4s4")
(['5.4', '5.5', '5.6', '5.7', '5.8', '5.9'], ['4.12'])
>>> figure_numbers_from_name("fig_rig")
[]
"""

from __future__ import annotations

import base64
import io
import re
from pathlib import Path

from qcar.repro.report.markup import escape as _e
from qcar.repro.report.sources import Sources, caption

__all__ = ["cited_figures", "compact_png", "expand_figure_numbers", "figure_block", "figure_claims", "figure_numbers_from_name",
           "panel_files"]


def expand_figure_numbers(spec: str) -> list[str]:
    """Figure numbers from a list with ranges: ``"4.3,4.8-4.9"`` -> ``['4.3', '4.8', '4.9']``.

    Parameters
    ----------
    spec : str
        Comma-separated numbers and ranges within one chapter; ``-`` alone is
        skipped (no figure of the thesis).

    Returns
    -------
    list of str
        The numbers, in order.

    Raises
    ------
    ValueError
        If a range crosses chapters or runs backwards.
    """
    out: list[str] = []
    for part in filter(None, (p.strip() for p in spec.split(","))):
        if part == "-":
            continue
        if "-" in part:
            a, b = part.split("-")
            (ca, na), (cb, nb) = a.split("."), b.split(".")
            if ca != cb or int(nb) < int(na):
                raise ValueError(f"figure range {part!r} must stay within one chapter")
            out += [f"{ca}.{n}" for n in range(int(na), int(nb) + 1)]
        else:
            out.append(part)
    return out


def figure_numbers_from_name(name: str) -> list[str]:
    """The thesis figures a file regenerates, read off its name (``fig_5_4_to_5_9_...``).

    Parameters
    ----------
    name : str
        The figure's file stem.

    Returns
    -------
    list of str
        The figure numbers (empty when the name carries none).
    """
    m = re.match(r"fig_(\d+)_(\d+)(?:_to_(\d+)_(\d+))?(?:_|$)", name)
    if not m:
        return []
    a = f"{m.group(1)}.{m.group(2)}"
    return expand_figure_numbers(f"{a}-{m.group(3)}.{m.group(4)}" if m.group(3) else a)


def compact_png(raw: bytes) -> bytes:
    """The figure re-encoded with a 256-colour palette (no dithering), deterministically.

    Line plots look the same at about 40 % of the bytes, which keeps the
    committed report small.

    Parameters
    ----------
    raw : bytes
        A PNG file's bytes.

    Returns
    -------
    bytes
        The palette PNG's bytes.
    """
    from PIL import Image

    im = Image.open(io.BytesIO(raw)).convert("RGB")
    out = io.BytesIO()
    im.quantize(colors=256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(out, format="PNG",
                                                                                           optimize=True)
    return out.getvalue()


def cited_figures(source: str) -> list[str]:
    """The figure numbers a claim's source cites: ``"§4.3.2, Fig. 4.3-4.4 and 4.8-4.9"`` -> 4.3, 4.4, 4.8, 4.9.

    Parameters
    ----------
    source : str
        A claim's ``source`` field.

    Returns
    -------
    list of str
        The numbers, ranges expanded (a malformed range is skipped).

    Examples
    --------
    >>> cited_figures("§4.3.2, Fig. 4.3-4.4 and 4.8-4.9"), cited_figures("§4.3.2, after Fig. 4.6; Table 4.1")
    (['4.3', '4.4', '4.8', '4.9'], ['4.6'])
    """
    out: list[str] = []
    for m in re.finditer(r"Figs?\.\s*(\d+\.\d+(?:\s*(?:[-–,]|and)\s*\d+\.\d+)*)", source):
        for part in re.split(r"\s*(?:,|and)\s*", m.group(1)):
            try:
                out += expand_figure_numbers(part.replace("–", "-"))
            except ValueError:
                continue
    return out


def figure_claims(name: str, numbers: list[str], ledger: dict) -> list[dict]:
    """The claims a figure bears on: computed by the stage of the same name, or citing one of its thesis figures.

    Parameters
    ----------
    name : str
        The figure's file stem.
    numbers : list of str
        The thesis figures it regenerates.
    ledger : dict
        The claims ledger (``results/claims.json``).

    Returns
    -------
    list of dict
        The ledger's rows, in its order.
    """
    wanted = set(numbers)
    return [r for r in ledger["claims"] if r["stage"] == name or wanted & set(cited_figures(r["source"]))]


def figure_block(name: str, numbers: list[str], src: Sources) -> str:
    """One figure as an embedded PNG with the thesis's captions of the figures it regenerates.

    Parameters
    ----------
    name : str
        The figure's file stem in ``src.figures_dir``.
    numbers : list of str
        The thesis figures it regenerates (their captions are quoted).
    src : Sources
        Where the figure is read from.

    Returns
    -------
    str
        The HTML ``<figure>``.

    Raises
    ------
    KeyError
        If the figure file does not exist.
    """
    path = src.figures_dir / f"{name}.png"
    if not path.exists():
        raise KeyError(f"no figure {path.name} in {src.figures_dir}")
    data = base64.b64encode(compact_png(path.read_bytes())).decode("ascii")
    caps = [f"<li>Thesis Fig. {_e(n)}: “{_e(caption(n))}”</li>" for n in numbers]
    thesis_part = (f"<ul>{''.join(caps)}</ul>" if caps else " (no figure of the thesis corresponds)")
    alone = panel_files(name, numbers, src.figures_dir)
    # Linked, not embedded: the overview already shows every panel, and embedding each again would double the page.
    links = ("<p>Each figure on its own: " + " · ".join(
        f'<a class="panel" data-panel="{_e(stem)}" href="../figures/{_e(stem)}.png">Fig. {_e(n)}</a>'
        for n, stem in alone) + "</p>") if alone else ""
    related = figure_claims(name, numbers, src.ledger())
    claims_part = ("<p>Claims: " + ", ".join(
        f'<a class="claimref" href="#claim-{_e(r["id"])}"><code>{_e(r["id"])}</code></a> '
        f'<span class="badge v-{_e(r["verdict"])}">{_e(r["verdict"])}</span>' for r in related) + "</p>") if related else ""
    return (f'<figure id="{_e(name)}" data-figure="{_e(name)}" data-numbers="{_e(" ".join(numbers))}">'
            f'<img alt="figures/{_e(name)}.png" src="data:image/png;base64,{data}">'
            f"<figcaption><code>figures/{_e(name)}.png</code>{thesis_part}{links}{claims_part}</figcaption></figure>")


def panel_files(name: str, numbers: list[str], figures_dir: Path) -> list[tuple[str, str]]:
    """The one-figure files of an overview that regenerates several thesis figures.

    An overview ``fig_5_4_to_5_9_mathematical`` has panels
    ``fig_5_4_mathematical_*.png`` ... ``fig_5_9_mathematical_*.png``: the
    number of one thesis figure, then the overview's subject.

    Parameters
    ----------
    name : str
        The overview's file stem.
    numbers : list of str
        The thesis figures it regenerates.
    figures_dir : Path
        Where the figure files are.

    Returns
    -------
    list of (str, str)
        ``(thesis figure number, file stem)`` for each panel file found, in
        the order of ``numbers``; empty for a figure of one thesis figure.
    """
    m = re.fullmatch(r"fig_\d+_\d+_to_\d+_\d+_(?P<subject>.+)", name)
    if len(numbers) < 2 or m is None:
        return []
    found = []
    for n in numbers:
        prefix = "fig_" + n.replace(".", "_") + "_" + m.group("subject") + "_"
        found += [(n, p.stem) for p in sorted(figures_dir.glob(prefix + "*.png"))]
    return found
