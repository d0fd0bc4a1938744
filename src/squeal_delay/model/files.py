"""Coupled models from the files people have: a mapping (read from YAML or JSON) of the model's matrices, each
inline or a path to a matrix file.

Keys (SI units in the names, as :data:`squeal_delay.model.coupled.MATRIX_KEYS`):

- ``mass_kg``, ``damping_N_s_per_m``, ``stiffness_N_per_m``: M, C, K;
- ``delayed_stiffness_N_per_m``: D; or, in its place,
- ``friction: {coupling_N_per_m, coefficient, delayed_fraction}``: K_f, mu and beta, so that
  K = K_0 - (1 - beta) mu K_f and D = beta mu K_f (:meth:`CoupledModel.from_friction`);
- ``dof_names`` (optional): a name per degree of freedom;
- ``contacts`` (optional, with ``friction``): the contacts that may open (:mod:`squeal_delay.model.contacts`), a
  list of ``{name, normal, tangential, stiffness_N_per_m, preload_N, spring_in_stiffness}``: ``normal`` and
  ``tangential`` a degree of freedom's name or a vector over them, ``spring_in_stiffness`` (default true) whether K
  holds the contact's normal spring. The contacts' ``kappa t n^T`` must sum to ``friction.coupling_N_per_m``, and
  they share the friction's mu and beta.

A model in modal coordinates uses the same keys with M = I. A matrix is a list of rows (a number for one degree
of freedom), or the path of a file, relative to the model file's folder:

- Matrix Market ``.mtx`` (``scipy.io.mmread``, dense or sparse, symmetric storage expanded);
- the ``.mtx`` files of Abaqus ``*MATRIX GENERATE`` with ``*MATRIX OUTPUT`` (told from Matrix Market by their
  missing ``%%MatrixMarket`` banner): ``FORMAT=MATRIX INPUT`` lines ``row node, row dof, column node, column dof,
  value``, whose (node, dof) labels name the degrees of freedom (``n12.u3``, in ascending node and dof), or
  ``FORMAT=COORDINATE`` lines ``row, column, value``. Abaqus writes a symmetric matrix as one triangle: a mass,
  damping or stiffness matrix with entries on one side of the diagonal only is mirrored, one with entries on both
  sides is read as written; a friction or delayed matrix is always read as written (friction matrices are not
  symmetric, and one of a single contact may well have entries on one side only);
- NumPy ``.npy``, or ``.npz`` with the array's name after a ``#`` (``matrices.npz#K``; the file's only array
  without one).

Labelled files name the degrees of freedom unless ``dof_names`` does; every labelled matrix of a model must carry
the same labels.
"""

from __future__ import annotations

import contextlib
import hashlib
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from squeal_delay.errors import ConfigError, InputError
from squeal_delay.io import input_file_problem
from squeal_delay.model.contacts import Contact, contacts_coupling
from squeal_delay.model.coupled import MATRIX_KEYS, CoupledModel, FrictionModel
from squeal_delay.yamlfile import read_config_file

__all__ = [
    "FRICTION_KEYS",
    "MATRIX_FILE_ENDINGS",
    "MatrixData",
    "ModelFile",
    "model_from_mapping",
    "read_abaqus_mtx",
    "read_matrix",
    "read_model_file",
]

#: The keys of ``friction``, with what each is.
FRICTION_KEYS = {
    "coupling_N_per_m": "K_f, the friction force per unit friction coefficient and displacement, N/m",
    "coefficient": "mu, the friction coefficient (>= 0)",
    "delayed_fraction": "beta in [0, 1], the part of the friction that acts a delay late (default 1)",
}

#: The Nastran files whose DMIG entries are read: punch and bulk data (text), OUTPUT2 (binary).
DMIG_FILE_ENDINGS = (".pch", ".bdf", ".dat", ".blk", ".op2")

#: The matrix files read, by ending.
MATRIX_FILE_ENDINGS = (".mtx", ".npy", ".npz", ".op4", *DMIG_FILE_ENDINGS)

#: The largest matrix file read (a dense 2000 x 2000 Matrix Market file is about 100 MB).
MAX_MATRIX_BYTES = 256 * 2**20


#: The most degrees of freedom a matrix file may have: it is read dense. A finite-element model is reduced first
#: (modal or Craig-Bampton reduction) to the few or few dozen modes this analysis is for.
MAX_FILE_DOF = 2000


@dataclass(frozen=True)
class MatrixData:
    """A matrix read for a model: its values and, where the file names them, a label per degree of freedom."""

    values: np.ndarray
    labels: tuple[str, ...] | None = None


