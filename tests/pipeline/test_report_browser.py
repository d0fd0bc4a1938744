"""The browser check itself catches what it is for: broken images, network requests, a missing scorecard, the
parameters used missing from the first screen."""

import base64

import pytest
from report_browser import check_report, chromium_path  # noqa: E402

pytestmark = pytest.mark.skipif(chromium_path() is None, reason="needs Debian's chromium")

PNG = base64.b64encode(
    bytes.fromhex(
        "89504e470d0a1a0a0000000d4948445200000001000000010806000000"
        "1f15c4890000000d49444154789c63f8cfc0f01f0005000201d8d2b9f80000000049454e44ae426082"
    )
).decode()  # a 1 x 1 PNG


def page(tmp_path, body):
    path = tmp_path / "r.html"
    path.write_text(f"<!DOCTYPE html><html><body>{body}</body></html>")
    return path


def claims(tmp_path, n):
    path = tmp_path / "claims.csv"
    path.write_text("claim_id\n" + "".join(f"c{i}\n" for i in range(n)))
    return path


BOX = '<section id="parameters"><h2>Parameters used</h2>f_n = 1500 Hz</section>'
NAV = '<nav id="contents">' + "".join(f'<a href="#s{i}">s{i}</a>' for i in range(15)) + "</nav>"
SECTIONS = "".join(f'<h2 id="s{i}">s{i}</h2>' for i in range(15))
FIGURE = (
    '<svg class="figure" width="100" height="50" viewBox="0 0 100 50"><text x="5" y="20">delay (s)</text>'
    f'<image width="10" height="10" href="data:image/png;base64,{PNG}"/></svg>'
)
STYLE = (
    "<style>body:has(#show-differs:checked) table.scorecard tbody tr:not(.status-differs) { display: none; }</style>"
)
FILTER = (
    '<input type="radio" name="f" id="show-all" checked><label for="show-all">all</label>'
    '<input type="radio" name="f" id="show-differs"><label for="show-differs">differs</label>'
)


def scorecard(tmp_path, statuses):
    path = tmp_path / "scorecard.csv"
    path.write_text("status\n" + "".join(f"{s}\n" for s in statuses))
    rows = "".join(f'<tr class="status-{s}"><td>x</td></tr>' for s in statuses)
    return path, f'{FILTER}<table class="scorecard"><tbody>{rows}</tbody></table>'


def good_body(tmp_path, statuses=("reproduced", "differs", "reproduced")):
    path, table = scorecard(tmp_path, statuses)
    return path, STYLE + BOX + NAV + SECTIONS + FIGURE * 20 + table


def test_a_good_page_passes(tmp_path):
    card, body = good_body(tmp_path)
    report = page(tmp_path, body)
    assert check_report(report, tmp_path / "s.png", claims(tmp_path, 3), card) == []
    assert (tmp_path / "s.png").stat().st_size > 0


def test_broken_images_requests_and_a_short_scorecard_are_caught(tmp_path):
    card, _ = scorecard(tmp_path, ["reproduced"])
    body = f'<img src="data:image/png;base64,{PNG}">' * 19 + '<img src="http://127.0.0.1:9/figure.png">'
    body += '<table class="scorecard"><tbody><tr><td>x</td></tr></tbody></table>'
    problems = " | ".join(check_report(page(tmp_path, body), tmp_path / "s.png", claims(tmp_path, 2), card))
    assert "did not decode" in problems and "requested" in problems and "scorecard has 1 rows" in problems
    assert "parameters used are not on the first screen" in problems
    assert "0 inline SVG figures" in problems and "contents links" in problems


def test_dead_contents_links_a_corrupt_largest_image_and_a_filter_that_does_not_filter_are_caught(tmp_path):
    card, body = good_body(tmp_path)
    body = body.replace('<h2 id="s3">', "<h2>")  # a contents link that lands nowhere
    corrupt = base64.b64encode(b"\x89PNG\r\n\x1a\n" + bytes(4000)).decode()
    body += f'<svg class="figure" width="9" height="9"><image href="data:image/png;base64,{corrupt}"/></svg>'
    body = body.replace(STYLE, "")  # the differs button hides nothing
    problems = " | ".join(check_report(page(tmp_path, body), tmp_path / "s.png", claims(tmp_path, 3), card))
    assert "1 land nowhere: ['#s3']" in problems
    assert "the largest raster image did not decode" in problems
    assert "the differs filter shows 3 rows" in problems


def test_parameters_below_the_first_screen_are_caught(tmp_path):
    card, body = good_body(tmp_path)
    body = body.replace(BOX, "") + '<div style="height:3000px"></div>' + BOX
    problems = check_report(page(tmp_path, body), tmp_path / "s.png", claims(tmp_path, 3), card)
    assert problems == ["the parameters used are not on the first screen"]
