"""Build the whole pipeline twice in clean copies of the checkout and compare every output byte for byte.

Run by `make test` (not collected by pytest). Fails (exit 1) if
- a build fails,
- `snakemake -n` after a build still has anything to do, or
- any output under results/ (logs excepted) differs between the two builds.
Prints the time of each full build: the README quotes it.
"""

from __future__ import annotations

import filecmp
import os
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).parent / "snakemake"
SKIP_DIRS = {"results/logs"}


def checkout_files() -> list[str]:
    """Files of the checkout as git sees them: tracked, plus untracked ones not ignored."""
    out = subprocess.run(
        ["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT, check=True, capture_output=True, text=True
    ).stdout
    return [f for f in out.split("\0") if f and (ROOT / f).is_file() and not f.startswith("results/")]


def make_copy(dest: Path) -> None:
    for rel in checkout_files():
        target = dest / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / rel, target)


def run(cmd: list[str], cwd: Path) -> subprocess.CompletedProcess:
    # the checkout's library (the copy holds the same files), not whatever is installed: so its compiled kernels,
    # which numba caches beside the library's files, are the ones the test suite compiled before the builds
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)


def job_times(copy: Path) -> tuple[float, list[tuple[str, int, float]]]:
    """The build's job time in all, and per rule (rule, jobs, seconds), longest first, from its Snakemake log
    (timestamps to the second: each job from its start to its 'Finished' line)."""
    import datetime
    import re

    logs = sorted((copy / ".snakemake" / "log").glob("*.snakemake.log"))
    if not logs:
        return 0.0, []
    now = rule = None
    started, rules, per_rule = {}, {}, {}
    for line in logs[-1].read_text().splitlines():
        if m := re.match(r"^\[(\w+ \w+ +\d+ [\d:]+ \d+)\]", line):
            now = datetime.datetime.strptime(m.group(1), "%a %b %d %H:%M:%S %Y")
        elif m := re.match(r"^(?:local)?rule (\w+):", line):
            rule = m.group(1)
        elif (m := re.match(r"^\s+jobid: (\d+)", line)) and rule is not None:
            started[m.group(1)], rules[m.group(1)] = now, rule
        elif (m := re.match(r"^Finished jobid: (\d+)", line)) and m.group(1) in started:
            jobs, seconds = per_rule.get(rules[m.group(1)], (0, 0.0))
            per_rule[rules[m.group(1)]] = (jobs + 1, seconds + (now - started[m.group(1)]).total_seconds())
    ranked = sorted(((r, n, t) for r, (n, t) in per_rule.items()), key=lambda x: -x[2])
    return sum(t for _, _, t in ranked), ranked


def outputs(results: Path) -> dict[str, Path]:
    found = {}
    for path in sorted(results.rglob("*")):
        rel = path.relative_to(results.parent).as_posix()
        if path.is_file() and not any(rel.startswith(d + "/") for d in SKIP_DIRS):
            found[rel] = path
    return found


def first_difference(a: Path, b: Path) -> str:
    try:
        la, lb = a.read_text().splitlines(), b.read_text().splitlines()
    except UnicodeDecodeError:
        return f"binary files differ ({a.stat().st_size} vs {b.stat().st_size} bytes)"
    for i, (x, y) in enumerate(zip(la, lb), start=1):
        if x != y:
            return f"line {i}: {x[:120]!r} != {y[:120]!r}"
    return f"lengths differ ({len(la)} vs {len(lb)} lines)"


def browser_check(copy: Path) -> list[str]:
    """Open the clean build's report in headless Chromium (tests/report_browser.py); keep its first screen."""
    sys.path.insert(0, str(ROOT / "tests"))
    from report_browser import check_report, chromium_path

    if chromium_path() is None:
        if os.environ.get("CI"):
            return ["chromium is not installed (.ci/run installs Debian's chromium package)"]
        print("browser check skipped: no chromium on this machine (apt-get install chromium)")
        return []
    return check_report(copy / "results/report/report.html", ROOT / "results/report/first_screen.png")


def snakemake_report_check(copy: Path, out: Path) -> list[str]:
    """`snakemake --report` of the clean build holds every output the rules mark with report(): by its file, its
    section (REPORT_SECTIONS of common.smk) and its caption (workflow/report/<name>.rst)."""
    import re

    proc = run([str(SNAKEMAKE), "--report", str(out)], copy)
    if proc.returncode != 0:
        return [f"snakemake --report failed: {proc.stderr[-1500:]}"]
    html = out.read_text(encoding="utf-8")
    common = (copy / "workflow/rules/common.smk").read_text()
    sections = re.findall(r'^    "[A-Z]+": "([^"]+)",$', common.split("REPORT_ITEMS")[0], flags=re.M)
    problems = [f"section {s!r} missing" for s in sections if s not in html]
    rules = "".join(f.read_text() for f in sorted((copy / "workflow/rules").glob("*.smk")))
    # a figure's PNG (figure_outputs("name")) and every other output marked reported(RESULTS.<folder>("file"), "name")
    marked = [(f"{name}.png", name) for name in re.findall(r'figure_outputs\("(\w+)"\)', rules)]
    marked += re.findall(r'reported\(\s*RESULTS\.\w+\("([^"]+)"\),\s*"(\w+)"', rules)
    if len(marked) < 30:
        problems.append(f"only {len(marked)} outputs are marked with report()")
    for path, name in marked:
        caption = (copy / "workflow/report" / f"{name}.rst").read_text().split("{{")[0].split(":")[0][:40]
        # a wildcard in the file's own name ({model}/map_{mapkind}.png) stands for any of its values
        pattern = re.sub(r"\\\{\w+\\\}", r"\\w+", re.escape(Path(path).name))
        if not re.search(pattern, html):
            problems.append(f"{path} missing")
        if caption not in html:
            problems.append(f"caption of {name} missing")
    return problems