def _fail(where: str, key: str, problem: str):
    raise InputError(f"{where}: {key}: {problem}", parameter=key)


# a number as YAML 1.1 leaves it text: 1e6, 3.0e+7 (no decimal point, or a sign in the exponent)
_NUMBER_TEXT = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def _numbers_as_written(value):
    """``value`` with every text that is a number written as YAML 1.1 reads it as text (``1e6``) made that number,
    recursively through lists: the schema-checked config takes them as numbers too."""
    if isinstance(value, str) and _NUMBER_TEXT.match(value.strip()):
        return float(value)
    if isinstance(value, list):
        return [_numbers_as_written(v) for v in value]
    return value


def read_matrix(value, key: str, folder: Path, where: str) -> MatrixData:
    """The matrix ``value`` of ``key``: inline rows, a number, or a file path (module doc). A number YAML leaves as
    text (``1e6``) is taken as the number."""
    value = _numbers_as_written(value)
    if isinstance(value, bool) or value is None:
        _fail(where, key, f"must be a matrix (a list of rows) or a file name, got {value!r}")
    if isinstance(value, (int, float)):
        return MatrixData(np.array([[float(value)]]))
    if isinstance(value, str):
        return _matrix_file(value, key, folder, where)
    if isinstance(value, list):
        rows = value if value and isinstance(value[0], list) else None
        if rows is None or any(not isinstance(r, list) for r in rows):
            _fail(where, key, "must be a list of rows, each a list of numbers (e.g. [[1.0, 0.0], [0.0, 1.0]])")
        lengths = {len(r) for r in rows}
        if len(lengths) != 1:
            _fail(where, key, f"its rows differ in length ({sorted(lengths)})")
        for i, row in enumerate(rows):
            for j, x in enumerate(row):
                if isinstance(x, bool) or not isinstance(x, (int, float)):
                    _fail(where, key, f"entry ({i + 1}, {j + 1}) is {x!r}, not a number")
        return MatrixData(np.array(rows, dtype=float))
    _fail(where, key, f"must be a matrix (a list of rows) or a file name, got {type(value).__name__}")


def _matrix_file(text: str, key: str, folder: Path, where: str) -> MatrixData:
    name, _, member = text.partition("#")
    path = Path(name) if Path(name).is_absolute() else folder / name
    if path.suffix.lower() not in MATRIX_FILE_ENDINGS:
        _fail(where, key, f"{text!r}: a matrix file ends in {', '.join(MATRIX_FILE_ENDINGS)}")
    problem = input_file_problem(path)
    if problem is not None:
        _fail(where, key, f"{path}: {problem}")
    if path.stat().st_size > MAX_MATRIX_BYTES:
        _fail(where, key, f"{path}: more than the {MAX_MATRIX_BYTES >> 20} MB read for a matrix")
    suffix = path.suffix.lower()
    try:
        if suffix in DMIG_FILE_ENDINGS:
            return read_dmig(path, member, key, where)
        if suffix == ".op4":
            data = _read_op4(path, member, key, where)
        elif suffix == ".mtx" and not _is_matrix_market(path):
            return read_abaqus_mtx(path, key, where)
        elif suffix == ".mtx":
            import scipy.io

            data = scipy.io.mmread(path)
            data = data.toarray() if hasattr(data, "toarray") else np.asarray(data)
        elif suffix == ".npy":
            data = np.load(path, allow_pickle=False)
        else:
            with np.load(path, allow_pickle=False) as archive:
                names = list(archive.files)
                if not member:
                    if len(names) != 1:
                        _fail(where, key, f"{path} holds {', '.join(names)}: name one, as {name}#{names[0]}")
                    member = names[0]
                if member not in names:
                    _fail(where, key, f"{path} has no array {member!r}; it holds {', '.join(names)}")
                data = archive[member]
    except InputError:
        raise
    except Exception as err:  # each reader raises its own kinds for a damaged file
        _fail(
            where, key, f"{path}: not a readable {suffix[1:]} matrix file ({err.__class__.__name__}: {str(err)[:160]})"
        )
    if np.iscomplexobj(data):
        _fail(where, key, f"{path}: holds complex values; the model's matrices are real")
    if data.dtype.kind not in "fiu":
        _fail(where, key, f"{path}: holds {data.dtype} values, not numbers")
    if data.ndim == 2 and max(data.shape) > MAX_FILE_DOF:
        _fail(where, key, f"{path}: {data.shape[0]} x {data.shape[1]}, past the {MAX_FILE_DOF} degrees of freedom read")
    return MatrixData(np.asarray(data, dtype=float))


