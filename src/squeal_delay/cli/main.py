"""The ``squeal-delay`` command line: thin subcommands over the library.

``squeal-delay stability``  crossings of the direct method (paper Sec. 2.2, Table 1)
``squeal-delay roots``      rightmost characteristic roots by collocation + Newton (the independent check)
``squeal-delay simulate``   time response, linear or with contact separation (Sec. 4.1, 4.2)
``squeal-delay tf-metrics`` time-frequency metrics of a signal file (Sec. 5)
``squeal-delay propensity`` regime, tau* and onset frequency of every mode of a mode sheet (Sec. 3.2-3.4)
``squeal-delay orbit``      the squeal limit cycle at one delay: amplitude, pitch, Floquet stability (Sec. 4.2.1)
``squeal-delay orbit-branch`` the branch of limit cycles over the delay or the coupling, and the band's edges

Defaults are the config schema's (``squeal_delay/schemas/config.schema.yaml``), the pipeline's only source.

A user's mistake (bad option value) ends with exit status 2 and a message naming the option.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
from pathlib import Path

from squeal_delay import __version__
from squeal_delay.errors import ModeSheetError, SignalError, UsageError
from squeal_delay.io import csv_text, json_text
from squeal_delay.model.mode import ModeParameters
from squeal_delay.pipeline.layout import ResultsLayout
from squeal_delay.pipeline.specs import CHARTS, schema_default
from squeal_delay.progress import Step
from squeal_delay.schemas import load_schema
from squeal_delay.stability.direct import REGIMES, analyse
from squeal_delay.stability.tables import (
    ROOT_COLUMNS,
    STABILITY_COLUMNS,
    root_rows,
    stability_rows,
    stability_summary,
    text_table,
)

__all__ = ["main", "build_parser"]


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return value


def _bounded(kind: str, unit: str):
    def convert(text: str) -> float:
        value = _number(text)
        if kind == "positive" and not value > 0.0:
            raise argparse.ArgumentTypeError(f"must be > 0 ({unit}), got {text!r}")
        if kind == "nonnegative" and not value >= 0.0:
            raise argparse.ArgumentTypeError(f"must be >= 0 ({unit}), got {text!r}")
        return value

    convert.__name__ = f"{kind} number"
    return convert


def _schema_range(section: str, key: str):
    """A converter for the config schema's ``section.key`` that enforces its range, and the range in words.

    ``section`` may be dotted (``simulation.contact``)."""
    schema = load_schema()
    for part in section.split("."):
        schema = schema["properties"][part]
    schema = schema["properties"][key]
    low, high = schema.get("minimum"), schema.get("maximum")
    above = schema.get("exclusiveMinimum")
    parts = [f"> {above:g}" if above is not None else f">= {low:g}" if low is not None else "", ""]
    if high is not None:
        parts[1] = f"<= {high:g}"
    allowed = ", ".join(p for p in parts if p)

    def convert(text: str) -> float:
        value = _number(text)
        if (
            (above is not None and not value > above)
            or (low is not None and not value >= low)
            or (high is not None and not value <= high)
        ):
            raise argparse.ArgumentTypeError(f"must be {allowed}, got {text!r}")
        return value

    convert.__name__ = "number"
    return convert, allowed


def _count(text: str) -> int:
    from squeal_delay.stability.spectrum import MAX_ROOT_COUNT

    allowed = f"a whole number 1..{MAX_ROOT_COUNT}"
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be {allowed}, got {text!r}") from None
    if not 1 <= value <= MAX_ROOT_COUNT:
        raise argparse.ArgumentTypeError(
            f"must be {allowed} (more roots would need a collocation past its size limit), got {text!r}"
        )
    return value


def _add_mode_options(parser: argparse.ArgumentParser, with_format: bool = True) -> None:
    group = parser.add_argument_group("mode (paper Eq. (1); n = zeta 2 pi f_n, k_n = coupling)")
    for flag, key, metavar, text in (
        (
            "--natural-frequency-hz",
            "natural_frequency_hz",
            "F",
            "natural frequency f_n, Hz; the paper's example is 1500",
        ),
        ("--damping-ratio", "damping_ratio", "Z", "damping ratio zeta; the paper's example is 0.005"),
        ("--coupling-per-s2", "coupling_per_s2", "K", "integrated coefficient k_n, 1/s^2; the paper's example is 3e7"),
    ):
        convert, allowed = _schema_range("mode", key)
        group.add_argument(flag, required=True, type=convert, metavar=metavar, help=f"{text} ({allowed})")
    if not with_format:
        return
    parser.add_argument(
        "--format",
        choices=("table", "csv", "json"),
        default="table",
        help="output format (default: table, for people; csv and json carry full double precision)",
    )


class _Parser(argparse.ArgumentParser):
    """argparse without abbreviations (``--natural-frequency`` is not ``--natural-frequency-hz``), and a nearest
    subcommand suggested for a misspelt one."""

    def __init__(self, *args, **kwargs):
        kwargs["allow_abbrev"] = False
        super().__init__(*args, **kwargs)

    def error(self, message):
        import difflib

        match = re.search(r"invalid choice: '([^']*)' \(choose from (.*)\)", message)
        if match and getattr(self, "_subcommands", None):
            close = difflib.get_close_matches(match[1], list(self._subcommands), n=1, cutoff=0.6)
            if close:
                message += f"; did you mean {close[0]}?"
        super().error(message)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="squeal-delay",
        description="Friction squeal with a time delay (Chen et al., J. Sound Vib. 311 (2008) 516-536).",
        allow_abbrev=False,
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)
    parser._subcommands = sub.choices

    p = sub.add_parser(
        "stability",
        help="crossings of the imaginary axis over the delay, by Olgac's direct method (Table 1)",
        description="List the delays 0 < tau <= T at which a root pair crosses the imaginary axis, in "
        "ascending tau, with the root tendency and the number of unstable roots on each side (Sec. 2.2).",
    )
    _add_mode_options(p)
    p.add_argument(
        "--tau-max-s", required=True, type=_bounded("positive", "s"), metavar="T", help="largest delay, s (> 0)"
    )
    p.set_defaults(handler=_run_stability)

    p = sub.add_parser(
        "roots",
        help="rightmost characteristic roots at one delay (collocation + Newton)",
        description="The N rightmost roots of s^2 + 2 n s + omega_n^2 = k_n exp(-tau s) (Eq. (2)), from a "
        "Chebyshev collocation of the delay equation, each refined by Newton's method.",
    )
    _add_mode_options(p)
    p.add_argument(
        "--delay-s", required=True, type=_bounded("nonnegative", "s"), metavar="TAU", help="delay tau, s (>= 0)"
    )
    p.add_argument(
        "--count",
        type=_count,
        default=6,
        metavar="N",
        help="number of roots, conjugates counted separately (1..200, default 6)",
    )
    p.set_defaults(handler=_run_roots)

    p = sub.add_parser(
        "simulate",
        help="time response of Eq. (1), linear or with contact separation (Sec. 4.1, 4.2)",
        description="Integrate Eq. (1) from rest with fixed-step RK4 and write t_s,x_m,v_m_s,a_m_s2 (plus "
        "normal_force_N with contact separation) to a CSV or Parquet file, chosen by the file's ending.",
    )
    _add_mode_options(p, with_format=False)
    delay = p.add_mutually_exclusive_group(required=True)
    delay.add_argument("--delay-s", type=_bounded("positive", "s"), metavar="TAU", help="constant delay, s (>= dt)")
    delay.add_argument(
        "--delay-schedule",
        metavar="T0:TAU0,T1:TAU1,...",
        help="delay piecewise linear through (time, delay) knots in s, constant outside them",
    )
    history = schema_default("simulation.history")
    p.add_argument(
        "--scheme",
        choices=("rk4", "rk6"),
        default="rk4",
        help="rk4: classical fourth-order Runge-Kutta (the paper's ode4); rk6: Butcher's sixth-order method with "
        "quintic Hermite history, for tight accuracy at few steps; default rk4",
    )
    p.add_argument(
        "--history",
        choices=(*load_schema()["properties"]["simulation"]["properties"]["history"]["enum"], "quintic"),
        default=None,
        help=f"interpolation of the delayed state: hermite (4th order) or linear (Simulink) with rk4, quintic with "
        f"rk6; default {history} with rk4, quintic with rk6",
    )
    excitation = p.add_argument_group("excitation (a rectangular acceleration pulse, the paper's two steps; assumed)")
    contact = p.add_argument_group("contact separation (Sec. 4.2.1; mu and m are assumptions, not the paper's)")
    contact.add_argument("--contact-separation", action="store_true", help="friction vanishes when the contact opens")
    dt, amp, start, width, mu, mass = (
        schema_default(f"simulation.{key}")
        for key in (
            "dt_s",
            "excitation.amplitude_m_s2",
            "excitation.start_s",
            "excitation.width_s",
            "contact.friction_coefficient",
            "contact.modal_mass_kg",
        )
    )
    dt_range, dt_allowed = _schema_range("simulation", "dt_s")
    p.add_argument(
        "--dt-s",
        type=dt_range,
        default=dt,
        metavar="DT",
        help=f"time step, s ({dt_allowed}, <= every delay; default {dt:g})",
    )
    # (group, flag, kind of number, unit, metavar, default, required, help); a None default is "not given"
    for group, flag, kind, unit, metavar, default, required, text in (
        (p, "--duration-s", "positive", "s", "T", None, True, "simulated time, s (> 0)"),
        (excitation, "--impulse-amplitude-m-s2", "any", "m/s^2", "A", amp, False, f"m/s^2 (default {amp:g})"),
        (excitation, "--impulse-start-s", "nonnegative", "s", "S", start, False, f"s (>= 0, default {start:g})"),
        (excitation, "--impulse-width-s", "positive", "s", "W", width, False, f"s (> 0, default {width:g})"),
        (contact, "--normal-force-N", "normal_force_N", "N", "N0", None, False, "preload N0, N"),
        (contact, "--friction-coefficient", "friction_coefficient", "", "MU", None, False, f"mu (default {mu:g})"),
        (contact, "--modal-mass-kg", "modal_mass_kg", "kg", "M", None, False, f"m, kg (default {mass:g})"),
    ):
        if kind in ("any", "positive", "nonnegative"):
            convert = _number if kind == "any" else _bounded(kind, unit or "dimensionless")
        else:  # a key of the config's simulation.contact: the same range
            convert, allowed = _schema_range("simulation.contact", kind)
            text = text.replace("(", f"({allowed}, ") if "(" in text else f"{text} ({allowed})"
        group.add_argument(flag, type=convert, default=default, required=required, metavar=metavar, help=text)
    p.add_argument("--out", required=True, metavar="FILE", help="output file, .csv or .parquet")
    p.set_defaults(handler=_run_simulate)

    p = sub.add_parser(
        "tf-metrics",
        help="time-frequency metrics of a squeal signal file (Sec. 5)",
        description="Frequency while growing, while bounded, the relative drop, the bounding time, the frequency "
        "while fading and the peak asymmetry of a signal in a CSV (time and value columns), WAV or NPY file. "
        "A metric the signal does not show is null, with the reason.",
    )
    p.add_argument(
        "file",
        metavar="FILE",
        help="the recording: .csv, .tsv, .txt, .parquet, .wav, .flac, .tdms, .mf4, .mdf, .uff, .unv or .npy",
    )
    p.add_argument(
        "--sampling-rate-hz",
        type=_bounded("positive", "Hz"),
        metavar="FS",
        help="sampling rate, Hz (> 0); needed for .npy and for a table without a time column, else read from the "
        "file (and an error if it disagrees)",
    )
    p.add_argument(
        "--channel",
        "--column",
        dest="channel",
        metavar="NAME",
        help="the channel: a column name (CSV, TSV, Parquet), a channel name or group/channel (TDMS, MDF4), a number "
        "from 1 (WAV, FLAC; UFF, where the id1 name also works); default: the first that is not time "
        "(a_m_s2 where a table has it)",
    )
    p.add_argument(
        "--time-unit",
        choices=("s", "ms", "us", "ns"),
        help="unit of a table's time column (default: from its name, e.g. 'Time [ms]' or t_us; else s)",
    )
    window = schema_default("timefreq.metrics_window_s")
    window_range, window_allowed = _schema_range("timefreq", "metrics_window_s")
    p.add_argument(
        "--window-s",
        type=window_range,
        default=window,
        metavar="W",
        help=f"spectrogram window, s ({window_allowed}, default {window:g})",
    )
    p.add_argument(
        "--threshold",
        type=_bounded("positive", "the signal's unit"),
        metavar="A",
        help="detect squeal where the tonal amplitude reaches A (the signal's unit), for a rig whose noise level is "
        "known; default: 20 dB over the broadband noise, estimated from the record",
    )
    p.add_argument(
        "--format",
        choices=("table", "csv", "json"),
        default="table",
        help="output format (default: table; csv: one row per event; json: the loudest event's metrics and "
        "every event under 'events')",
    )
    p.set_defaults(handler=_run_tf_metrics)

    p = sub.add_parser(
        "propensity",
        help="which mode of a mode sheet squeals first as the delay grows, and at what pitch",
        description="For every mode of a tab-separated mode sheet (columns mode, natural_frequency_hz, "
        "damping_ratio, coupling_per_s2 and optionally label), the regime, the minimum destabilizing delay tau* "
        "(0: unstable at tau = 0; inf: no delay destabilizes it) and the onset frequency, by the closed form of "
        "the direct method. The table lists the modes by rank (1 squeals first as the delay grows); csv and json keep "
        "the sheet's order.",
    )
    p.add_argument("sheet", metavar="SHEET.tsv", help="the mode sheet")
    p.add_argument(
        "--format",
        choices=("table", "csv", "json"),
        default="table",
        help="output format (default: table; csv and json carry full double precision)",
    )
    p.set_defaults(handler=_run_propensity)

    p = sub.add_parser(
        "orbit",
        help="the squeal limit cycle at one delay, as a periodic orbit, with its Floquet stability (Sec. 4.2.1)",
        description="The periodic orbit of Eq. (1) with contact separation at one delay, computed directly by "
        "collocation on a mesh through the switching times (not by simulation): period, frequency, largest and "
        "smallest displacement, the fraction of the period the contact is open, and the Floquet multipliers. "
        "status is orbit, no_orbit_equilibrium_stable (no squeal) or unbounded (separation cannot bound it).",
    )
    _add_mode_options(p, with_format=False)
    p.add_argument("--delay-s", required=True, type=_bounded("positive", "s"), metavar="TAU", help="delay tau, s (> 0)")
    _add_contact_options(p)
    p.add_argument(
        "--waveform", metavar="FILE", help="also write one period of the orbit (t_s, x_m) to a .csv or .parquet file"
    )
    p.add_argument(
        "--format",
        choices=("table", "csv", "json"),
        default="table",
        help="output format (default: table; csv and json carry full double precision)",
    )
    p.set_defaults(handler=_run_orbit)

    p = sub.add_parser(
        "orbit-branch",
        help="the branches of squeal limit cycles over the delay or the coupling, with their bifurcations (CSV)",
        description="Pseudo-arclength continuation of the periodic orbits from their births at the crossings of the "
        "stability chart to where the bounded squeal ends (amplitude -> infinity, or a loss of stability), over "
        "the delay (--delay-from-s/--delay-to-s) or over k_n at one delay "
        "(--coupling-from-per-s2/--coupling-to-per-s2 with --delay-s). "
        "Prints CSV rows, then a comment line (#) per branch and per bifurcation, with the describing function's "
        "prediction of the edge.",
    )
    _add_mode_options(p, with_format=False)
    for flag, unit, text in (
        ("--delay-from-s", "s", "first delay of the range, s (> 0)"),
        ("--delay-to-s", "s", "last delay of the range, s (> --delay-from-s)"),
        ("--delay-s", "s", "the fixed delay of a coupling branch, s (> 0)"),
    ):
        p.add_argument(flag, type=_bounded("positive", unit), metavar="TAU", help=text)
    for flag, text in (
        ("--coupling-from-per-s2", "first k_n of a coupling branch, 1/s^2"),
        ("--coupling-to-per-s2", "last k_n of a coupling branch, 1/s^2 (> --coupling-from-per-s2)"),
    ):
        p.add_argument(flag, type=_schema_range("mode", "coupling_per_s2")[0], metavar="K", help=text)
    _add_contact_options(p)
    p.add_argument(
        "--points",
        type=_whole(2, 5000),
        metavar="N",
        help="give every branch at N evenly spaced values of the parameter (2..5000; default: the continuation's "
        "own points, closer where the orbit changes fast)",
    )
    p.set_defaults(handler=_run_orbit_branch)

    for name, what, text in (
        (
            "sweep",
            "PARAMETER",
            "tau* and the onset frequency over the configured sweeps (Sec. 3.2-3.4, Figs 7-10): writes "
            "sweeps/min_delay_vs_<PARAMETER>.csv and .json under --results-dir, as the pipeline's sweep rule",
        ),
        (
            "chart",
            "PLANE",
            "exact stability charts, the unstable-root count over (delay, parameter): writes "
            "charts/chart_<PLANE>.npy, .json and _curves.parquet under --results-dir, as the pipeline's "
            "stability_chart rule",
        ),
        (
            "map",
            None,
            "the squeal propensity map, nonlinear runs over (delay, parameter) in one process: writes "
            "maps/propensity_map.parquet and .json under --results-dir, as the pipeline's map rules",
        ),
    ):
        p = sub.add_parser(name, help=text.split(":")[0], description=text + ".")
        if what is not None:
            choices = list(load_schema()["properties"]["sweeps"]["properties"]) if name == "sweep" else list(CHARTS)
            p.add_argument(
                "names",
                nargs="*",
                metavar=what,
                help=f"which of the config's {name}s: {', '.join(choices)} (default: all of them)",
            )
        p.add_argument(
            "--configfile",
            action="append",
            metavar="FILE",
            help="a YAML config of the pipeline's, merged key by key over config/config.yaml of the current "
            "folder (if there is one) and the schema's defaults (the paper's set-up); repeat it to override "
            "in turn, as snakemake --configfile",
        )
        p.add_argument(
            "--results-dir",
            default="results",
            metavar="DIR",
            help="folder the files go under, laid out as the pipeline's results/ (default: results)",
        )
        p.add_argument(
            "--figures",
            action="store_true",
            help="also draw the pipeline's figures of these results (PNG and SVG under figures/: "
            + {"sweep": "fig07-fig10", "chart": "chart_<PLANE>", "map": "map_amplitude, map_frequency"}[name]
            + ")",
        )
        p.set_defaults(handler=_run_pipeline_step)
    return parser


def _whole(low: int, high: int):
    def convert(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a whole number {low}..{high}, got {text!r}") from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must be a whole number {low}..{high}, got {text!r}")
        return value

    convert.__name__ = "whole number"
    return convert


def _add_contact_options(parser: argparse.ArgumentParser) -> None:
    """Contact separation, as ``simulate`` takes it; required here: without it no orbit is bounded."""
    contact = parser.add_argument_group("contact separation (Sec. 4.2.1; mu and m are assumptions, not the paper's)")
    contact.add_argument(
        "--contact-separation", action="store_true", help="friction vanishes when the contact opens (required)"
    )
    mu, mass = (schema_default(f"simulation.contact.{k}") for k in ("friction_coefficient", "modal_mass_kg"))
    for flag, key, metavar, text in (
        ("--normal-force-N", "normal_force_N", "N0", "preload N0, N (required)"),
        ("--friction-coefficient", "friction_coefficient", "MU", f"mu (default {mu:g})"),
        ("--modal-mass-kg", "modal_mass_kg", "M", f"m, kg (default {mass:g})"),
    ):
        convert, allowed = _schema_range("simulation.contact", key)
        text = text.replace("(", f"({allowed}, ") if "(" in text else f"{text} ({allowed})"
        contact.add_argument(flag, type=convert, metavar=metavar, help=text)


def _mode(args) -> ModeParameters:
    return ModeParameters(args.natural_frequency_hz, args.damping_ratio, args.coupling_per_s2)


def _blame(err: ValueError, options: dict[str, str], default: str) -> UsageError:
    """``err`` as the command line's error: the option that names the parameter the library blames (``options``
    maps the library's parameter names to this command's options), else ``default``."""
    parameter = getattr(err, "parameter", None)
    return UsageError(options.get(parameter, default), str(err))


def _run_stability(args) -> str:
    try:
        analysis = analyse(_mode(args), args.tau_max_s)
    except ValueError as err:
        raise UsageError("--tau-max-s", str(err)) from None
    rows = stability_rows(analysis)
    if args.format == "csv":
        return csv_text(STABILITY_COLUMNS, rows)
    if args.format == "json":
        return json_text(stability_summary(analysis))
    mode = analysis.mode
    lines = [
        f"Mode: f_n = {mode.natural_frequency_hz:g} Hz (omega_n = {mode.natural_frequency_rad_s:.10g} rad/s), "
        f"zeta = {mode.damping_ratio:g} (n = {mode.damping_rate_1_s:.10g} 1/s), k_n = {mode.coupling_per_s2:g} 1/s^2",
        f"Regime: {REGIMES[analysis.regime]}",
    ]
    for f in analysis.frequencies:
        lines.append(
            f"Crossing frequency: omega = {f.omega_rad_s:.12g} rad/s ({f.freq_hz:.8g} Hz), "
            f"T = {f.rekasius_T_s:.9g} s, RT = {f.root_tendency:+d}"
        )
    lines.append(
        f"Unstable roots at tau = 0: {analysis.unstable_at_zero_delay}"
        + (
            f" (just after tau = 0: {analysis.unstable_after_zero_delay})"
            if analysis.unstable_after_zero_delay != analysis.unstable_at_zero_delay
            else ""
        )
    )
    lines.append("")
    if rows:
        formats = {
            "tau_s": lambda v: f"{v:.9g}",
            "omega_rad_s": lambda v: f"{v:.10g}",
            "freq_hz": lambda v: f"{v:.8g}",
            "rekasius_T": lambda v: f"{v:.6g}",
            "root_tendency": lambda v: f"{v:+d}",
            "unstable_before": str,
            "unstable_after": str,
        }
        lines.append(text_table(STABILITY_COLUMNS, rows, formats).rstrip("\n"))
    else:
        lines.append(f"No crossing for 0 < tau <= {args.tau_max_s:g} s.")
    lines += ["", analysis.describe_intervals()]
    lines += [f"Note: {n}" for n in analysis.notes]
    return "\n".join(lines) + "\n"


def _report_collocation(order: int) -> None:
    """Say on stderr when a collocation is large enough to take a noticeable time (about N >= 400)."""
    if order >= 400:
        print(
            f"solving a {2 * (order + 1)}-square collocation eigenproblem (N = {order}) ...",
            file=sys.stderr,
            flush=True,
        )


def _run_roots(args) -> str:
    from squeal_delay.stability.spectrum import rightmost_roots

    mode = _mode(args)
    try:
        roots = rightmost_roots(mode, args.delay_s, args.count, progress=_report_collocation)
    except ValueError as err:
        raise _blame(err, {"count": "--count", "delay_s": "--delay-s"}, "--delay-s") from None
    rows = root_rows(roots)
    if args.format == "csv":
        return csv_text(ROOT_COLUMNS, rows)
    if args.format == "json":
        return json_text(
            {
                "mode": {
                    "natural_frequency_hz": mode.natural_frequency_hz,
                    "damping_ratio": mode.damping_ratio,
                    "coupling_per_s2": mode.coupling_per_s2,
                },
                "delay_s": args.delay_s,
                "roots": rows,
            }
        )
    formats = {
        "real": lambda v: f"{v:.10g}",
        "imag": lambda v: f"{v:.12g}",
        "freq_hz": lambda v: f"{v:.10g}",
        "residual": lambda v: f"{v:.1e}",
    }
    head = (
        f"{len(rows)} rightmost roots at tau = {args.delay_s:g} s "
        "(real, 1/s; imag, rad/s; residual relative to the size of the terms of Eq. (2))\n"
    )
    unstable = sum(1 for r in roots if r.real > 0)
    return head + text_table(ROOT_COLUMNS, rows, formats) + f"Roots listed with Re s > 0: {unstable}\n"


_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$", re.IGNORECASE)

#: The options' spellings before every physical quantity carried its unit, kept working (and hidden from the
#: help) so that scripts written for them do not break: ``--delay 3e-4`` is ``--delay-s 3e-4``.
OPTION_ALIASES = {
    "--delay": "--delay-s",
    "--tau-max": "--tau-max-s",
    "--duration": "--duration-s",
    "--dt": "--dt-s",
    "--coupling": "--coupling-per-s2",
    "--normal-force": "--normal-force-N",
    "--modal-mass": "--modal-mass-kg",
    "--impulse-amplitude": "--impulse-amplitude-m-s2",
    "--impulse-start": "--impulse-start-s",
    "--impulse-width": "--impulse-width-s",
    "--delay-from": "--delay-from-s",
    "--delay-to": "--delay-to-s",
    "--coupling-from": "--coupling-from-per-s2",
    "--coupling-to": "--coupling-to-per-s2",
}


def _options(parser: argparse.ArgumentParser) -> dict[str, bool]:
    """Every long option of ``parser`` and its subcommands, and whether it takes a value (read from the parser,
    so that no list is kept by hand)."""
    out: dict[str, bool] = {}
    for action in parser._actions:  # argparse keeps no public list of a parser's arguments
        for flag in action.option_strings:
            out[flag] = action.nargs != 0
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                out.update(_options(sub))
    return out


def _normalized_argv(argv: list[str], takes_value: dict[str, bool]) -> list[str]:
    """The old spellings replaced by the unit-named options (:data:`OPTION_ALIASES`), and a negative number after
    an option that takes a value joined to it (``--coupling-per-s2 -3e7``): argparse takes ``-3e7`` for an option,
    since its own test for negative numbers does not know exponents."""
    out: list[str] = []
    for k, token in enumerate(argv):
        if token == "--":
            return out + argv[k:]
        name, eq, value = token.partition("=")
        if name in OPTION_ALIASES:
            token = OPTION_ALIASES[name] + eq + value
        prev = out[-1] if out else ""
        if _NEGATIVE_NUMBER.match(token) and "=" not in prev and takes_value.get(prev, False):
            out[-1] = f"{prev}={token}"
        else:
            out.append(token)
    return out


def _unknown_option_message(token: str, known) -> str:
    """An unknown option, with the nearest known spelling if one is near (a typo such as ``--tau_max``)."""
    import difflib

    name = token.partition("=")[0]
    candidates = {n: n for n in known}
    candidates.update({old: new for old, new in OPTION_ALIASES.items() if new in known})
    close = difflib.get_close_matches(name.replace("_", "-"), list(candidates), n=1, cutoff=0.75)
    if not close:
        close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    hint = f"; did you mean {candidates[close[0]]}?" if close else " (see --help)"
    return f"unrecognized argument {token!r}{hint}"


def _unit_slip_warnings(args) -> list[str]:
    """Values that are allowed but are probably a unit slip: a damping ratio above 1 (a percentage?), a delay
    above 0.01 s (milliseconds?), a delay under ten time steps (too coarse a step)."""
    out = []
    zeta = getattr(args, "damping_ratio", None)
    if zeta is not None and zeta > 1:
        out.append(
            f"--damping-ratio {zeta:g} is above 1 (an overdamped mode); a ratio, not a percentage: "
            f"{zeta:g} % is {zeta / 100:g}"
        )
    for flag in ("delay_s", "delay_from_s", "delay_to_s"):
        tau = getattr(args, flag, None)
        if tau is not None and tau > 0.01:
            option = "--" + flag.replace("_", "-")
            out.append(
                f"{option} {tau:g} is {tau * 1e3:g} ms, above 0.01 s; in seconds ({tau:g} ms would be {tau / 1e3:g})"
            )
    tau, dt = getattr(args, "delay_s", None), getattr(args, "dt_s", None)
    if tau is not None and dt is not None and 0 < tau < 10 * dt:
        out.append(
            f"--delay-s {tau:g} is under ten steps of --dt-s {dt:g}: the delay is resolved by {tau / dt:.3g} steps"
        )
    return out


def _contact(args):
    from squeal_delay.simulation.simulate import ContactSeparation

    if not args.contact_separation:
        raise UsageError(
            "--contact-separation",
            "is required: without contact separation Eq. (1) is linear, and no orbit bounds the squeal "
            "(give --contact-separation --normal-force-N N0)",
        )
    if args.normal_force_N is None:
        raise UsageError("--normal-force-N", "is required with --contact-separation")
    mu, mass = args.friction_coefficient, args.modal_mass_kg
    return ContactSeparation(
        args.normal_force_N,
        schema_default("simulation.contact.friction_coefficient") if mu is None else mu,
        schema_default("simulation.contact.modal_mass_kg") if mass is None else mass,
    )


def _run_orbit(args) -> str:
    from squeal_delay.io import TABLE_FORMATS, write_columns
    from squeal_delay.orbits.core import periodic_orbit

    contact = _contact(args)
    if args.waveform is not None:
        _check_output_file("--waveform", args.waveform, TABLE_FORMATS)
    try:
        bar = _Progress("orbit", "step", lines=True)
        try:
            orbit = periodic_orbit(_mode(args), args.delay_s, contact, progress=bar)
        finally:
            bar.close()
    except ValueError as err:
        raise _blame(err, {"coupling_per_s2": "--coupling-per-s2"}, "--delay-s") from None
    if args.waveform is not None:
        if orbit.point is None:
            raise UsageError("--waveform", f"no orbit to write: the status at this delay is {orbit.status}")
        write_columns(args.waveform, {"t_s": orbit.t_s, "x_m": orbit.x_m})
    data = orbit.as_dict()
    if args.format == "json":
        return json_text(data)
    if args.format == "csv":
        columns = [k for k in data if k != "multipliers"]
        return csv_text(columns, [data])
    mode = _mode(args)
    head = (
        f"Orbit at tau = {args.delay_s:g} s (f_n = {mode.natural_frequency_hz:g} Hz, zeta = {mode.damping_ratio:g}, "
        f"k_n = {mode.coupling_per_s2:g} 1/s^2; N0 = {contact.normal_force_N:g} N, mu = "
        f"{contact.friction_coefficient:g}, m = {contact.modal_mass_kg:g} kg)"
    )
    lines = [head, f"  unstable roots of the equilibrium: {orbit.unstable_roots}"]
    p = orbit.point
    if p is None:
        why = {
            "no_orbit_equilibrium_stable": "no orbit: the equilibrium is stable at this delay, the vibration decays",
            "unbounded": "unbounded: the equilibrium is unstable and no branch of orbits reaches this delay, so "
            "contact separation cannot bound the growth",
        }[orbit.status]
        lines.append(f"  status: {why}")
        if orbit.df_x_max_m is not None:
            lines.append(f"  (the describing function wrongly predicts an orbit with x_max = {orbit.df_x_max_m:.5g} m)")
        return "\n".join(lines) + "\n"
    settles = "stable: the squeal settles on it" if p.stable else "unstable: the squeal does not settle on it"
    lines += [
        f"  status: orbit, {settles}",
        f"  frequency: {p.freq_hz:.10g} Hz (period {p.period_s:.10g} s)",
        f"  x_max = {p.x_max_m:.8g} m, x_min = {p.x_min_m:.8g} m",
        f"  contact open {100 * p.open_fraction:.2f} % of the period",
        f"  Floquet: largest |multiplier| but the trivial one = {p.floquet_max_abs:.8f} "
        f"({'< 1, stable' if p.stable else '>= 1, unstable'}); trivial multiplier off 1 by "
        f"{p.trivial_multiplier_error:.1e}",
    ]
    if orbit.df_x_max_m is not None:
        lines.append(
            f"  describing function: x_max = {orbit.df_x_max_m:.5g} m "
            f"({100 * (orbit.df_x_max_m / p.x_max_m - 1):+.1f} % off the orbit's)"
        )
    else:
        lines.append("  describing function: predicts no orbit here (wrongly)")
    return "\n".join(lines) + "\n"


def _check_output_file(option: str, path: str, endings) -> None:
    out = Path(path)
    if out.suffix.lower() not in endings:
        raise UsageError(option, f"the file ending must be one of {', '.join(endings)}, got {path!r}")
    if out.is_dir():
        raise UsageError(option, f"{path!r} is a folder; give a file name")
    if not out.resolve().parent.is_dir():
        raise UsageError(option, f"the folder of {path!r} does not exist")
    if not os.access(out.resolve().parent, os.W_OK):
        raise UsageError(option, f"cannot write into the folder of {path!r}")


def _run_orbit_branch(args) -> str:
    from squeal_delay.orbits.core import (
        BRANCH_COLUMNS,
        branch_rows,
        coupling_branches,
        describing_function_edge,
        orbit_branches,
        stable_band,
    )

    contact = _contact(args)
    mode = _mode(args)
    delay_range = args.delay_from_s is not None or args.delay_to_s is not None
    coupling_range = args.coupling_from_per_s2 is not None or args.coupling_to_per_s2 is not None
    if delay_range and coupling_range:
        raise UsageError(
            "--coupling-from-per-s2",
            "give either --delay-from-s/--delay-to-s or --coupling-from-per-s2/--coupling-to-per-s2",
        )
    if not delay_range and not coupling_range:
        raise UsageError(
            "--delay-from-s",
            "is required (with --delay-to-s), or --coupling-from-per-s2/--coupling-to-per-s2 with --delay-s",
        )
    if delay_range:
        for flag, value in (("--delay-from-s", args.delay_from_s), ("--delay-to-s", args.delay_to_s)):
            if value is None:
                raise UsageError(
                    flag, "is required with " + ("--delay-to-s" if flag == "--delay-from-s" else "--delay-from-s")
                )
        if args.delay_s is not None:
            raise UsageError(
                "--delay-s", "only applies to a coupling branch (--coupling-from-per-s2/--coupling-to-per-s2)"
            )
        if not args.delay_to_s > args.delay_from_s:
            raise UsageError(
                "--delay-to-s", f"must be > --delay-from-s ({args.delay_from_s:g} s), got {args.delay_to_s:g}"
            )
        unit, name = "s", "delay_s"
    else:
        for flag, value in (
            ("--coupling-from-per-s2", args.coupling_from_per_s2),
            ("--coupling-to-per-s2", args.coupling_to_per_s2),
        ):
            if value is None:
                raise UsageError(flag, "is required with the other of --coupling-from-per-s2/--coupling-to-per-s2")
        if args.delay_s is None:
            raise UsageError("--delay-s", "is required with --coupling-from-per-s2/--coupling-to-per-s2")
        if not args.coupling_to_per_s2 > args.coupling_from_per_s2:
            raise UsageError(
                "--coupling-to-per-s2",
                f"must be > --coupling-from-per-s2 ({args.coupling_from_per_s2:g}), got {args.coupling_to_per_s2:g}",
            )
        unit, name = "1/s^2", "coupling_per_s2"
    lo, hi = (
        (args.delay_from_s, args.delay_to_s) if delay_range else (args.coupling_from_per_s2, args.coupling_to_per_s2)
    )
    bar = _Progress("orbit-branch", "branch", lines=True)
    try:
        if delay_range:
            branches = orbit_branches(mode, contact, args.delay_from_s, args.delay_to_s, progress=bar)
        else:
            branches = coupling_branches(
                mode, contact, args.delay_s, args.coupling_from_per_s2, args.coupling_to_per_s2, progress=bar
            )
    except ValueError as err:
        options = {"start": "--coupling-from-per-s2", "stop": "--coupling-to-per-s2", "stop_s": "--delay-to-s"}
        options["coupling_per_s2"] = "--coupling-per-s2"
        raise _blame(err, options, "--delay-to-s" if delay_range else "--delay-s") from None
    rows = [
        r
        for r in branch_rows(branches, mode, contact, args.points, (lo, hi))
        if lo <= r[name] <= hi and math.isfinite(r["x_max_m"])
    ]
    text = csv_text((*BRANCH_COLUMNS, "coupling_per_s2", "branch"), rows)
    notes = []
    if not branches:
        notes.append("# no branch of orbits in this range: the equilibrium is stable or no crossing feeds it")
    for i, b in enumerate(branches, start=1):
        value_of = (lambda p: p.delay_s) if delay_range else (lambda p: p.coupling_per_s2)
        notes.append(
            f"# branch {i}: born at {name}={b.birth:.12g} (a crossing at {b.birth_freq_hz:.10g} Hz), "
            f"{'stable' if b.points and b.points[0].stable else 'unstable'} at birth; continuation ends: {b.end}"
        )
        for bif in b.bifurcations:
            extra = (
                "" if bif.multiplier is None else f", multiplier={bif.multiplier.real:.10g}{bif.multiplier.imag:+.10g}j"
            )
            what = "amplitude -> infinity" if bif.kind == "edge" else f"x_max_m={bif.point.x_max_m:.10g}"
            notes.append(
                f"# branch {i}: {bif.kind} at {name}={value_of(bif.point):.12g}, freq_hz={bif.point.freq_hz:.10g}, "
                f"{what}{extra}"
            )
        band = stable_band(b) if b.points else None
        if band is None:
            notes.append(f"# branch {i}: no stable orbit: no bounded squeal on this branch")
            continue
        start_kind, start, kind, point = band
        first, end = (b.birth if start_kind == "birth" else value_of(start)), value_of(point)
        line = f"# branch {i}: bounded band {name} from {first:.12g} ({start_kind}) to {end:.12g} ({kind})"
        df = describing_function_edge(b, mode)
        if df is not None and start_kind == "birth":
            line += (
                f"; the describing function puts its edge at {df:.12g} {unit}, off by {df - end:+.6g} {unit} "
                f"({100 * (df - end) / abs(end - first):+.1f} % of the band's width)"
            )
        notes.append(line)
    return text + "\n".join(notes) + "\n"


def _pipeline_specs(args):
    """The specs the pipeline would use, merged as Snakemake merges them: the schema's complete defaults (the
    paper's set-up), then config/config.yaml of the current folder if there is one (the Snakefile's configfile),
    then each --configfile, key by key. Returns the specs and the files read."""
    import copy

    import yaml

    from squeal_delay.pipeline.specs import _merge, build_specs, default_specs

    files = (["config/config.yaml"] if Path("config/config.yaml").is_file() else []) + list(args.configfile or [])
    merged = copy.deepcopy(default_specs().config)
    for f in files:
        if not Path(f).is_file():
            raise UsageError("--configfile", f"{f!r} is not a file")
        try:
            update = yaml.safe_load(Path(f).read_text(encoding="utf-8")) or {}
        except yaml.YAMLError as err:
            raise UsageError("--configfile", f"{f!r} is not valid YAML: {err}") from None
        if not isinstance(update, dict):
            raise UsageError("--configfile", f"{f!r} must hold a mapping of config keys, got {type(update).__name__}")
        _merge(merged, update)
    return build_specs(merged), files


def _results_dir(option: str, path: str) -> Path:
    if not path.strip():
        raise UsageError(option, "must name a folder, got an empty string")
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise UsageError(option, f"{path!r} is a file, not a folder")
    probe = out
    while not probe.exists():
        probe = probe.parent
    if not os.access(probe.resolve(), os.W_OK) or probe.resolve().parts[1:2] in (("proc",), ("sys",), ("dev",)):
        raise UsageError(option, f"cannot write under {path!r}")
    return out


def _run_pipeline_step(args) -> str:
    """sweep, chart, map: the pipeline's files for the configured sweeps, charts or map, without Snakemake."""
    specs, files = _pipeline_specs(args)
    root = _results_dir("--results-dir", args.results_dir)
    configured = {"sweep": specs.sweeps, "chart": specs.charts}.get(args.command)
    names = list(getattr(args, "names", None) or (configured or {}))
    if configured is not None:
        unknown = [n for n in names if n not in configured]
        if unknown:
            allowed = ", ".join(configured) or "none"
            raise UsageError(
                "PARAMETER" if args.command == "sweep" else "PLANE",
                f"{unknown[0]!r} is not one of the config's {args.command}s ({allowed})",
            )
    written: list[Path] = []
    layout = ResultsLayout(str(root))
    source = " + ".join(files) or "the schema's defaults"
    if configured is not None and not names:
        return f"nothing to do: the config has no {args.command}s (config: {source})\n"
    if args.command == "sweep":
        from squeal_delay.stability.sensitivity import write_sweep

        for n in _steps(names, "sweeps"):
            paths = [Path(p) for p in layout.sweep(n).values()]
            _make_folders(paths)
            write_sweep(specs.sweeps[n], specs.mode, *paths)
            written += paths
    elif args.command == "chart":
        from squeal_delay.stability.sensitivity import chart_from_spec, write_chart

        for n in _steps(names, "charts"):
            paths = [Path(p) for p in layout.chart(n).values()]
            _make_folders(paths)
            write_chart(chart_from_spec(specs.mode, specs.charts[n]), *paths)
            written += paths
    else:
        from squeal_delay.io import write_columns, write_json
        from squeal_delay.simulation.maps import map_summary, propensity_map

        jobs = specs.maps
        bar = _Progress("map", "s simulated")
        try:
            columns = propensity_map(jobs.map, specs.mode, jobs.contact, jobs.excitation, progress=bar)
        finally:
            bar.close()
        paths = [Path(p) for p in layout.propensity_map().values()]
        _make_folders(paths)
        write_columns(paths[0], columns)
        write_json(paths[1], map_summary(columns))
        written += paths
    if args.figures:
        written += _draw_figures(args.command, names, specs, root)
    return "".join(f"wrote {p}\n" for p in written) + f"(config: {source})\n"


