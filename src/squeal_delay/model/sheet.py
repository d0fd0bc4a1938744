"""The models sheet: the coupled models the pipeline analyses (beyond the paper), one row per model file.

A models sheet is a tab-separated file (schema ``schemas/models.schema.yaml``): per row the model's name, its model
file (:mod:`squeal_delay.model.files`; it must give ``friction``, since the pipeline's pictures sweep the friction
coefficient), the delay range of its crossing table and (mu, tau) chart, the friction range of its CEA picture and
chart, the delays at which the CEA picture is drawn again, and a label. :func:`read_model_sheet` reads and checks
the sheet and every model file it names, so that a bad model stops the pipeline before any job.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from squeal_delay.errors import InputError, ModelSheetError
from squeal_delay.model.files import ModelFile, read_model_file
from squeal_delay.schemas import load_schema

__all__ = ["MAX_CEA_DELAYS", "MAX_PIPELINE_MODELS", "SheetModel", "read_model_sheet"]

#: The most coupled models the pipeline takes from a sheet (six jobs and a report section each).
MAX_PIPELINE_MODELS = 50

#: The most delays at which a model's CEA picture is drawn besides tau = 0.
MAX_CEA_DELAYS = 4


@dataclass(frozen=True, eq=False)
class SheetModel:
    """One model of the sheet: its name, its file read (:class:`ModelFile`) and how the pipeline analyses it."""

    name: str
    file: ModelFile
    tau_max_s: float
    friction_from: float
    friction_to: float
    cea_delays_s: tuple[float, ...]
    label: str
    run_delay_s: float | None = None
    run_pulse_dof: int = 0

    def __repr__(self) -> str:  # a job's params: what it was made with, in full (Snakemake reruns on a change)
        return (
            f"SheetModel(name={self.name!r}, file={self.file.path!r}, values={self.file.digest}, "
            f"tau_max_s={self.tau_max_s!r}, "
            f"friction_from={self.friction_from!r}, friction_to={self.friction_to!r}, "
            f"cea_delays_s={self.cea_delays_s!r}, label={self.label!r}, run_delay_s={self.run_delay_s!r}, "
            f"run_pulse_dof={self.run_pulse_dof!r})"
        )


def _delays(text: str, tau_max_s: float, fail) -> tuple[float, ...]:
    if not text.strip():
        return (tau_max_s / 4,)
    parts = [p.strip() for p in text.split(",")]
    values = []
    for part in parts:
        try:
            value = float(part)
        except ValueError:
            fail(f"{part!r} is not a number; give up to {MAX_CEA_DELAYS} delays in s, separated by commas")
        if not (math.isfinite(value) and 0 < value <= 1.0):
            fail(f"{part} is not a delay 0 < value <= 1 s")
        values.append(value)
    if len(values) > MAX_CEA_DELAYS:
        fail(f"{len(values)} delays, more than the {MAX_CEA_DELAYS} a CEA picture shows")
    if len(set(values)) < len(values):
        fail("a delay is given twice")
    return tuple(values)


def read_model_sheet(path) -> tuple[SheetModel, ...]:
    """Read and check a models sheet and the model files it names (module doc). Rows are numbered from 1 after the
    header.

    Raises
    ------
    squeal_delay.errors.ModelSheetError
        Naming the sheet, the row and the column, and for a bad model file the file and its key.
    """
    from squeal_delay.sheets import read_sheet

    records = read_sheet(path, load_schema("models"), "models sheet", "model", ModelSheetError, MAX_PIPELINE_MODELS)
    out = []
    for row, r in enumerate(records, start=1):

        def fail(problem, column="cea_delays_s", row=row, name=r["model"]):
            raise ModelSheetError(f"{path}: row {row} (model {name!r}), column '{column}': {problem}")

        if not r["friction_to"] > r["friction_from"]:
            fail(f"{r['friction_to']!r} must be > friction_from ({r['friction_from']!r})", "friction_to")
        delays = _delays(r.get("cea_delays_s", ""), r["tau_max_s"], fail)
        try:
            read = read_model_file(r["file"])
        except InputError as err:
            fail(str(err), "file")
        if read.friction is None:
            fail(
                f"{r['file']}: the pipeline sweeps the friction coefficient, so a model of the sheet gives friction: "
                "{coupling_N_per_m, coefficient, delayed_fraction} in place of delayed_stiffness_N_per_m",
                "file",
            )
        names = read.model.dof_names
        dof = r.get("run_pulse_dof")
        if dof is not None and dof not in names:
            fail(f"{dof!r} is not a degree of freedom of {r['file']} ({', '.join(names)})", "run_pulse_dof")
        if dof is not None and "run_delay_s" not in r:
            fail("a pulse for the time runs needs their delay, run_delay_s", "run_pulse_dof")
        out.append(
            SheetModel(
                r["model"],
                read,
                r["tau_max_s"],
                r["friction_from"],
                r["friction_to"],
                delays,
                r.get("label", ""),
                r.get("run_delay_s"),
                names.index(dof) if dof is not None else 0,
            )  # fmt: skip
        )
    return tuple(out)