def _pick(names, member: str, path: Path, key: str, where: str, what: str, plural: str) -> str:
    """The entry ``member`` names among ``names`` (case-insensitive, as Nastran's names are), or the only one."""
    if not names:
        _fail(where, key, f"{path}: holds no {what}")
    if not member:
        if len(names) != 1:
            _fail(where, key, f"{path} holds the {plural} {', '.join(names)}: name one, as {path.name}#{names[0]}")
        return names[0]
    found = [n for n in names if n.lower() == member.lower()]
    if not found:
        _fail(where, key, f"{path} has no {what} {member!r}; it holds {', '.join(names)}")
    return found[0]


@contextlib.contextmanager
def _numpy_print_options_kept():
    """pyyeti's modules set ``np.set_printoptions(legacy="1.13")`` when imported (for their doctests): numpy then
    prints a float64 to 12 digits, and pandas' CSV writer, which goes through it, writes them so. Whatever pyyeti
    does inside this block, numpy's print options are put back as they were."""
    saved = np.get_printoptions()
    try:
        yield
    finally:
        np.set_printoptions(**saved)


def _read_op4(path: Path, member: str, key: str, where: str) -> np.ndarray:
    """A matrix of a Nastran OUTPUT4 file (text or binary), by name after ``#`` or the file's only one (pyyeti)."""
    with _numpy_print_options_kept():
        from pyyeti.nastran import op4

        matrices = op4.read(str(path), into="dct", justmatrix=True)
    return np.asarray(matrices[_pick(list(matrices), member, path, key, where, "matrix", "matrices")])


def read_dmig(path, member: str = "", key: str = "matrix", where: str | None = None) -> MatrixData:
    """A square matrix of Nastran DMIG entries in a punch or bulk-data file, or an OUTPUT2 file (pyyeti's
    ``rddmig``), by name after ``#`` or the file's only one, with its (grid, component) labels ``n{grid}.u{c}``
    (a scalar point's component is 0). A symmetric entry (form 6), written as one triangle, is mirrored."""
    path = Path(path)
    where = where or str(path)
    if path.suffix.lower() != ".op2":
        with open(path, "rb") as handle:  # pyyeti fails on a file without DMIG with an error of its own
            if not any(line.lstrip().upper().startswith(b"DMIG") for line in handle):
                _fail(where, key, f"{path}: holds no DMIG entry (a line starting with DMIG)")
    with _numpy_print_options_kept():
        from pyyeti.nastran import bulk

        entries = bulk.rddmig(str(path), square=True) or {}
    frame = entries[_pick(list(entries), member, path, key, where, "DMIG entry", "DMIG entries")]
    rows, cols = list(frame.index), list(frame.columns)
    if not rows:
        _fail(where, key, f"{path}: its DMIG entry has a header but no values")
    if not all(isinstance(r, tuple) and len(r) == 2 for r in rows) or rows != cols:
        _fail(where, key, f"{path}: that DMIG entry is not square on (grid, component) pairs (form 1 or 6)")
    values = frame.to_numpy(dtype=float if not np.iscomplexobj(frame.to_numpy()) else complex)
    if np.iscomplexobj(values):
        _fail(where, key, f"{path}: holds complex values; the model's matrices are real")
    if len(rows) > MAX_FILE_DOF:
        _fail(where, key, f"{path}: {len(rows)} degrees of freedom, past the {MAX_FILE_DOF} read")
    return MatrixData(values, tuple(f"n{int(g)}.u{int(c)}" for g, c in rows))


def _is_matrix_market(path: Path) -> bool:
    with open(path, "rb") as handle:
        return handle.read(14).lower() == b"%%matrixmarket"


_FIELD = re.compile(r"\s*,\s*")


#: The keys whose matrices are symmetric by nature: Abaqus writes them as one triangle.
SYMMETRIC_KEYS = ("mass_kg", "damping_N_s_per_m", "stiffness_N_per_m")