#: The figures the pipeline draws from each sweep: (rule name, kind of plot_sweep).
SWEEP_FIGURES = {
    "natural_frequency": (("fig07", "min_delay"), ("fig08", "onset_frequency")),
    "damping_ratio": (("fig09", "min_delay"),),
    "coupling": (("fig10", "min_delay"),),
}


def _draw_figures(command: str, names, specs, root: Path) -> list[Path]:
    """The figures of the pipeline's figure rules for what ``command`` wrote under ``root`` (same functions, same
    inputs: the same bytes), as PNG and SVG under ``root``/figures."""
    from squeal_delay import plotting

    layout = ResultsLayout(str(root))
    out: list[Path] = []

    def save(fig, name):
        paths = [Path(p) for p in layout.figure(name).values()]
        _make_folders(paths)
        plotting.save_figure(fig, *paths)
        out.extend(paths)

    if command == "sweep":
        for n in names:
            data = list(layout.sweep(n).values())
            for name, kind in SWEEP_FIGURES.get(n, ()):
                save(plotting.plot_sweep(*data, kind), name)
    elif command == "chart":
        for n in names:
            save(plotting.plot_chart(*layout.chart(n).values()), f"chart_{n}")
    else:
        from squeal_delay.simulation.maps import map_crossing_curves

        spec, mode = specs.maps.map, specs.mode
        curves = map_crossing_curves(spec, mode)
        table = layout.propensity_map()["table"]
        for quantity, name in (("amplitude_m", "map_amplitude"), ("freq_hz", "map_frequency")):
            save(plotting.plot_map(table, quantity, spec.parameter, spec.spacing, mode.coupling_per_s2, curves), name)
    return out


