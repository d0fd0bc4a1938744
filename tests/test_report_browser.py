"""The browser check itself catches what it is for: broken images, network requests, a missing scorecard, the
parameters used missing from the first screen."""

import base64
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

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


def test_a_good_page_passes(tmp_path):
    images = BOX + f'<img src="data:image/png;base64,{PNG}">' * 20
    table = '<table class="scorecard"><tbody>' + "<tr><td>x</td></tr>" * 3 + "</tbody></table>"
    assert check_report(page(tmp_path, images + table), tmp_path / "s.png", claims(tmp_path, 3)) == []
    assert (tmp_path / "s.png").stat().st_size > 0


def test_broken_images_requests_and_a_short_scorecard_are_caught(tmp_path):
    body = f'<img src="data:image/png;base64,{PNG}">' * 19 + '<img src="http://127.0.0.1:9/figure.png">'
    body += '<table class="scorecard"><tbody><tr><td>x</td></tr></tbody></table>'
    problems = " | ".join(check_report(page(tmp_path, body), tmp_path / "s.png", claims(tmp_path, 2)))
    assert "did not decode" in problems and "requested" in problems and "scorecard has 1 rows" in problems
    assert "parameters used are not on the first screen" in problems


def test_parameters_below_the_first_screen_are_caught(tmp_path):
    body = f'<img src="data:image/png;base64,{PNG}">' * 20 + '<div style="height:3000px"></div>' + BOX
    body += '<table class="scorecard"><tbody><tr><td>x</td></tr></tbody></table>'
    problems = check_report(page(tmp_path, body), tmp_path / "s.png", claims(tmp_path, 1))
    assert problems == ["the parameters used are not on the first screen"]
