"""Compare a build's numeric outputs with tests/golden/ (the default configuration's, committed).

Numbers may move by floating-point details between machines: they are compared with a relative tolerance
of 1e-6 (absolute 1e-12 near zero); everything else (text cells, keys, shapes, statuses) exactly. Prints
which output moved and by how much. `python tests/golden_check.py --update RESULTS_DIR` refreshes the
golden files from a build (do it only when a change of results is intended, and say why in the commit).
"""

from __future__ import annotations

import csv
import json
import math
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = ROOT / "tests" / "golden"
PATTERNS = (
    "tables/*.csv",
    "tables/*.json",
    "sweeps/*.csv",
    "sweeps/*.json",
    "charts/*.json",
    "maps/*.json",
    "modes/*.csv",
    "modes/*/*.csv",
    "modes/*/*.json",
    "recordings/*.csv",
    "orbits/*.csv",
    "orbits/*.json",
)
REL, ABS = 1e-6, 1e-12


def golden_files(results: Path) -> list[Path]:
    return sorted(p for pattern in PATTERNS for p in results.glob(pattern))


def _number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def _compare_values(a, b, where: str, moved: list, worst: dict) -> None:
    if isinstance(a, dict) and isinstance(b, dict):
        if set(a) != set(b):
            moved.append(f"{where}: keys differ ({sorted(set(a) ^ set(b))[:5]})")
            return
        for k in a:
            _compare_values(a[k], b[k], f"{where}.{k}", moved, worst)
        return
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            moved.append(f"{where}: {len(a)} items, golden {len(b)}")
            return
        for i, (x, y) in enumerate(zip(a, b)):
            _compare_values(x, y, f"{where}[{i}]", moved, worst)
        return
    x, y = (_number(a) if not isinstance(a, bool) else None), (_number(b) if not isinstance(b, bool) else None)
    if x is not None and y is not None:
        if math.isnan(x) and math.isnan(y) or x == y:
            return
        diff = abs(x - y)
        rel = diff / max(abs(y), 1e-300)
        if diff > max(REL * abs(y), ABS):
            moved.append(f"{where}: {x!r} (golden {y!r}, relative change {rel:.2e})")
        elif diff > ABS and rel > worst.get("rel", 0.0):  # below the absolute floor (1e-17 residuals) is noise
            worst.update(rel=rel, where=where)
        return
    if a != b:
        moved.append(f"{where}: {a!r} (golden {b!r})")


def _load(path: Path):
    if path.suffix == ".json":
        return json.loads(path.read_text())
    with open(path, newline="") as handle:
        return list(csv.reader(handle))


def compare(results: Path) -> tuple[list[str], dict]:
    problems, worst = [], {}
    built = {p.relative_to(results).as_posix(): p for p in golden_files(results)}
    golden = {p.relative_to(GOLDEN).as_posix(): p for p in GOLDEN.rglob("*") if p.is_file() and p.name != "README.md"}
    for rel in sorted(set(built) | set(golden)):
        if rel not in built:
            problems.append(f"{rel}: in tests/golden but not built")
        elif rel not in golden:
            problems.append(f"{rel}: built but not in tests/golden (run golden_check.py --update)")
        else:
            moved: list[str] = []
            _compare_values(_load(built[rel]), _load(golden[rel]), rel, moved, worst)
            problems += moved[:5] + ([f"{rel}: ... and {len(moved) - 5} more"] if len(moved) > 5 else [])
    return problems, worst


def update(results: Path) -> None:
    for path in golden_files(results):
        target = GOLDEN / path.relative_to(results)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(path, target)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--update":
        update(Path(sys.argv[2]))
        sys.exit(0)
    found, largest = compare(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "results")
    print("\n".join(found) or f"golden outputs match (largest relative change {largest.get('rel', 0):.1e})")
    sys.exit(1 if found else 0)
