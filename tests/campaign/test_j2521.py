"""The synthetic J2521-like stand-in test (data/noise_test/README.md) through `squeal-delay noise`, as a user runs
it on each record: every application found within 50 ms of its trigger, its class right, tone levels within 1 dB
and frequencies within 1 % of the recipe's truth, conditions read, occurrence exact."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from squeal_delay.campaign.j2521 import write_stand_in_test

BIN = Path(sys.executable).parent / "squeal-delay"


@pytest.fixture(scope="module")
def stand_in(tmp_path_factory):
    folder = tmp_path_factory.mktemp("j2521")
    return folder, write_stand_in_test(folder)


def test_every_application_of_the_stand_in_test_is_judged_as_its_recipe_says(stand_in):
    folder, truths = stand_in
    squeals = 0
    for file in sorted({t.file for t in truths}):
        group = "dyno/" if file.endswith(".tdms") else ""
        proc = subprocess.run(
            [str(BIN), "noise", file, "--channel", f"{group}mic", "--trigger-channel", f"{group}pressure_bar",
             "--trigger-above", "1", "--condition-channel", f"{group}speed_kph", "--format", "json"],
            cwd=folder, capture_output=True, text=True, timeout=300,
        )  # fmt: skip
        assert proc.returncode == 0, proc.stderr
        out = json.loads(proc.stdout)
        want = [t for t in truths if t.file == file]
        got = out["applications"]
        assert len(got) == len(want), file
        speed = f"{group.replace('/', '_')}speed_kph_at_start"
        for a, t in zip(got, want):
            assert abs(a["start_s"] - t.start_s) <= 0.05 and abs(a["end_s"] - t.end_s) <= 0.05, (file, t)
            assert a["class"] == t.klass, (file, t, a)
            if t.level_dBA is not None:
                assert a["peak_level_dBA"] == pytest.approx(t.level_dBA, abs=1.0), (file, t)
                assert a["freq_hz"] == pytest.approx(t.freq_hz, rel=0.01), (file, t)
            assert a[speed] == pytest.approx(t.speed_kph_at_start, abs=1.0)
        assert out["occurrence_percent"] == pytest.approx(100 * sum(t.klass == "squeal" for t in want) / len(want))
        squeals += sum(a["squeal"] for a in got)
    assert (squeals, len(truths)) == (7, 16)
