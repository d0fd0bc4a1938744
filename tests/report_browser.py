"""Open the HTML report in headless Chromium and check it as a reader's browser would show it.

Checks: every image decoded (complete, with a size), the page made no network request (only the file itself
and inline data), and the scorecard table is there with one row per claim of data/paper/claims.csv.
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


def chromium_path() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


def check_report(report: Path, screenshot: Path, claims_csv: Path = ROOT / "data/paper/claims.csv") -> list[str]:
    """Problems found (empty when the report passes)."""
    from playwright.sync_api import sync_playwright

    with open(claims_csv, newline="", encoding="utf-8") as handle:
        claims = len(list(csv.DictReader(handle)))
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
        if len(images) < 20:
            problems.append(f"only {len(images)} images in the report")
        if bad:
            problems.append(f"{len(bad)} image(s) did not decode: numbers {bad[:10]}")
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
        page.screenshot(path=str(screenshot))
        browser.close()
    print(
        f"browser check: {len(images)} images decoded, {len(requests) - 1} extra requests (all inline), "
        f"{rows} scorecard rows; screenshot {screenshot}"
    )
    return problems


if __name__ == "__main__":
    report = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "results/report/report.html"
    shot = Path(sys.argv[2]) if len(sys.argv) > 2 else report.with_name("first_screen.png")
    found = check_report(report, shot)
    print("\n".join(found) or "report OK")
    sys.exit(1 if found else 0)
