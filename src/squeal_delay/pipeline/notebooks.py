"""Executing the parameterized notebooks (papermill) and assembling the HTML report (nbconvert).

Executed notebooks are normalized so that two builds give identical files: papermill's times and
paths and the execution timestamps are removed, and cell ids are numbered in order.
The report is one HTML page with inline style and images as data URIs: it fetches nothing.
"""

from __future__ import annotations

import contextlib
import html
import os
import re
import sys
from collections.abc import Sequence
from pathlib import Path

from squeal_delay.io import json_text, write_text
from squeal_delay.pipeline.kernel import warm_kernel_manager
from squeal_delay.pipeline.scorecard import scorecard_css

__all__ = [
    "normalize_notebook",
    "execute_notebook",
    "notebook_body_html",
    "parameters_html",
    "inline_svgs",
    "section_headings",
    "contents_html",
    "build_report",
    "show_figure",
    "REPORT_CSS",
]

_VOLATILE_PAPERMILL_KEYS = ("start_time", "end_time", "duration", "input_path", "output_path", "environment_variables")


def normalize_notebook(nb):
    """Strip run-specific metadata (times, durations, paths) and number the cell ids; returns ``nb``."""
    pm = nb.metadata.get("papermill", {})
    for key in _VOLATILE_PAPERMILL_KEYS:
        pm.pop(key, None)
    for index, cell in enumerate(nb.cells):
        cell["id"] = f"cell-{index:03d}"
        cell.metadata.pop("execution", None)
        cpm = cell.metadata.get("papermill")
        if cpm is not None:
            for key in ("start_time", "end_time", "duration", "exception", "status"):
                cpm.pop(key, None)
            if not cpm:
                cell.metadata.pop("papermill")
    return nb


def show_figure(svg_path, caption: str | None = None) -> None:
    """In a notebook: the figure at ``svg_path`` and under it its ``caption`` (as text; markup is escaped).

    The notebooks' captions are the ones ``snakemake --report`` shows (:mod:`squeal_delay.pipeline.captions`);
    a notebook run on its own, without them, shows the figure alone.
    """
    from IPython.display import HTML, SVG, display

    display(SVG(filename=str(svg_path)))
    if caption:
        display(HTML(f'<p class="caption">{html.escape(caption)}</p>'))


def execute_notebook(source, output, parameters: dict) -> Path:
    """Run ``source`` with papermill, injecting ``parameters``; write the normalized result to ``output``.

    The kernel is this interpreter's ``python3``, started in a warm worker (:mod:`squeal_delay.pipeline.kernel`).
    Nothing is left at ``output`` if execution fails.
    """
    import nbformat
    import papermill

    output = Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    tmp = output.with_name(f".{output.name}.partial.ipynb")
    # The kernel is started as `python`; make that this environment's interpreter.
    os.environ["PATH"] = os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", "")
    try:
        papermill.execute_notebook(
            str(source),
            str(tmp),
            parameters=parameters,
            kernel_name="python3",
            progress_bar=False,
            log_output=True,
            request_save_on_cell_execute=False,  # written once, when done: a save after every cell took 0.1 s
            kernel_manager_class=warm_kernel_manager(),  # the kernel in a warm worker, its imports made
        )
        nb = normalize_notebook(nbformat.read(tmp, as_version=4))
        write_text(output, nbformat.writes(nb) + "\n")
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
    return output


def notebook_body_html(path) -> str:
    """The notebook's outputs and Markdown as an HTML fragment (code cells' input hidden)."""
    import nbformat
    from nbconvert import HTMLExporter

    nb = nbformat.read(path, as_version=4)
    exporter = HTMLExporter(
        template_name="basic", exclude_input=True, exclude_input_prompt=True, exclude_output_prompt=True
    )
    body, _ = exporter.from_notebook_node(nb)
    return body


#: Inline style of the report (nothing is fetched).
REPORT_CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; max-width: 62rem;
       margin: 2rem auto; padding: 0 1rem; line-height: 1.45; color: #1d1d1f; }
