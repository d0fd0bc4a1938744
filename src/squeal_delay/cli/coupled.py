"""``coupled-stability`` and ``coupled-roots``: a brake's reduced model of n degrees of freedom, its exact crossings
over the delay and its rightmost roots at one delay."""

from __future__ import annotations

from pathlib import Path

from squeal_delay.errors import InputError, UsageError
from squeal_delay.io import csv_text, json_text

#: The columns of a root list (coupled-roots --format csv).
COUPLED_ROOT_COLUMNS = ("real", "imag", "freq_hz", "residual")


def read_model_parts(text: str, contacts_for: tuple[str, str] | None = None):
    """The model file ``text`` names, read (:class:`squeal_delay.model.files.ModelFile`: the model, its friction
    and its contacts), or an error naming the file and key. ``contacts_for`` = (option, why): the option that
    needs the file's contacts, and why, blamed if the file names none."""
    from squeal_delay.model.files import read_model_file

    if not text.strip():
        raise UsageError("MODEL", "is empty: give a model file (YAML or JSON)")
    try:
        read = read_model_file(text)
    except InputError as err:
        raise UsageError("MODEL", str(err)) from None
    if contacts_for is not None and not read.contacts:
        option, why = contacts_for
        raise UsageError(
            option,
            f"{text} names no contacts: {why}; give its contacts (normal, tangential, stiffness_N_per_m, preload_N) "
            "under contacts, with its friction (docs/coupled.md)",
        )
    return read


def read_model(text: str, friction_only: bool = False):
    """The coupled model of the YAML or JSON model file ``text`` names (an error naming the file and key); with
    ``friction_only`` its parts without the friction coefficient (the file must give ``friction``)."""
    read = read_model_parts(text)
    if not friction_only:
        return read.model
    if read.friction is None:
        raise UsageError(
            "MODEL",
            f"{text}: key 'friction': a chart over the friction coefficient needs the model's friction as friction: "
            "{coupling_N_per_m, coefficient, delayed_fraction}, not delayed_stiffness_N_per_m",
        )
    return read.friction


def run_coupled_stability(args) -> str:
    from squeal_delay.stability.coupled import CROSSING_COLUMNS, analyse_coupled, crossing_rows, stability_summary
    from squeal_delay.stability.tables import text_table

    model = read_model(args.model)
    try:
        result = analyse_coupled(model, args.tau_max_s, args.route)
    except InputError as err:
        option = {"tau_max_s": "--tau-max-s", "model": "--route" if args.route == "exact" else "MODEL"}.get(
            err.parameter, "MODEL"
        )
        raise UsageError(option, str(err)) from None
    rows = crossing_rows(result)
    if args.format == "csv":
        return csv_text(CROSSING_COLUMNS, rows)
    if args.format == "json":
        return json_text(stability_summary(result))
    lines = [
        f"Model: {args.model}, {model.dof} degree{'s' if model.dof > 1 else ''} of freedom "
        f"({', '.join(model.dof_names)})",
        f"Unstable roots without delay: {result.delay_free_unstable}; for small tau > 0: "
        f"{result.unstable_at_zero_delay}",
    ]
    margin = result.delay_margin_s
    if result.zero_root:
        lines.append("s = 0 is a root at every delay (det(K - D) = 0): no delay makes the model asymptotically stable")
    elif result.axis_roots_stay:
        lines.append(
            "Roots on the imaginary axis without delay that the delay does not move off it (to first order): "
            "the model is at best marginally stable, and no interval is claimed stable"
        )
    elif margin is None:
        lines.append("Delay margin: none (no delay destabilizes the model: stable at every delay)")
    elif margin == 0.0:
        lines.append("Delay margin: 0 s (unstable at small delays)")
    else:
        from squeal_delay.stability.coupled import onset_mode

        lines.append(f"Delay margin: {margin:.10g} s, the onset at {result.onset_freq_hz:.8g} Hz")
        _, share = onset_mode(result)
        parts = ", ".join(f"{n} {100 * p:.1f}%" for n, p in zip(model.dof_names, share))
        lines.append(f"The onset mode's participation (share of its kinetic energy): {parts}")
    lines.append("")
    if rows:
        formats = {
            "delay_s": lambda v: f"{v:.9g}",
            "omega_rad_s": lambda v: f"{v:.10g}",
            "freq_hz": lambda v: f"{v:.8g}",
            "root_tendency": lambda v: f"{v:+d}",
            "multiplicity": str,
            "unstable_before": str,
            "unstable_after": str,
        }
        lines.append(text_table(CROSSING_COLUMNS, rows, formats).rstrip("\n"))
    else:
        lines.append(f"No crossing for 0 < tau <= {args.tau_max_s:g} s.")
    intervals = result.stable_intervals()
    lines += ["", "Stable for tau in: " + (", ".join(f"({a:.9g}, {b:.9g}) s" for a, b in intervals) or "no interval")]
    return "\n".join(lines) + "\n"