def _make_folders(paths) -> None:
    for p in paths:
        Path(p).parent.mkdir(parents=True, exist_ok=True)


def _steps(names, what: str):
    """``names`` one by one, with a progress bar when there are several and they take over a second."""
    bar = _Progress(what, what)
    try:
        for k, n in enumerate(names):
            yield n
            bar(Step(f"{n} done", k + 1, len(names)))
    finally:
        bar.close()


def _interactive() -> bool:
    """Progress bars only for a person at a terminal: silent when stdout (or stderr) is not one."""
    return sys.stdout.isatty() and sys.stderr.isatty()


class _Progress:
    """Progress of long library work: a tqdm bar on stderr, shown after a second, when :func:`_interactive`;
    else the library's messages as lines on stderr (as a log shows them). Takes the library's
    :class:`squeal_delay.progress.Step` messages (plain strings count one each)."""

    def __init__(self, desc: str, unit: str, lines: bool = False):
        self.bar = None
        self.lines = lines
        if _interactive():
            from tqdm import tqdm

            self.bar = tqdm(desc=desc, unit=unit, file=sys.stderr, delay=1.0, leave=False, dynamic_ncols=True)

    def __call__(self, message) -> None:
        if self.bar is None:
            if self.lines:
                print(message, file=sys.stderr, flush=True)
            return
        done, total = getattr(message, "done", None), getattr(message, "total", None)
        if total is not None and self.bar.total != round(total):
            self.bar.total = round(total)
        self.bar.update((round(done) - self.bar.n) if done is not None else 1)
        if done is None:  # a plain message: show it beside the count
            self.bar.set_postfix_str(str(message)[:50], refresh=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _run_simulate(args) -> str:
    from tqdm import tqdm

    from squeal_delay.io import TABLE_FORMATS, write_columns
    from squeal_delay.model.mode import ModeArrays
    from squeal_delay.simulation.simulate import (
        MAX_STORED_VALUES,
        ContactSeparation,
        Excitation,
        check_resolved,
        parse_delay_schedule,
        simulate,
    )

    if Path(args.out).suffix.lower() not in TABLE_FORMATS:
        raise UsageError("--out", f"the file ending must be one of {', '.join(TABLE_FORMATS)}, got {args.out!r}")
    out = Path(args.out)
    if out.is_dir():
        raise UsageError("--out", f"{args.out!r} is a folder; give a file name ending in .csv or .parquet")
    if not out.resolve().parent.is_dir():
        raise UsageError("--out", f"the folder of {args.out!r} does not exist")
    if not os.access(out.resolve().parent, os.W_OK) or out.resolve().parts[1:2] in (("proc",), ("sys",), ("dev",)):
        raise UsageError("--out", f"cannot write into the folder of {args.out!r}")
    contact_options = {
        "--normal-force-N": args.normal_force_N,
        "--friction-coefficient": args.friction_coefficient,
        "--modal-mass-kg": args.modal_mass_kg,
    }
    if args.contact_separation:
        if args.normal_force_N is None:
            raise UsageError("--normal-force-N", "is required with --contact-separation")
        mu = args.friction_coefficient
        mass = args.modal_mass_kg
        contact = ContactSeparation(
            args.normal_force_N,
            schema_default("simulation.contact.friction_coefficient") if mu is None else mu,
            schema_default("simulation.contact.modal_mass_kg") if mass is None else mass,
        )
    else:
        given = [k for k, v in contact_options.items() if v is not None]
        if given:
            raise UsageError(given[0], "only applies with --contact-separation")
        contact = None
    if args.delay_schedule is not None:
        try:
            delay = parse_delay_schedule(args.delay_schedule)
        except ValueError as err:
            raise UsageError("--delay-schedule", str(err)) from None
    else:
        delay = args.delay_s
    shortest = delay if isinstance(delay, float) else min(delay.delays_s)
    if shortest < args.dt_s * (1 - 1e-12):
        option = "--delay-s" if isinstance(delay, float) else "--delay-schedule"
        raise UsageError(option, f"every delay must be >= --dt-s ({args.dt_s:g} s), got {shortest:g} s")
    if args.duration_s < args.dt_s:
        raise UsageError("--duration-s", f"must be at least one step --dt-s ({args.dt_s:g} s)")
    if args.duration_s / args.dt_s > MAX_STORED_VALUES / 4:
        raise UsageError(
            "--duration-s",
            f"{args.duration_s / args.dt_s:.3g} steps would need {args.duration_s / args.dt_s * 64 / 1e9:.3g} GB; "
            f"at most {MAX_STORED_VALUES // 4:g} steps: use a larger --dt-s or at most "
            f"{MAX_STORED_VALUES / 4 * args.dt_s:.3g} s",
        )
    steps = int(round(args.duration_s / args.dt_s))
    try:
        check_resolved(ModeArrays.of(_mode(args)), args.dt_s, args.scheme)
    except ValueError as err:
        raise UsageError("--dt-s", str(err)) from None
    from squeal_delay.simulation.simulate import SCHEMES

    if args.history is None:
        args.history = schema_default("simulation.history") if args.scheme == "rk4" else SCHEMES[args.scheme][0]
    if args.history not in SCHEMES[args.scheme]:
        raise UsageError(
            "--history",
            f"{args.history} is not a history of --scheme {args.scheme}: it takes {' or '.join(SCHEMES[args.scheme])}",
        )
    if args.impulse_width_s < args.dt_s / 2:
        raise UsageError(
            "--impulse-width-s",
            f"{args.impulse_width_s:g} s is under half a step (--dt-s {args.dt_s:g} s): the pulse would fall between "
            "steps and the response stay zero",
        )
    if args.impulse_start_s >= args.duration_s:
        raise UsageError(
            "--impulse-start-s",
            f"{args.impulse_start_s:g} s is not within the run (--duration-s {args.duration_s:g} s)",
        )
    if not args.impulse_start_s + args.impulse_width_s < args.duration_s:
        raise UsageError(
            "--impulse-width-s",
            f"the pulse from {args.impulse_start_s:g} s lasting {args.impulse_width_s:g} s does not end within the run "
            f"(--duration-s {args.duration_s:g} s): at most {args.duration_s - args.impulse_start_s:.6g} s",
        )
    excitation = Excitation(args.impulse_amplitude_m_s2, args.impulse_start_s, args.impulse_width_s)
    watch = _Progress("simulate", "step") if _interactive() else None
    try:
        result = simulate(
            _mode(args), delay, args.duration_s, args.dt_s, args.history, excitation, contact, args.scheme, watch
        )
    finally:
        if watch is not None:
            watch.close()
    big = steps > 400_000 and _interactive()
    bar = (lambda it: tqdm(it, desc=f"writing {args.out}", unit="chunk", file=sys.stderr, delay=1.0)) if big else None
    import numpy as np

    overflow = result.overflow_index
    finite = result.before_overflow()
    peak = float(np.max(np.abs(finite.x_m))) if len(finite.x_m) else 0.0
    margin = _accuracy_margin(_mode(args), args.dt_s, args.scheme)
    accurate = margin >= 1.0
    metadata = {
        "made_by": f"squeal-delay {__version__} simulate",
        "parameters": _run_parameters(args),
        "rows": len(finite.t_s),
        "max_abs_x_m": peak,
        "grew_past_1_m": peak > 1.0 or overflow is not None,
        "overflow_at_s": None if overflow is None else float(result.t_s[overflow]),
        "accurate": accurate,
        "accurate_dt_s_max": args.dt_s * margin,  # RK4: amplitude drift under 1e-3 a period; RK6: resolved
    }
    write_columns(args.out, finite.columns(), progress=bar, metadata=metadata)
    if not accurate:
        _warn(
            args,
            f"--dt-s {args.dt_s:g} leaves the range where RK4 is accurate for this mode: an amplitude error of about "
            f"{_rk4_drift(args.dt_s, _mode(args)):.1e} per period (under 1e-3 needs --dt-s <= "
            f"{args.dt_s * margin:.3g}, or --scheme rk6)",
        )
    if peak > 1.0 or overflow is not None:
        _warn(
            args,
            f"the response grows to |x| = {peak:.3g} m, past 1 m: far outside a brake's vibration (linear growth "
            "without bound; --contact-separation bounds it where the model allows)",
        )
    note = ""
    if overflow is not None:  # never write NaN or inf: the rows before the overflow, and say so
        note = (
            f" (the response grew past the floating-point range at t = {result.t_s[overflow]:.6g} s, unbounded: "
            f"the run stops there)"
        )
    return f"wrote {len(finite.t_s)} rows to {args.out}{note}\n"


#: RK4 on x' = i y x (y = dt |s|) keeps |R(iy)| = 1 - y^6/144 + ... of the amplitude a step, so it drifts by
#: about 2 pi y^5 / 144 a period: 7.8e-4 at y = 0.45, the bound taken as accurate (the resolved range is 1.5).
_RK4_ACCURATE = 0.45


def _rk4_drift(dt_s: float, mode: ModeParameters) -> float:
    from squeal_delay.model.mode import ModeArrays
    from squeal_delay.simulation.simulate import MAX_RATE_STEP, largest_step_s

    y = dt_s * MAX_RATE_STEP / float(largest_step_s(ModeArrays.of(mode).atleast_1d())[0])
    return 2 * math.pi * y**5 / 144


def _accuracy_margin(mode: ModeParameters, dt_s: float, scheme: str) -> float:
    """How many times over the step could grow and stay accurate (>= 1: accurate): RK4 within dt |s|_max <= 0.45,
    RK6 wherever it resolves the mode (its amplitude error is 2.4e-6 a step at its limit)."""
    from squeal_delay.model.mode import ModeArrays
    from squeal_delay.simulation.simulate import MAX_RATE_STEP, largest_step_s

    largest = float(largest_step_s(ModeArrays.of(mode).atleast_1d(), scheme)[0])
    if scheme == "rk6":
        return largest / dt_s
    return largest * _RK4_ACCURATE / MAX_RATE_STEP / dt_s


def _run_parameters(args) -> dict:
    """The command's parameters, under the unit-named option names (how the file was made)."""
    skip = {"handler", "command", "out", "format"}
    return {k: v for k, v in sorted(vars(args).items()) if k not in skip}


def _warn(args, text: str) -> None:
    print(f"squeal-delay {args.command}: warning: {text}", file=sys.stderr)


def _run_tf_metrics(args) -> str:
    from squeal_delay.signals.events import EVENT_COLUMNS, loudest_metrics, squeal_events
    from squeal_delay.signals.measured import read_signal
    from squeal_delay.signals.timefreq import METRIC_KEYS

    try:
        sig = read_signal(
            args.file, args.sampling_rate_hz, args.channel, min_duration_s=2 * args.window_s, time_unit=args.time_unit
        )
    except SignalError as err:
        raise UsageError(err.option or "FILE", str(err)) from None
    if sig.duration_s > 20:  # about 0.04 s of work a second of signal: say so where it takes a while
        print(f"searching {sig.duration_s:.0f} s of signal for squeal events ...", file=sys.stderr, flush=True)
    try:
        events = squeal_events(sig.values, sig.sampling_rate_hz, window_s=args.window_s, threshold=args.threshold)
    except ValueError as err:  # a window the signal's rate cannot fill, or a spectrogram past its size limit
        option = "--window-s" if args.sampling_rate_hz is None else "--sampling-rate-hz or --window-s"
        raise UsageError(option, f"for {sig.path}: {err}") from None
    loudest = loudest_metrics(events, args.threshold).as_dict()
    if args.format == "json":  # the loudest event's metrics at the top level, as before; every event under events
        return json_text(dict(loudest, events=[e.as_dict() for e in events]))
    rows = [e.row(i) for i, e in enumerate(events, start=1)]
    if args.format == "csv":
        return csv_text(EVENT_COLUMNS, rows)
    where = f"{sig.path}" + (f" ({sig.channel})" if sig.channel else "")
    lines = [f"{where}: {len(sig.values)} samples at {sig.sampling_rate_hz:g} Hz, {len(events)} squeal event(s)"]
    if not events:
        lines.append(f"  {loudest['reasons'][METRIC_KEYS[0]]}")
        return "\n".join(lines) + "\n"
    heads = ["event", "start_s", "end_s", "peak", "center_hz", *METRIC_KEYS]
    table, notes = [], []
    for i, e in enumerate(events, start=1):
        m = e.metrics.as_dict()
        cells = [str(i), f"{e.start_s:.4f}", f"{e.end_s:.4f}", f"{e.peak_level:.4g}", f"{e.center_freq_hz:.1f}"]
        cells += ["-" if m[k] is None else f"{m[k]:.6g}" for k in METRIC_KEYS]
        table.append(cells)
        flags = [
            w for w, on in (("under way at the start", e.from_record_start), ("to the end", e.to_record_end)) if on
        ]
        if flags:
            notes.append(f"event {i}: {', '.join(flags)} of the record")
        for why in dict.fromkeys(m["reasons"].values()):  # each reason once, with the metrics it explains
            keys = [k for k in METRIC_KEYS if m["reasons"].get(k) == why]
            notes.append(f"event {i}: no {', '.join(keys)}: {why}")
    widths = [max(len(h), *(len(r[j]) for r in table)) for j, h in enumerate(heads)]
    lines.append("  ".join(h.rjust(w) for h, w in zip(heads, widths)))
    lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in table]
    if notes:
        lines += [""] + notes
    return "\n".join(lines) + "\n"


