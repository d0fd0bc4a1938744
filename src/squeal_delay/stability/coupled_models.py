"""The analyses of the models sheet's coupled models (beyond the paper; :mod:`squeal_delay.model.sheet`): what the
pipeline's rules compute for each model, and the summary table over all of them.

Per model, at its own friction coefficient and over its friction range:

- the exact crossing table and stability facts (:func:`squeal_delay.stability.coupled.analyse_coupled`);
- the CEA picture (:func:`cea_picture`): the rightmost roots against mu at tau = 0 and at the sheet's delays, the
  flutter boundary mu* and the flutter pair's shape;
- the exact (mu, tau) chart (:func:`chart_for_model`);
- one row of the summary table (:func:`table_row`, columns :data:`TABLE_COLUMNS`).
"""

from __future__ import annotations

import numpy as np

from squeal_delay.model.sheet import SheetModel
from squeal_delay.stability.coupled import shape_table
from squeal_delay.stability.coupled_charts import (
    CEA_COLUMNS,
    FrictionChart,
    cea_table,
    flutter_coefficient,
    flutter_mode,
    friction_chart,
)

__all__ = ["TABLE_COLUMNS", "cea_picture", "chart_for_model", "chart_summary", "table_row"]

#: The columns of the models' summary table (``results/coupled/models.csv``).
TABLE_COLUMNS = (
    "model",
    "label",
    "dof",
    "friction_coefficient",
    "delayed_fraction",
    "unstable_at_zero_delay",
    "delay_independent",
    "delay_margin_s",
    "onset_freq_hz",
    "onset_dof",
    "flutter_coefficient",
    "flutter_freq_hz",
    "flutter_dofs",
)


def cea_picture(item: SheetModel, points: int, delayed_points: int, count: int) -> tuple[dict, dict]:
    """The CEA picture of a sheet model over its friction range: the table of
    :func:`squeal_delay.stability.coupled_charts.cea_table` (columns :data:`CEA_COLUMNS`), on ``points`` friction
    coefficients at tau = 0 and ``delayed_points`` at each of the sheet's delays, and its summary: the model's own
    coefficient, the delay-free flutter boundary mu* over the range (None if none) and, where there is one, the
    flutter pair's root (1/s) and shape per degree of freedom (:func:`flutter_mode`)."""
    friction = item.file.friction
    parts = [cea_table(friction, np.linspace(item.friction_from, item.friction_to, points), (0.0,), count)]
    delayed = np.linspace(item.friction_from, item.friction_to, delayed_points)
    parts += [cea_table(friction, delayed, (tau,), count) for tau in item.cea_delays_s]
    table = {name: np.concatenate([p[name] for p in parts]) for name in CEA_COLUMNS}
    mu = flutter_coefficient(friction, item.friction_from, item.friction_to)
    summary = {
        "model": item.name,
        "dof_names": list(friction.dof_names),
        "friction_coefficient": item.file.coefficient,
        "delayed_fraction": friction.delayed_fraction,
        "friction_from": item.friction_from,
        "friction_to": item.friction_to,
        "delays_s": [0.0, *item.cea_delays_s],
        "flutter_coefficient": mu,
        "flutter_root": None,
        "flutter_mode": None,
    }
    if mu is not None:
        root, shape, share = flutter_mode(friction, mu)
        summary["flutter_root"] = {"real": root.real, "imag": root.imag, "freq_hz": root.imag / (2 * np.pi)}
        summary["flutter_mode"] = shape_table(friction.dof_names, shape, share)
    return table, summary


def chart_for_model(item: SheetModel, friction_points: int, delay_points: int) -> FrictionChart:
    """The exact (mu, tau) chart of a sheet model over its friction range and 0 < tau <= its tau_max_s."""
    return friction_chart(
        item.file.friction, item.friction_from, item.friction_to, friction_points, item.tau_max_s, delay_points
    )


def chart_summary(item: SheetModel, friction_points: int, delay_points: int) -> dict:
    """The JSON beside a sheet model's chart (what ``coupled-chart`` writes, and the model's own coefficient)."""
    return {
        "model": item.name,
        "dof": item.file.model.dof,
        "delayed_fraction": item.file.friction.delayed_fraction,
        "friction_coefficient": item.file.coefficient,
        "friction_from": item.friction_from,
        "friction_to": item.friction_to,
        "friction_points": friction_points,
        "tau_max_s": item.tau_max_s,
        "delay_points": delay_points,
    }


def _leading(mode: dict | None, k: int) -> str:
    if not mode:
        return ""
    ranked = sorted(mode, key=lambda name: -mode[name]["participation"])
    return " ".join(ranked[:k])


def table_row(item: SheetModel, stability: dict, cea: dict) -> dict:
    """One row of :data:`TABLE_COLUMNS` from a model's stability summary
    (:func:`squeal_delay.stability.coupled.stability_summary`) and CEA summary (:func:`cea_picture`): the onset mode's
    leading degree of freedom, and the flutter pair's two leading ones (in modal coordinates, the modes that merge).
    """
    root = cea["flutter_root"]
    return {
        "model": item.name,
        "label": item.label,
        "dof": stability["dof"],
        "friction_coefficient": item.file.coefficient,
        "delayed_fraction": item.file.friction.delayed_fraction,
        "unstable_at_zero_delay": stability["unstable_at_zero_delay"],
        "delay_independent": stability["delay_independent"],
        "delay_margin_s": "" if stability["delay_margin_s"] is None else stability["delay_margin_s"],
        "onset_freq_hz": "" if stability["onset_freq_hz"] is None else stability["onset_freq_hz"],
        "onset_dof": _leading(stability["onset_mode"], 1),
        "flutter_coefficient": "" if cea["flutter_coefficient"] is None else cea["flutter_coefficient"],
        "flutter_freq_hz": "" if root is None else abs(root["freq_hz"]),
        "flutter_dofs": _leading(cea["flutter_mode"], 2),
    }
