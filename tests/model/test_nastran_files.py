"""Nastran's matrix files, read through pyyeti (pyNastran's newest release requires numpy < 2): DMIG entries in
punch, bulk-data and OUTPUT2 files, and OUTPUT4 files.

The files are written by Nastran itself (pyyeti's test data: one set of DMIG entries punched and written to
OUTPUT2 by the same run), by pyyeti's own writers (``wtdmig``, ``op4.write``), and by hand in the small-field
bulk-data layout of the Nastran Quick Reference Guide.
"""

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from squeal_delay.errors import InputError
from squeal_delay.model.files import read_dmig, read_model_file

NASTRAN = Path(importlib.util.find_spec("pyyeti").origin).parent / "tests" / "nastran_dmig_data"
BIN = Path(sys.executable).parent / "squeal-delay"


def test_nastrans_punch_and_output2_hold_the_same_matrices():
    """The punch file carries 10 significant digits, OUTPUT2 all of them; IDENT is I and PATRN holds its column
    number in every row, on grids 1..3 (6 components each) and scalar points 10..12."""
    punch = read_dmig(NASTRAN / "matrix_factory.pch", "RANDM")
    binary = read_dmig(NASTRAN / "matrix.op2", "MRANDM")
    assert punch.labels == binary.labels and len(punch.labels) == 21
    assert punch.labels[:2] == ("n1.u1", "n1.u2") and punch.labels[-1] == "n12.u0"
    assert np.max(np.abs(punch.values - binary.values)) <= 1e-9 * np.max(np.abs(binary.values))
    assert np.array_equal(read_dmig(NASTRAN / "matrix_factory.pch", "ident").values, np.eye(21))
    pattern = read_dmig(NASTRAN / "matrix_factory.pch", "patrn").values
    assert np.array_equal(pattern, np.tile(np.arange(1.0, 22.0), (21, 1)))


def test_a_rectangular_or_unnamed_entry_is_refused_by_name():
    with pytest.raises(InputError, match="not square on \\(grid, component\\) pairs"):
        read_dmig(NASTRAN / "matrix_factory.pch", "cmplx")
    with pytest.raises(InputError, match="holds the DMIG entries patrn, ident, randm, cmplx: name one"):
        read_dmig(NASTRAN / "matrix_factory.pch")
    with pytest.raises(InputError, match="has no DMIG entry 'kaax'"):
        read_dmig(NASTRAN / "matrix_factory.pch", "kaax")


QRG_BULK = """\
$ stiffness of a tangential and a normal degree of freedom, small-field bulk data, symmetric (IFO = 6)
DMIG    KAAX    0       6       1
DMIG    KAAX    101     1               101     1       1.+7
        101     3       2.+6
DMIG    KAAX    101     3               101     3       1.3+7
"""


def test_the_quick_reference_guides_small_field_layout_with_its_short_exponents(tmp_path):
    """Eight-character fields, a continuation line, Nastran's exponents without E (1.+7), one triangle of a
    symmetric entry, mirrored."""
    (tmp_path / "k.bdf").write_text(QRG_BULK)
    m = read_dmig(tmp_path / "k.bdf")
    assert m.labels == ("n101.u1", "n101.u3")
    assert np.array_equal(m.values, [[1.0e7, 2.0e6], [2.0e6, 1.3e7]])


@pytest.fixture(autouse=True)
def numpy_print_options():
    """pyyeti's writers used below import its modules, which set numpy's print options for the whole process;
    they are put back after each test (the library does so itself, a test below checks)."""
    saved = np.get_printoptions()
    yield
    np.set_printoptions(**saved)