def cli_check(copy: Path, out: Path) -> list[str]:
    """`squeal-delay sweep`, `chart` and `map` with --figures, run in the clean build's folder, write the same
    bytes as the rules did, data and figures (the promise that a user without Snakemake gets the same results)."""
    exe = Path(sys.executable).with_name("squeal-delay")
    problems = []
    commands = ("sweep", "chart", "map")
    with ThreadPoolExecutor(len(commands)) as pool:  # side by side: each writes folders of its own under out
        procs = pool.map(lambda c: run([str(exe), c, "--figures", "--results-dir", str(out)], copy), commands)
        for command, proc in zip(commands, procs):
            if proc.returncode != 0:
                problems.append(f"squeal-delay {command} failed: {proc.stderr[-800:]}")
    made = sorted(p for p in out.rglob("*") if p.is_file())
    if len(made) < 30:
        problems.append(f"the command line wrote only {len(made)} files")
    for p in made:
        rel = p.relative_to(out)
        if not filecmp.cmp(p, copy / "results" / rel, shallow=False):
            problems.append(f"squeal-delay wrote {rel} unlike the rule")
    print(
        f"command line: sweep, chart and map --figures wrote {len(made)} files, identical to the rules': {not problems}"
    )
    return problems


def main() -> int:
    cores = os.environ.get("REPRO_CORES", "2")
    builds = []
    with tempfile.TemporaryDirectory(prefix="squeal-repro-") as tmp:
        # Both builds run at the same path, the first moved aside when it is done, with the checkout's library and
        # so its numba cache: the kernels that `make test` compiled in the test suite (on a new machine, as in CI,
        # every kernel is compiled there, in the suite's two workers at once), and any the suite did not use,
        # compiled by build 1's jobs. Both run their jobs in warm workers (squeal_delay.pipeline.warm), as a user's
        # build does; that a job in a process of its own writes the same bytes is test_workflow's test (tables,
        # figures and a notebook), the SLURM tests' (the map and the campaign's events) and cli_check's (the
        # sweep, chart and map with their figures).
        for k in (1, 2):
            copy = Path(tmp) / "build"
            make_copy(copy)
            start = time.perf_counter()
            proc = run([str(SNAKEMAKE), "--cores", cores], copy)  # (its log times the jobs)
            elapsed = time.perf_counter() - start
            if proc.returncode != 0:
                print(proc.stdout[-3000:], proc.stderr[-3000:], sep="\n")
                print(f"FAIL: build {k} failed")
                return 1
            print(f"build {k}: full pipeline in {elapsed:.1f} s on {cores} cores")
            total, ranked = job_times(copy)
            longest = ", ".join(f"{r} {n} x {t / n:.0f} s" if n > 1 else f"{r} {t:.0f} s" for r, n, t in ranked[:6])
            print(f"  {sum(n for _, n, _ in ranked)} jobs, {total:.0f} s of job time; the longest: {longest}")
            dry = run([str(SNAKEMAKE), "-n", "--cores", "1"], copy)
            if dry.returncode != 0 or "Nothing to be done" not in dry.stdout + dry.stderr:
                print(dry.stdout[-3000:], dry.stderr[-3000:], sep="\n")
                print(f"FAIL: `snakemake -n` after build {k} still has jobs to run")
                return 1
            if k == 1:  # the three checks of the clean build side by side (they only read it)
                with ThreadPoolExecutor(2) as pool:
                    cli = pool.submit(cli_check, copy, Path(tmp) / "cli-results")
                    report = pool.submit(snakemake_report_check, copy, Path(tmp) / "provenance.html")
                    browser_problems = browser_check(copy)
                    browser_problems += report.result() + cli.result()
                sys.path.insert(0, str(ROOT / "tests"))
                from golden_check import compare

                golden_problems, worst = compare(copy / "results")
                copy = copy.rename(Path(tmp) / "build1")
            builds.append(outputs(copy / "results"))
        first, second = builds
        problems = []
        for rel in sorted(set(first) | set(second)):
            if rel not in first or rel not in second:
                problems.append(f"{rel}: only in build {1 if rel in first else 2}")
            elif not filecmp.cmp(first[rel], second[rel], shallow=False):
                problems.append(f"{rel}: {first_difference(first[rel], second[rel])}")
    if golden_problems:
        print("FAIL: outputs moved from tests/golden/ (numbers beyond a relative 1e-6, or other content):")
        print("\n".join(f"  {p}" for p in golden_problems))
        return 1
    print(
        f"golden: every numeric output within a relative 1e-6 of tests/golden/ "
        f"(largest change {worst.get('rel', 0.0):.1e})"
    )
    if browser_problems:
        print(
            "FAIL: the report does not pass the browser check, snakemake --report lacks the results, or the "
            "command line writes other files than the rules:"
        )
        print("\n".join(f"  {p}" for p in browser_problems))
        return 1
    if problems:
        print("FAIL: the two builds differ:")
        print("\n".join(f"  {p}" for p in problems))
        return 1
    print(f"reproducible: {len(first)} outputs identical byte for byte; `snakemake -n` has nothing to do")
    return 0


if __name__ == "__main__":
    sys.exit(main())