def _run_propensity(args) -> str:
    from squeal_delay.stability.modesheet import (
        PROPENSITY_COLUMNS,
        propensity_ranking,
        propensity_table,
        read_mode_sheet,
    )
    from squeal_delay.stability.tables import rows_from_columns

    try:
        sheet = read_mode_sheet(args.sheet)
    except ModeSheetError as err:
        raise UsageError("SHEET.tsv", str(err)) from None
    table = propensity_table(sheet)
    rows = rows_from_columns(table)
    if args.format == "csv":
        return csv_text(PROPENSITY_COLUMNS, rows)
    if args.format == "json":
        return json_text({"sheet": str(args.sheet), "modes": rows})
    rank = {int(i): k + 1 for k, i in enumerate(propensity_ranking(table))}
    for i, row in enumerate(rows):
        row["rank"] = rank[i]
    columns = ("rank", *(c for c in PROPENSITY_COLUMNS if c not in ("label", "unstable_at_zero_delay")))
    formats = {
        "rank": str,
        "mode": str,
        "regime": str,
        "natural_frequency_hz": lambda v: f"{v:g}",
        "damping_ratio": lambda v: f"{v:g}",
        "coupling_per_s2": lambda v: f"{v:g}",
        "min_delay_s": lambda v: "inf" if v == math.inf else f"{v:.8g}",
        "onset_freq_hz": lambda v: f"{v:.8g}",
    }
    ranked = sorted(rows, key=lambda r: r["rank"])
    shown = ranked[:200]
    head = f"{args.sheet}: {len(rows)} modes; rank 1 squeals first as the delay grows (min_delay_s = tau*)\n"
    tail = "" if len(shown) == len(rows) else f"(the 200 first by tau* of {len(rows)}; --format csv gives all)\n"
    return head + text_table(columns, shown, formats) + tail