@pytest.mark.slow
def test_reading_nastran_files_leaves_numpys_print_options_alone():
    """pyyeti sets np.set_printoptions(legacy="1.13") when its modules load: numpy then prints 12 digits and pandas'
    CSV writer writes them so (a table of the pipeline lost its last digits after a Nastran model was read)."""
    code = (
        "import numpy as np, pandas as pd; from squeal_delay.model.files import read_dmig; "
        f"read_dmig({str(NASTRAN / 'matrix_factory.pch')!r}, 'ident'); "
        "print(pd.DataFrame({'x': [0.3387379202452914]}).to_csv(index=False).split()[1])"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "0.3387379202452914"


@pytest.fixture
def hoffmann_files(tmp_path):
    """The Hoffmann-type model as Nastran files: K as DMIG bulk data by hand (one triangle), the friction coupling
    as a DMIG punch by pyyeti's wtdmig (form 1), M and C in one OUTPUT4 file by pyyeti's op4.write."""
    from pyyeti.nastran import bulk, op4

    (tmp_path / "k.bdf").write_text(QRG_BULK)
    labels = pd.MultiIndex.from_tuples([(101, 1), (101, 3)], names=["id", "dof"])
    coupling = pd.DataFrame([[0.0, 1.0e7], [0.0, 0.0]], index=labels, columns=labels)
    with open(tmp_path / "friction.pch", "w") as handle:
        bulk.wtdmig(handle, {"KFRIC": coupling})
    op4.write(str(tmp_path / "mc.op4"), {"MAAX": np.eye(2), "BAAX": 20.0 * np.eye(2)}, binary=True)
    (tmp_path / "nastran.yaml").write_text(
        "mass_kg: mc.op4#MAAX\ndamping_N_s_per_m: mc.op4#baax\nstiffness_N_per_m: k.bdf\n"
        "friction: {coupling_N_per_m: friction.pch, coefficient: 0.3, delayed_fraction: 0.5}\n"
    )
    inline = {
        "mass_kg": [[1.0, 0.0], [0.0, 1.0]],
        "damping_N_s_per_m": [[20.0, 0.0], [0.0, 20.0]],
        "stiffness_N_per_m": [[1.0e7, 2.0e6], [2.0e6, 1.3e7]],
        "friction": {"coupling_N_per_m": [[0.0, 1.0e7], [0.0, 0.0]], "coefficient": 0.3, "delayed_fraction": 0.5},
    }
    (tmp_path / "inline.json").write_text(json.dumps(inline))
    return tmp_path


def test_a_model_of_nastran_files_is_the_inline_model(hoffmann_files):
    read = read_model_file(hoffmann_files / "nastran.yaml")
    same = read_model_file(hoffmann_files / "inline.json")
    assert read.model.dof_names == ("n101.u1", "n101.u3")
    for name in ("mass_kg", "damping_N_s_per_m", "stiffness_N_per_m", "delayed_stiffness_N_per_m"):
        assert np.array_equal(getattr(read.model, name), getattr(same.model, name)), name


@pytest.mark.slow
def test_the_command_line_gives_the_inline_table_for_nastran_files(hoffmann_files):
    tables = [
        subprocess.run(
            [str(BIN), "coupled-stability", name, "--tau-max-s", "0.002", "--format", "csv"],
            cwd=hoffmann_files,
            capture_output=True,
            text=True,
            timeout=60,
        )
        for name in ("nastran.yaml", "inline.json")
    ]
    assert tables[0].returncode == 0, tables[0].stderr
    assert tables[0].stdout == tables[1].stdout and tables[0].stdout.count("\n") >= 4


@pytest.mark.slow
def test_a_damaged_nastran_file_exits_2_naming_it(hoffmann_files):
    (hoffmann_files / "mc.op4").write_bytes(b"\x00\x01garbage" * 10)
    proc = subprocess.run(
        [str(BIN), "coupled-stability", "nastran.yaml", "--tau-max-s", "0.002"],
        cwd=hoffmann_files,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2 and "mass_kg" in proc.stderr and "mc.op4" in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr


@pytest.mark.parametrize(
    "text, named", [("hello\n", "holds no DMIG entry"), ("DMIG    KAAX    0       6       1\n", "no values")]
)
def test_a_text_file_without_dmig_values_is_named(tmp_path, text, named):
    (tmp_path / "k.pch").write_text(text)
    with pytest.raises(InputError, match=named):
        read_dmig(tmp_path / "k.pch")
