"""A brake's modes: the mode sheet, and which mode squeals first as the delay grows (Sec. 3.2-3.4 per mode).

A mode sheet is a tab-separated file, one row per mode (columns ``mode``, ``natural_frequency_hz``,
``damping_ratio``, ``coupling_per_s2`` and optionally ``label``; schema ``schemas/modes.schema.yaml``), as
complex eigenvalue analysis or a modal test gives them. :func:`read_mode_sheet` reads and checks it, naming
the row and column of any problem; :func:`propensity_table` gives each mode's regime, minimum destabilizing
delay tau* and onset frequency from the closed form of :func:`squeal_delay.stability.direct.minimum_delay`,
vectorized over the sheet.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from squeal_delay.errors import ModeSheetError
from squeal_delay.model.mode import ModeArrays, ModeParameters
from squeal_delay.schemas import load_schema
from squeal_delay.stability.direct import minimum_delay, squared_crossing_frequencies, unstable_at_zero_delay

__all__ = [
    "MAX_PIPELINE_MODES",
    "MAX_SHEET_ROWS",
    "MODE_COLUMNS",
    "PROPENSITY_COLUMNS",
    "SHEET_REGIMES",
    "ModeSheet",
    "read_mode_sheet",
    "sheet_regimes",
    "propensity_table",
    "propensity_ranking",
]

#: Columns of a mode sheet: the required ones, then the optional label.
MODE_COLUMNS = ("mode", "natural_frequency_hz", "damping_ratio", "coupling_per_s2", "label")

#: Columns of the propensity table, in order.
PROPENSITY_COLUMNS = (
    "mode",
    "label",
    "natural_frequency_hz",
    "damping_ratio",
    "coupling_per_s2",
    "regime",
    "min_delay_s",
    "onset_freq_hz",
    "unstable_at_zero_delay",
)

#: Regimes of a mode, as the propensity table names them.
SHEET_REGIMES = {
    "two_crossings": "two crossing frequencies: stable and unstable delay intervals can alternate",
    "one_crossing": "one crossing frequency (k_n <= -omega_n^2): every crossing destabilizes",
    "delay_independent": "no root crosses the imaginary axis: stability does not depend on the delay",
    "unstable_at_zero": "k_n > omega_n^2: unstable already at tau = 0",
    "zero_root": "k_n = omega_n^2: s = 0 is a root at every delay (never asymptotically stable)",
}


#: The most modes a sheet may hold (the propensity table is vectorized: a million modes take seconds).
MAX_SHEET_ROWS = 1_000_000

#: The most modes the pipeline takes from ``mode_sheet`` (three jobs and a report section each); a bigger
#: sheet is ranked by ``squeal-delay propensity`` and its leading modes put in a sheet of their own.
MAX_PIPELINE_MODES = 200


@dataclass(frozen=True, eq=False)
class ModeSheet:
    """The modes of a sheet in its order: names, labels and the parameters of :class:`ModeParameters`."""

    path: str
    names: tuple[str, ...]
    labels: tuple[str, ...]
    natural_frequency_hz: np.ndarray
    damping_ratio: np.ndarray
    coupling_per_s2: np.ndarray

    def __len__(self) -> int:
        return len(self.names)

    def modes(self) -> ModeArrays:
        return ModeArrays.from_parameters(self.natural_frequency_hz, self.damping_ratio, self.coupling_per_s2)

    def mode(self, name: str) -> ModeParameters:
        """One mode by name."""
        i = self.names.index(name)
        return ModeParameters(
            float(self.natural_frequency_hz[i]), float(self.damping_ratio[i]), float(self.coupling_per_s2[i])
        )

    def label(self, name: str) -> str:
        return self.labels[self.names.index(name)]


def _schema() -> dict:
    return load_schema("modes")


def read_mode_sheet(path) -> ModeSheet:
    """Read and check a mode sheet (see the module docstring). Rows are numbered from 1 after the header.

    Raises :class:`ModeSheetError` for a missing or empty file, a wrong delimiter, a missing or unknown
    column, a duplicate mode name, text where a number belongs, or a value outside what the schema allows.
    """
    from squeal_delay.sheets import read_sheet

    records = read_sheet(path, _schema(), "mode sheet", "mode", ModeSheetError, MAX_SHEET_ROWS)
    return ModeSheet(
        path=str(path),
        names=tuple(r["mode"] for r in records),
        labels=tuple(r.get("label", "") for r in records),
        natural_frequency_hz=np.array([r["natural_frequency_hz"] for r in records], dtype=float),
        damping_ratio=np.array([r["damping_ratio"] for r in records], dtype=float),
        coupling_per_s2=np.array([r["coupling_per_s2"] for r in records], dtype=float),
    )


def sheet_regimes(modes: ModeArrays) -> np.ndarray:
    """The regime of each mode (a key of :data:`SHEET_REGIMES`), elementwise.

    In order of precedence: ``zero_root`` where k_n = omega_n^2 (to rounding), ``unstable_at_zero`` where
    k_n > omega_n^2, ``two_crossings`` or ``one_crossing`` by the number of crossing frequencies, and
    ``delay_independent`` where there is none (or only the double-root boundary, where roots touch the axis
    without crossing it).
    """
    wn2, n, kn = modes.omega_n_sq, modes.damping_rate_1_s, modes.coupling_per_s2
    w_minus, w_plus, double = squared_crossing_frequencies(wn2, n, kn)
    crossings = np.where(double, 0, np.isfinite(w_minus).astype(int) + np.isfinite(w_plus).astype(int))
    zero_root = np.abs(kn - wn2) <= 4.0 * np.finfo(float).eps * wn2
    return np.select(
        [zero_root, unstable_at_zero_delay(modes), crossings == 2, crossings == 1],
        ["zero_root", "unstable_at_zero", "two_crossings", "one_crossing"],
        "delay_independent",
    )


def propensity_table(sheet: ModeSheet) -> dict[str, np.ndarray]:
    """The columns of :data:`PROPENSITY_COLUMNS` for every mode of ``sheet``, in its order.

    ``min_delay_s`` is tau* (s): 0 where the mode is unstable at tau = 0, inf where no delay destabilizes it;
    ``onset_freq_hz`` is the frequency of the root pair that crosses at tau* (NaN where undefined).
    """
    modes = sheet.modes()
    tau, onset = minimum_delay(modes)
    return {
        "mode": np.array(sheet.names, dtype=object),
        "label": np.array(sheet.labels, dtype=object),
        "natural_frequency_hz": sheet.natural_frequency_hz,
        "damping_ratio": sheet.damping_ratio,
        "coupling_per_s2": sheet.coupling_per_s2,
        "regime": sheet_regimes(modes),
        "min_delay_s": tau,
        "onset_freq_hz": onset,
        "unstable_at_zero_delay": unstable_at_zero_delay(modes),
    }


def propensity_ranking(table: dict[str, np.ndarray]) -> np.ndarray:
    """Row order from the first mode to squeal as the delay grows (smallest tau*) to the last; ties keep the
    sheet's order."""
    return np.argsort(np.asarray(table["min_delay_s"], dtype=float), kind="stable")
