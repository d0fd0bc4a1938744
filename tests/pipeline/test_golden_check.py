"""The golden comparison names what moved, tolerates floating-point noise, and nothing more."""

import shutil

import golden_check  # noqa: E402


def make_results(tmp_path, monkeypatch, table="a,b\n1.0,x\n2.5,y\n", doc='{"k": [1.0, "s"]}'):
    golden = tmp_path / "golden"
    (golden / "tables").mkdir(parents=True)
    (golden / "tables" / "t.csv").write_text("a,b\n1.0,x\n2.5,y\n")
    (golden / "tables" / "d.json").write_text('{"k": [1.0, "s"]}')
    results = tmp_path / "results"
    (results / "tables").mkdir(parents=True)
    (results / "tables" / "t.csv").write_text(table)
    (results / "tables" / "d.json").write_text(doc)
    monkeypatch.setattr(golden_check, "GOLDEN", golden)
    return results


def test_identical_and_noise_pass(tmp_path, monkeypatch):
    results = make_results(tmp_path, monkeypatch, table="a,b\n1.0000000001,x\n2.5,y\n")
    problems, worst = golden_check.compare(results)
    assert problems == [] and 0 < worst["rel"] < 1e-6


def test_moved_numbers_text_and_files_are_named(tmp_path, monkeypatch):
    results = make_results(tmp_path, monkeypatch, table="a,b\n1.001,x\n2.5,z\n", doc='{"k": [1.0, "s"], "new": 1}')
    (results / "tables" / "extra.csv").write_text("a\n1\n")
    text = " | ".join(golden_check.compare(results)[0])
    assert "t.csv[1][0]" in text and "relative change 1.00e-03" in text
    assert "'z' (golden 'y')" in text and "keys differ" in text and "extra.csv: built but not in tests/golden" in text
    shutil.rmtree(results / "tables")
    assert "in tests/golden but not built" in " ".join(golden_check.compare(results)[0])