def read_abaqus_mtx(path, key: str = "matrix", where: str | None = None) -> MatrixData:
    """A matrix written by Abaqus ``*MATRIX OUTPUT`` (module doc), dense, with (node, dof) labels where the file
    has them; one triangle is mirrored for the keys of :data:`SYMMETRIC_KEYS` only."""
    path = Path(path)
    where = where or str(path)
    entries: dict = {}
    kind = None
    with open(path, encoding="utf-8", errors="replace") as handle:
        for number, line in enumerate(handle, start=1):
            text = line.strip()
            if not text or text.startswith("*"):  # comments (**) and keyword lines
                continue
            fields = [f for f in _FIELD.split(text.rstrip(",")) if f]
            if len(fields) not in (3, 5) or (kind is not None and len(fields) != kind):
                _fail(
                    where,
                    key,
                    f"{path}, line {number}: {len(fields)} fields; an Abaqus matrix line is 'row node, row dof, column "
                    "node, column dof, value' (FORMAT=MATRIX INPUT) or 'row, column, value' (FORMAT=COORDINATE), "
                    "the same on every line",
                )
            kind = len(fields)
            try:
                ints = tuple(int(f) for f in fields[:-1])
                value = float(fields[-1].replace("D", "E").replace("d", "e"))
            except ValueError:
                _fail(where, key, f"{path}, line {number}: {text[:80]!r} is not whole numbers and a value")
            if kind == 3 and min(ints) < 1:
                _fail(where, key, f"{path}, line {number}: row and column numbers start at 1")
            row, col = (ints[:2], ints[2:]) if kind == 5 else ((ints[0],), (ints[1],))
            if (row, col) in entries:
                _fail(where, key, f"{path}, line {number}: entry {row} {col} given twice")
            entries[(row, col)] = value
    if not entries:
        _fail(where, key, f"{path}: no matrix entries (is it an Abaqus .mtx file?)")
    if kind == 5:
        labels = sorted({r for r, _ in entries} | {c for _, c in entries})
        index = {label: k for k, label in enumerate(labels)}
        names = tuple(f"n{node}.u{dof}" for node, dof in labels)
    else:
        size = max(max(r[0], c[0]) for r, c in entries)
        index = {(k + 1,): k for k in range(size)}
        names = None
    size = len(index)
    if size > MAX_FILE_DOF:
        _fail(where, key, f"{path}: {size} degrees of freedom, past the {MAX_FILE_DOF} read")
    out = np.zeros((size, size))
    for (r, c), v in entries.items():
        out[index[r], index[c]] = v
    lower = all(index[r] >= index[c] for r, c in entries)
    upper = all(index[r] <= index[c] for r, c in entries)
    if (lower or upper) and key in SYMMETRIC_KEYS:  # one triangle of a symmetric matrix
        out = out + out.T - np.diag(np.diag(out))
    return MatrixData(out, names)