h1, h2, h3 { line-height: 1.2; }
table { border-collapse: collapse; margin: 0.8rem 0; font-size: 0.85rem; display: block; overflow-x: auto; }
th, td { border: 1px solid #ccc; padding: 0.2rem 0.45rem; text-align: right; }
th { background: #f3f3f3; }
img, svg.figure { max-width: 100%; height: auto; display: block; }
p.caption { font-size: 0.88rem; color: #444; margin: 0.2rem 0 1.2rem; }
pre { background: #f7f7f7; padding: 0.6rem; overflow-x: auto; font-size: 0.8rem; }
nav#contents { border: 1px solid #ddd; padding: 0.4rem 1rem; margin: 1rem 0; }
nav#contents h3 { margin: 0.6rem 0 0.2rem; font-size: 0.95rem; }
nav#contents ol { margin: 0.2rem 0; }
nav#contents ol ol { font-size: 0.88rem; }
a.to-contents { font-size: 0.8rem; }
a.anchor-link { opacity: 0; text-decoration: none; margin-left: 0.3rem; }
h1:hover > a.anchor-link, h2:hover > a.anchor-link, a.anchor-link:focus { opacity: 0.6; }
section.notebook { border-top: 2px solid #ddd; margin-top: 2rem; }
.jp-OutputPrompt, .jp-InputPrompt, .prompt { display: none; }
"""


_SVG_IMG = re.compile(r'<img\b[^>]*?\bsrc="data:image/svg\+xml;base64,([A-Za-z0-9+/=\s]+)"[^>]*>')
_UNSAFE_SVG = re.compile(r"""<script|<foreignObject|<[^>]*\son[a-z]+\s*=|<[^>]*=\s*["']\s*javascript:""", re.I)


def inline_svgs(body: str, id_prefix: str = "figure") -> str:
    """Put each SVG figure that nbconvert embeds as a base64 ``<img>`` into the page as SVG markup, so its text
    is sharp and searchable (nbconvert's own inline option passes SVG through an HTML sanitizer that drops it).
    Each figure's ids, and the references to them, get the prefix ``<id_prefix><k>-``, so they are unique in the page.

    The figures are the pipeline's matplotlib SVGs, whose text matplotlib escapes; anything that could run
    (script, event attributes, foreignObject) is refused all the same."""
    import base64

    count = iter(range(1, 1 << 30))

    def inline(match: re.Match) -> str:
        svg = base64.b64decode(match.group(1)).decode("utf-8")
        svg = svg[svg.index("<svg") :]
        svg = re.sub(r"<metadata>.*?</metadata>", "", svg, flags=re.S)
        if _UNSAFE_SVG.search(svg):
            raise ValueError("an SVG figure holds script or event attributes; it is not put into the report")
        # matplotlib numbers its ids per file (figure_1, axes_1, ...): make them the page's own
        prefix, ids = f"{id_prefix}{next(count)}-", set(re.findall(r'\sid="([^"]+)"', svg))
        svg = re.sub(
            r'(\sid="|url\(#|href="#)([^")]+)',
            lambda m: m.group(1) + (prefix if m.group(2) in ids else "") + m.group(2),
            svg,
        )
        return svg.replace("<svg ", '<svg role="img" class="figure" ', 1)

    return _SVG_IMG.sub(inline, body)


_HEADING = re.compile(r'<h([12]) id="([^"]*)">(.*?)<a class="anchor-link" href="#[^"]*">¶</a></h\1>', re.S)


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")[:60].strip("-") or "section"


def section_headings(body: str, name: str) -> tuple[str, list[tuple[int, str, str]]]:
    """Give the h1/h2 headings of a notebook's HTML ``body`` ids unique in the report (``<name>--<slug>``;
    nbconvert's own are percent-encoded text that can repeat across notebooks); returns the new body and the
    headings as (level, id, text)."""
    found: list[tuple[int, str, str]] = []
    used: set[str] = set()

    def rename(match: re.Match) -> str:
        level, inner = int(match.group(1)), match.group(3)
        text = html.unescape(re.sub(r"<[^>]+>", "", inner)).strip()
        anchor = base = f"{name}--{_slug(text)}"
        k = 2
        while anchor in used:
            anchor, k = f"{base}-{k}", k + 1
        used.add(anchor)
        found.append((level, anchor, text))
        return f'<h{level} id="{anchor}">{inner}<a class="anchor-link" href="#{anchor}">¶</a></h{level}>'

    body = body.replace('id="cell-id=', f'id="{name}--cell-')  # nbconvert's cell ids repeat across notebooks
    return _HEADING.sub(rename, body), found


def contents_html(
    groups: Sequence[tuple[str, Sequence[tuple[str, list]]]],
    lead: Sequence[tuple[str, str]],
    tail: Sequence[tuple[str, str]] = (),
) -> str:
    """The report's table of contents: the ``lead`` links (id, text), then each group (title, sections),
    a section being (its id, its headings from :func:`section_headings`): its h1 as the entry, h2s below;
    then the ``tail`` links."""
    e = html.escape
    out = ['<nav id="contents" aria-label="Contents"><h2>Contents</h2><ol>']
    out += [f'<li><a href="#{e(i)}">{e(t)}</a></li>' for i, t in lead]
    out.append("</ol>")
    for title, sections in groups:
        out.append(f"<h3>{e(title)}</h3><ol>")
        for section_id, headings in sections:
            top = next((t for level, _, t in headings if level == 1), section_id)
            subs = "".join(f'<li><a href="#{e(i)}">{e(t)}</a></li>' for level, i, t in headings if level == 2)
            out.append(f'<li><a href="#{e(section_id)}">{e(top)}</a>' + (f"<ol>{subs}</ol>" if subs else "") + "</li>")
        out.append("</ol>")
    out += [f'<p><a href="#{e(i)}">{e(t)}</a></p>' for i, t in tail]
    out.append("</nav>")
    return "".join(out)


def parameters_html(specs: dict) -> str:
    """The report's first-screen box: the mode used (and whether it is the paper's), the assumptions, the sheet."""
    mode = specs["mode"]
    sim = specs["simulation"]
    c = sim.contact.contact
    e = sim.excitation
    paper = specs["is_paper_mode"]
    verdict = (
        "the paper's example mode (Sec. 3.1)"
        if paper
        else "<strong>not the paper's mode</strong>: the scorecard marks the claims about the paper's mode as not "
        "applicable, and Table 1 and the simulations are for this mode"
    )
    rows = [
        (
            "mode of Eq. (1)",
            f"f_n = {mode.natural_frequency_hz:g} Hz, &zeta; = {mode.damping_ratio:g}, "
            f"k_n = {mode.coupling_per_s2:g} 1/s&sup2; (n = {mode.damping_rate_1_s:.6g} 1/s): {verdict}",
        ),
        (
            "simulation",
            f"RK4, dt = {sim.dt_s:g} s, {html.escape(sim.history)} history; pulse {e.amplitude_m_s2:g} m/s&sup2; "
            f"from {e.start_s:g} s for {e.width_s:g} s (assumed)",
        ),
        (
            "contact separation",
            f"N0 = {c.normal_force_N:g} N; &mu; = {c.friction_coefficient:g} and "
            f"m = {c.modal_mass_kg:g} kg assumed (the paper gives neither)",
        ),
        ("mode sheet", html.escape(str(specs["mode_sheet"].path))),
    ]
    body = "".join(
        f'<tr><th style="text-align:left">{k}</th><td style="text-align:left">{v}</td></tr>' for k, v in rows
    )
    return f'<section id="parameters"><h2>Parameters used</h2><table>{body}</table></section>'


def build_report(
    notebooks: Sequence,
    output,
    title: str,
    config: dict,
    specs: dict | None = None,
    extensions: Sequence[str] = (),
) -> Path:
    """Join the executed notebooks into one self-contained page at ``output``, ending with the config.

    ``specs`` (mode, simulation, mode_sheet, is_paper_mode) give the parameters box of the first screen. The
    table of contents lists the notebooks in the order given: the scorecard first, then the paper's sections,
    then under "Beyond the paper" the notebooks named (by stem) in ``extensions``."""

    sections, paper, beyond, lead = [], [], [], [("parameters", "Parameters used")] if specs is not None else []
    for path in notebooks:
        name = Path(path).stem
        body, headings = section_headings(inline_svgs(notebook_body_html(path), f"{name}--figure"), name)
        sections.append(
            f'<section class="notebook" id="{html.escape(name)}">\n{body}\n'
            '<p><a class="to-contents" href="#contents">back to the contents</a></p></section>'
        )
        if name == "scorecard":
            lead.append((name, next((t for level, _, t in headings if level == 1), "Scorecard")))
        else:
            (beyond if name in extensions else paper).append((name, headings))
    versions = _versions()
    contents = contents_html(
        [("The paper, section by section", paper), ("Beyond the paper", beyond)],
        lead,
        [("provenance", "Configuration and software")],
    )
    page = "\n".join(
        [
            "<!DOCTYPE html>",
            '<html lang="en">',
            "<head>",
            '<meta charset="utf-8">',
            '<meta name="viewport" content="width=device-width, initial-scale=1">',
            f"<title>{html.escape(title)}</title>",
            f"<style>{REPORT_CSS}\n{scorecard_css()}</style>",
            "</head>",
            "<body>",
            f"<h1>{html.escape(title)}</h1>",
            "<p>Reproduction and extension of G.X. Chen, Q.Y. Liu, X.S. Jin, Z.R. Zhou, <em>Stability analysis of a "
            "squealing vibration model with time delay</em>, J. Sound Vib. 311 (2008) 516&ndash;536. Every number "
            "below was computed by the pipeline from the configuration at the end of this page.</p>",
            parameters_html(specs) if specs is not None else "",
            contents,
            *sections,
            '<section class="notebook" id="provenance"><h2>Configuration and software</h2>',
            f"<pre>{html.escape(json_text(config))}</pre>",
            "<table><tr><th>package</th><th>version</th></tr>"
            + "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>" for k, v in versions.items())
            + "</table></section>",
            "</body>",
            "</html>",
        ]
    )
    return write_text(output, page + "\n")


def _versions() -> dict[str, str]:
    from importlib.metadata import PackageNotFoundError, version

    out = {"python": sys.version.split()[0]}
    for name in ("squeal-delay", "numpy", "scipy", "pandas", "matplotlib", "snakemake", "papermill", "nbconvert"):
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = "not installed"
    return out
