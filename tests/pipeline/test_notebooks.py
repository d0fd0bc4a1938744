"""Normalized notebooks carry no times, durations or paths; the report page fetches nothing."""

import re

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_notebook

from squeal_delay.pipeline.notebooks import build_report, normalize_notebook


def executed_like_papermill():
    nb = new_notebook(cells=[new_code_cell("1 + 1"), new_code_cell("print('x')")])
    nb.metadata["papermill"] = {
        "start_time": "2026-01-01T00:00:00",
        "end_time": "2026-01-01T00:00:05",
        "duration": 5.0,
        "input_path": "/home/a/nb.ipynb",
        "output_path": "/tmp/o.ipynb",
        "parameters": {"x": 1},
    }
    for cell in nb.cells:
        cell.metadata["execution"] = {"iopub.execute_input": "2026-01-01T00:00:01"}
        cell.metadata["papermill"] = {
            "start_time": "t",
            "end_time": "t",
            "duration": 0.1,
            "status": "completed",
            "exception": False,
        }
    return nb


def test_normalize_removes_times_and_paths():
    nb = normalize_notebook(executed_like_papermill())
    text = nbformat.writes(nb)
    assert "2026-01-01" not in text and "/home/a" not in text and "duration" not in text
    assert nb.metadata["papermill"] == {"parameters": {"x": 1}}
    assert [c["id"] for c in nb.cells] == ["cell-000", "cell-001"]


@pytest.mark.slow
def test_report_is_self_contained(tmp_path):
    nb = new_notebook(cells=[nbformat.v4.new_markdown_cell("# Title\n\nSome $x^2$ text.")])
    path = tmp_path / "a.ipynb"
    nbformat.write(nb, path)
    out = tmp_path / "report.html"
    build_report([path], out, "T", {"mode": {"natural_frequency_hz": 1500.0}})
    html = out.read_text()
    assert "<h1" in html and "natural_frequency_hz" in html
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", html)
    assert "<script" not in html


def markdown_notebook(path, *texts):
    nbformat.write(new_notebook(cells=[nbformat.v4.new_markdown_cell(t) for t in texts]), path)
    return path


def test_report_contents_follow_the_paper_then_the_extensions_and_every_link_resolves(tmp_path):
    a = markdown_notebook(tmp_path / "stability.ipynb", "# Exact stability (Sec. 3.1)\n\n## Table 1", "## Checks")
    b = markdown_notebook(tmp_path / "simulation.ipynb", "# Simulation (Sec. 4)\n\n## Table 1")  # same h2 text
    c = markdown_notebook(tmp_path / "maps.ipynb", "# Maps (beyond the paper)\n\n## <em>Amplitude</em> & more")
    out = tmp_path / "report.html"
    build_report([a, b, c], out, "T", {}, extensions=["maps"])
    html = out.read_text()
    ids = re.findall(r'\sid="([^"]+)"', html)
    assert len(ids) == len(set(ids)), "ids repeat"
    hrefs = re.findall(r'href="#([^"]+)"', html)
    assert hrefs and set(hrefs) <= set(ids)
    nav = html[html.index('<nav id="contents"') : html.index("</nav>")]
    paper, beyond = nav.split("Beyond the paper")
    assert paper.index("Exact stability") < paper.index("Simulation (Sec. 4)") and "Maps" not in paper
    assert "Maps (beyond the paper)" in beyond and "Amplitude &amp; more" in beyond
    assert paper.count(">Table 1<") == 2 and 'href="#stability--table-1"' in paper
    assert 'href="#simulation--table-1"' in paper and 'href="#provenance"' in nav


def test_report_inlines_svg_figures_as_markup_and_refuses_script_in_them(tmp_path):
    import base64

    import pytest

    from squeal_delay.pipeline.notebooks import inline_svgs

    svg = '<?xml version="1.0"?>\n<!DOCTYPE svg>\n<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 9 9">'
    svg += "<metadata>rdf</metadata><text>delay τ (s)</text></svg>"
    img = f'<img alt="x" src="data:image/svg+xml;base64,{base64.b64encode(svg.encode()).decode()}">'
    out = inline_svgs(f"<div>{img}</div>")
    assert out.startswith('<div><svg role="img" class="figure" xmlns=') and "<text>delay τ (s)</text>" in out
    assert "<img" not in out and "<?xml" not in out and "metadata" not in out
    for bad in ("<script>alert(1)</script>", '<rect onload="alert(1)"/>', '<a href="javascript:x">y</a>'):
        evil = svg.replace("</svg>", bad + "</svg>")
        img = f'<img src="data:image/svg+xml;base64,{base64.b64encode(evil.encode()).decode()}">'
        with pytest.raises(ValueError, match="script"):
            inline_svgs(img)
    # words in a figure's text that merely look like attributes are kept
    ok = svg.replace("delay τ (s)", "one = two, javascript: text")
    assert "one = two" in inline_svgs(f'<img src="data:image/svg+xml;base64,{base64.b64encode(ok.encode()).decode()}">')


def test_two_inline_figures_with_matplotlibs_per_file_ids_get_ids_of_their_own():
    import base64

    from squeal_delay.pipeline.notebooks import inline_svgs

    svg = '<svg viewBox="0 0 9 9"><g id="figure_1"><clipPath id="p1"><rect/></clipPath>'
    svg += '<path clip-path="url(#p1)"/><use xlink:href="#p1"/></g></svg>'
    img = f'<img src="data:image/svg+xml;base64,{base64.b64encode(svg.encode()).decode()}">'
    out = inline_svgs(img + img, "sim-")
    ids = re.findall(r'\sid="([^"]+)"', out)
    assert ids == ["sim-1-figure_1", "sim-1-p1", "sim-2-figure_1", "sim-2-p1"]
    assert out.count("url(#sim-1-p1)") == 1 and out.count('href="#sim-2-p1"') == 1