def _stop_on_sigterm() -> None:
    """Turn SIGTERM into an exception, so that a killed command removes its temporary files (as Ctrl-C does)."""
    import signal

    def handler(signum, frame):
        raise KeyboardInterrupt(f"signal {signum}")

    if hasattr(signal, "SIGTERM"):
        signal.signal(signal.SIGTERM, handler)


def main(argv=None) -> int:
    _stop_on_sigterm()
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    argv = _normalized_argv(argv, _options(parser))
    command = next((a for a in argv if a in parser._subcommands), None)
    if command is not None:  # an unknown option first: its suggestion helps more than "required: ..." would
        known = _options(parser._subcommands[command])
        for token in argv[argv.index(command) + 1 :]:
            if token == "--":
                break
            if token.startswith("--") and token.partition("=")[0] not in known:
                flags = [f for f in known if f.startswith("--")]
                parser.exit(2, f"{parser.prog} {command}: error: {_unknown_option_message(token, flags)}\n")
    args = parser.parse_args(argv)
    for warning in _unit_slip_warnings(args):
        print(f"{parser.prog} {args.command}: warning: {warning}", file=sys.stderr)
    try:
        text = args.handler(args)
    except ValueError as err:  # a user's mistake found after parsing, or a limit of the method reached
        parser.exit(2, f"{parser.prog} {args.command}: error: {err}\n")
    except KeyboardInterrupt:
        parser.exit(130, f"{parser.prog} {args.command}: interrupted; nothing was written\n")
    except OSError as err:  # the output could not be written (disk full, permissions)
        parser.exit(2, f"{parser.prog} {args.command}: error: {err.strerror or err}: {err.filename or ''}\n")
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
