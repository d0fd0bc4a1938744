"""Open the HTML report in headless Chromium and check it as a reader's browser would show it.

Checks: the figures are inline SVG (at least 20, each drawn with a size), every <img> decoded, the page's
largest raster image (an <img> or an SVG's embedded <image>) decodes, the page made no network request (only
the file itself and inline data), every link of the table of contents lands on an element of the page, the
scorecard table is there with one row per claim of data/paper/claims.csv, and its "differs" button leaves
exactly the rows that differ.
Keeps a screenshot of the first screen. Uses Debian's chromium (/usr/bin/chromium) through Playwright;
`.ci/run` installs chromium when it is missing. Run by tests/reproducibility_check.py on a clean build,
or by hand:  python tests/report_browser.py results/report/report.html results/report/first_screen.png
"""

from __future__ import annotations

import csv
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


#: In the page: decode the largest raster image (by its data length), an <img> or an SVG <image>; returns
#: [its data length, its decoded width] (width 0 when decoding fails), or null when the page has none.
LARGEST_IMAGE_DECODES = """async () => {
  const srcs = [...Array.from(document.images).map(i => i.src),
                ...Array.from(document.querySelectorAll('svg image'))
                  .map(i => i.getAttribute('href') || i.getAttribute('xlink:href'))].filter(Boolean);
  if (!srcs.length) return null;
  const src = srcs.reduce((a, b) => (b.length > a.length ? b : a));
  const img = new Image();
  img.src = src;
  try { await img.decode(); } catch (e) { return [src.length, 0]; }
  return [src.length, img.naturalWidth];
}"""


def chromium_path() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


def check_report(
    report: Path,
    screenshot: Path,
    claims_csv: Path = ROOT / "data/paper/claims.csv",
    scorecard_csv: Path | None = None,
) -> list[str]:
    """Problems found (empty when the report passes); ``scorecard_csv`` (by default the build's
    results/tables/scorecard.csv beside the report) says how many rows the differs filter must leave."""
    from playwright.sync_api import sync_playwright

    with open(claims_csv, newline="", encoding="utf-8") as handle:
        claims = len(list(csv.DictReader(handle)))
    scorecard_csv = scorecard_csv or report.resolve().parents[1] / "tables/scorecard.csv"
    statuses = []
    if scorecard_csv.exists():
        with open(scorecard_csv, newline="", encoding="utf-8") as handle:
            statuses = [r["status"] for r in csv.DictReader(handle)]
    problems: list[str] = []
    requests: list[str] = []
    url = report.resolve().as_uri()
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium_path(), args=CHROMIUM_FLAGS)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.on("request", lambda r: requests.append(r.url))
        page.goto(url, wait_until="load")
        images = page.evaluate("Array.from(document.images).map(i => [i.complete, i.naturalWidth, i.naturalHeight])")
        bad = [k for k, (done, w, h) in enumerate(images) if not (done and w > 0 and h > 0)]
        if bad:
            problems.append(f"{len(bad)} image(s) did not decode: numbers {bad[:10]}")
        figures = page.evaluate(
            "Array.from(document.querySelectorAll('svg.figure')).map(s => s.getBoundingClientRect().width)"
        )
        if len(figures) < 20 or min(figures, default=0) <= 0:
            problems.append(f"{len(figures)} inline SVG figures, widths {figures[:5]}")
        largest = page.evaluate(LARGEST_IMAGE_DECODES)
        if not largest or largest[1] <= 0:
            problems.append(f"the largest raster image did not decode: {largest}")
        targets = page.evaluate(
            "Array.from(document.querySelectorAll('nav#contents a')).map(a => a.getAttribute('href'))"
            ".map(h => [h, h.startsWith('#') && document.getElementById(decodeURIComponent(h.slice(1))) !== null])"
        )
        dead = [h for h, ok in targets if not ok]
        if len(targets) < 15 or dead:
            problems.append(f"{len(targets)} contents links, {len(dead)} land nowhere: {dead[:5]}")
        fetched = [r for r in requests if r != url and not r.startswith("data:")]
        if fetched:
            problems.append(f"the page requested {len(fetched)} resource(s), e.g. {fetched[:3]}")
        rows = page.locator("table.scorecard tbody tr").count()
        if rows != claims:
            problems.append(f"the scorecard has {rows} rows, claims.csv {claims}")
        box = page.locator("#parameters")
        if box.count() != 1 or not box.is_visible() or box.bounding_box()["y"] > page.viewport_size["height"]:
            problems.append("the parameters used are not on the first screen")
        elif "f_n = " not in box.inner_text():
            problems.append("the parameters box does not state the mode")
        screenshot.parent.mkdir(parents=True, exist_ok=True)
        differs = sum(1 for c in statuses if c == "differs")
        if differs:
            page.click("label[for=show-differs]")
            shown = page.evaluate(
                "Array.from(document.querySelectorAll('table.scorecard tbody tr'))"
                ".filter(r => r.offsetParent !== null).map(r => r.className)"
            )
            if shown != ["status-differs"] * differs:
                problems.append(f"the differs filter shows {len(shown)} rows ({set(shown)}), expected {differs}")
            page.click("label[for=show-all]")
        page.evaluate("window.scrollTo(0, 0)")  # the first screen, as a reader opens the page
        page.screenshot(path=str(screenshot))
        browser.close()
    print(
        f"browser check: {len(figures)} inline SVG figures, {len(images)} <img> decoded, largest raster "
        f"{largest}, {len(targets)} contents links resolved, {len(requests) - 1} extra requests (all inline), "
        f"{rows} scorecard rows; screenshot {screenshot}"
    )
    return problems


if __name__ == "__main__":
    report = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "results/report/report.html"
    shot = Path(sys.argv[2]) if len(sys.argv) > 2 else report.with_name("first_screen.png")
    found = check_report(report, shot)
    print("\n".join(found) or "report OK")
    sys.exit(1 if found else 0)