def run_coupled_roots(args) -> str:
    from squeal_delay.stability.coupled_spectrum import coupled_rightmost_roots
    from squeal_delay.stability.tables import text_table

    model = read_model(args.model)
    try:
        roots = coupled_rightmost_roots(model, args.delay_s, args.count)
    except InputError as err:
        raise UsageError("--delay-s", str(err)) from None
    rows = []
    for r in roots:
        for _ in range(r.multiplicity):
            rows.append({"real": r.value.real, "imag": r.value.imag, "freq_hz": r.freq_hz, "residual": r.residual})
    rows = rows[: args.count]
    if args.format == "csv":
        return csv_text(COUPLED_ROOT_COLUMNS, rows)
    if args.format == "json":
        return json_text(rows)
    formats = {k: (lambda v: f"{v:.12g}") for k in ("real", "imag", "freq_hz")} | {"residual": lambda v: f"{v:.2g}"}
    head = f"Rightmost roots (Im s >= 0, repeated by multiplicity) at tau = {args.delay_s:g} s of {args.model}:"
    unstable = sum(1 for r in rows if r["real"] > 0)
    tail = f"{unstable} of these lie in Re s > 0" if rows else "no root found"
    return head + "\n" + text_table(COUPLED_ROOT_COLUMNS, rows, formats) + tail + "\n"


def run_coupled_chart(args) -> str:
    """coupled-chart: the exact (mu, tau) chart of a model with friction, as files under --out (and its figure)."""
    from squeal_delay.plotting.coupled import plot_friction_chart
    from squeal_delay.plotting.style import save_figure
    from squeal_delay.stability.coupled_charts import friction_chart, write_friction_chart

    model = read_model(args.model, friction_only=True)
    if not args.friction_to > args.friction_from:
        raise UsageError(
            "--friction-to", f"must be > --friction-from ({args.friction_from:g}), got {args.friction_to:g}"
        )
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError("--out", f"{args.out!r} is a file, not a folder")
    try:
        chart = friction_chart(
            model, args.friction_from, args.friction_to, args.friction_points, args.tau_max_s, args.delay_points
        )
    except InputError as err:
        raise UsageError("--tau-max-s" if err.parameter == "tau_max_s" else "MODEL", str(err)) from None
    paths = {name: out / name for name in ("counts.parquet", "curves.csv", "chart.json", "chart.png", "chart.svg")}
    summary = {
        "model": str(args.model),
        "dof": len(model.dof_names),
        "delayed_fraction": model.delayed_fraction,
        "friction_from": args.friction_from,
        "friction_to": args.friction_to,
        "friction_points": args.friction_points,
        "tau_max_s": args.tau_max_s,
        "delay_points": args.delay_points,
    }
    write_friction_chart(chart, paths["counts.parquet"], paths["curves.csv"], paths["chart.json"], summary)
    save_figure(
        plot_friction_chart(paths["counts.parquet"], paths["curves.csv"], paths["chart.json"]),
        paths["chart.png"],
        paths["chart.svg"],
    )
    flutter = "none in the range" if chart.flutter_coefficient is None else f"{chart.flutter_coefficient:.10g}"
    return "".join(f"wrote {p}\n" for p in paths.values()) + f"flutter without delay at mu* = {flutter}\n"