def model_from_mapping(data: Mapping, folder, where: str, friction_only: bool = False):
    """The coupled model a model file's mapping ``data`` describes (module doc); ``folder`` is where its matrix files
    are looked for, ``where`` names the file in messages. With ``friction_only``, the model's parts without its
    friction coefficient (:class:`FrictionModel`, for a chart over it); the file must give ``friction``."""
    folder = Path(folder)
    if not isinstance(data, Mapping):
        raise InputError(f"{where}: a model file holds a mapping of the model's keys", parameter="model")
    allowed = {"mass_kg", "damping_N_s_per_m", "stiffness_N_per_m", "delayed_stiffness_N_per_m", "friction"}
    allowed |= {"dof_names", "contacts"}
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise InputError(
            f"{where}: unknown key(s) {', '.join(map(repr, unknown))}; a model has {', '.join(sorted(allowed))}",
            parameter=str(unknown[0]),
        )
    for key in ("mass_kg", "damping_N_s_per_m", "stiffness_N_per_m"):
        if key not in data:
            _fail(where, key, f"is missing: {MATRIX_KEYS[key]}")
    delayed, friction = data.get("delayed_stiffness_N_per_m"), data.get("friction")
    if (delayed is None) == (friction is None):
        _fail(
            where,
            "delayed_stiffness_N_per_m",
            "give either delayed_stiffness_N_per_m (D) or friction: {coupling_N_per_m, coefficient, delayed_fraction}",
        )
    names = data.get("dof_names") or ()
    if not isinstance(names, (list, tuple)) or not all(isinstance(x, (str, int)) for x in names):
        _fail(where, "dof_names", "must be a list of names, one per degree of freedom")
    read = {key: read_matrix(data[key], key, folder, where) for key in SYMMETRIC_KEYS}
    if delayed is not None:
        read["delayed_stiffness_N_per_m"] = read_matrix(delayed, "delayed_stiffness_N_per_m", folder, where)
    else:
        if not isinstance(friction, Mapping):
            _fail(where, "friction", "must be a mapping of coupling_N_per_m, coefficient and delayed_fraction")
        unknown = sorted(set(friction) - set(FRICTION_KEYS))
        if unknown:
            _fail(where, f"friction.{unknown[0]}", f"unknown key; friction has {', '.join(FRICTION_KEYS)}")
        for key in ("coupling_N_per_m", "coefficient"):
            if key not in friction:
                _fail(where, f"friction.{key}", f"is missing: {FRICTION_KEYS[key]}")
        friction = {k: (_numbers_as_written(v) if k != "coupling_N_per_m" else v) for k, v in friction.items()}
        for key in ("coefficient", "delayed_fraction"):
            if key in friction and (isinstance(friction[key], bool) or not isinstance(friction[key], (int, float))):
                _fail(where, f"friction.{key}", f"must be a number, got {friction[key]!r}")
        key = "friction.coupling_N_per_m"
        read[key] = read_matrix(friction["coupling_N_per_m"], key, folder, where)
    labelled = {k: m.labels for k, m in read.items() if m.labels is not None}
    if labelled:  # the largest set of labels is the model's; a matrix on fewer of them is placed among them
        reference_key = max(labelled, key=lambda k: len(labelled[k]))
        reference = labelled[reference_key]
        place = {label: i for i, label in enumerate(reference)}
        for key, labels in labelled.items():
            missing = [x for x in labels if x not in place]
            if missing:
                _fail(
                    where,
                    key,
                    f"its file has degree(s) of freedom {', '.join(missing[:5])} that {reference_key} has not",
                )
            if labels != reference:
                full = np.zeros((len(reference), len(reference)))
                at = [place[x] for x in labels]
                full[np.ix_(at, at)] = read[key].values
                read[key] = MatrixData(full, reference)
        if not names:
            names = reference
    m, c, k = (read[key].values for key in SYMMETRIC_KEYS)
    try:
        if delayed is not None:
            if friction_only:
                _fail(
                    where,
                    "friction",
                    "a chart over the friction coefficient needs the model's friction as friction: "
                    "{coupling_N_per_m, coefficient, delayed_fraction}, not delayed_stiffness_N_per_m",
                )
            return CoupledModel(m, c, k, read["delayed_stiffness_N_per_m"].values, tuple(names))
        kf = read["friction.coupling_N_per_m"].values
        model = CoupledModel.from_friction(
            m, c, k, kf, friction["coefficient"], friction.get("delayed_fraction", 1.0), tuple(names)
        )
        if friction_only:
            return FrictionModel(m, c, k, kf, float(friction.get("delayed_fraction", 1.0)), model.dof_names)
        return model
    except InputError as err:
        if str(err).startswith(where):
            raise
        raise InputError(f"{where}: {err}", parameter=err.parameter) from None


@dataclass(frozen=True, eq=False)
class ModelFile:
    """A model file read: its ``path``, the ``model`` at its own friction coefficient, and for a file that gives
    ``friction``, its ``friction`` parts (:class:`FrictionModel`) and ``coefficient``; both None for one that gives
    ``delayed_stiffness_N_per_m``."""

    path: str
    model: CoupledModel
    friction: FrictionModel | None
    coefficient: float | None
    contacts: tuple = ()

    @property
    def digest(self) -> str:
        """A hash of the model's values (matrices, friction parts, names): it changes when any matrix file does."""
        h = hashlib.sha256()
        parts = [self.model.mass_kg, self.model.damping_N_s_per_m, self.model.stiffness_N_per_m]
        parts.append(self.model.delayed_stiffness_N_per_m)
        if self.friction is not None:
            parts += [self.friction.stiffness_N_per_m, self.friction.coupling_N_per_m]
            parts.append(np.array([self.friction.delayed_fraction, self.coefficient]))
        for a in parts:
            h.update(np.ascontiguousarray(a, dtype=float).tobytes())
        h.update("\0".join(self.model.dof_names).encode())
        h.update(repr(self.contacts).encode())
        return h.hexdigest()[:16]


def read_model_file(path) -> ModelFile:
    """Read the YAML or JSON model file at ``path`` (module doc), strictly as a config file is read (a key given
    twice, a zero-padded number, a file that is not a regular UTF-8 file are refused).

    Raises
    ------
    squeal_delay.errors.InputError
        Naming the file and the key (``parameter`` is the key, or ``"model"`` for the file as a whole).
    """
    path = Path(path)
    try:
        data = read_config_file(path, kind="model")
    except ConfigError as err:
        raise InputError(str(err), parameter="model") from None
    model = model_from_mapping(data, path.parent, str(path))
    if "friction" not in data:
        if "contacts" in data:
            _fail(str(path), "contacts", "contacts need the model's friction as friction: {coupling_N_per_m, ...}")
        return ModelFile(str(path), model, None, None)
    friction = model_from_mapping(data, path.parent, str(path), friction_only=True)
    coefficient = float(data["friction"]["coefficient"])
    contacts = _contacts(data.get("contacts"), friction, coefficient, str(path))
    return ModelFile(str(path), model, friction, coefficient, contacts)


#: The keys of a contact, with what each is.
CONTACT_KEYS = {
    "name": "the contact's name (default c1, c2, ...)",
    "normal": "its normal direction: a degree of freedom's name, or a vector over them",
    "tangential": "its tangential direction (where its friction acts): a name or a vector",
    "stiffness_N_per_m": "kappa, the contact stiffness, N/m (> 0)",
    "preload_N": "N0, the normal force at rest, N (> 0)",
    "spring_in_stiffness": "whether K holds the contact's normal spring kappa n n^T (default true)",
}


def _direction(value, names, where: str, key: str) -> tuple[float, ...]:
    if isinstance(value, str):
        if value not in names:
            _fail(where, key, f"{value!r} is not a degree of freedom ({', '.join(names)})")
        return tuple(1.0 if n == value else 0.0 for n in names)
    if not isinstance(value, (list, tuple)) or len(value) != len(names):
        _fail(where, key, f"must be a degree of freedom's name or a vector of {len(names)} numbers")
    if any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in value):
        _fail(where, key, "must be a vector of numbers")
    return tuple(float(v) for v in value)


def _contacts(value, friction: FrictionModel, coefficient: float, where: str) -> tuple:
    """The contacts of a model file (module doc), checked against its friction matrix."""
    if value is None:
        return ()
    if not isinstance(value, list) or not value:
        _fail(where, "contacts", "must be a list of contacts, each a mapping of " + ", ".join(CONTACT_KEYS))
    names = friction.dof_names or tuple(f"x{k + 1}" for k in range(friction.mass_kg.shape[0]))
    out = []
    for i, item in enumerate(value, start=1):
        key = f"contacts[{i}]"
        if not isinstance(item, Mapping):
            _fail(where, key, "must be a mapping of " + ", ".join(CONTACT_KEYS))
        unknown = sorted(set(item) - set(CONTACT_KEYS))
        if unknown:
            _fail(where, f"{key}.{unknown[0]}", f"unknown key; a contact has {', '.join(CONTACT_KEYS)}")
        for k in ("normal", "tangential", "stiffness_N_per_m", "preload_N"):
            if k not in item:
                _fail(where, f"{key}.{k}", f"is missing: {CONTACT_KEYS[k]}")
        numbers = {k: _numbers_as_written(item[k]) for k in ("stiffness_N_per_m", "preload_N")}
        for k, v in numbers.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                _fail(where, f"{key}.{k}", f"must be a number, got {v!r}")
        spring = item.get("spring_in_stiffness", True)
        if not isinstance(spring, bool):
            _fail(where, f"{key}.spring_in_stiffness", f"must be true or false, got {spring!r}")
        try:
            out.append(
                Contact(
                    _direction(item["normal"], names, where, f"{key}.normal"),
                    _direction(item["tangential"], names, where, f"{key}.tangential"),
                    float(numbers["stiffness_N_per_m"]),
                    float(numbers["preload_N"]),
                    coefficient,
                    friction.delayed_fraction,
                    spring,
                    str(item.get("name", f"c{i}")),
                )
            )
        except InputError as err:
            _fail(where, f"{key}.{err.parameter}", str(err).split(": ", 1)[-1])
    given = friction.coupling_N_per_m
    made = contacts_coupling(out, len(names))
    if not np.allclose(made, given, rtol=0, atol=1e-9 * max(float(np.abs(given).max()), 1e-300)):
        i, j = np.unravel_index(np.argmax(np.abs(made - given)), given.shape)
        _fail(
            where,
            "contacts",
            f"the contacts' kappa t n^T sum to {made[i, j]:.6g} at ({i + 1}, {j + 1}), friction.coupling_N_per_m "
            f"holds {given[i, j]:.6g}: the contacts must be the model's friction",
        )
    if len({c.name for c in out}) != len(out):
        _fail(where, "contacts", "each contact needs its own name")
    return tuple(out)
