"""The ``squeal-delay`` parser: every subcommand and its options, unit-named with the old spellings as hidden
aliases, the nearest option suggested for a typo, and warnings for probable unit slips.
"""

from __future__ import annotations

import argparse
import re

from squeal_delay import __version__
from squeal_delay.cli.coupled import run_coupled_chart, run_coupled_roots, run_coupled_stability
from squeal_delay.cli.coupled_orbit import add_coupled_orbit_commands
from squeal_delay.cli.coupled_time import add_coupled_simulate_command
from squeal_delay.cli.noise import add_noise_command
from squeal_delay.cli.options import (
    add_contact_options,
    add_mode_options,
    bounded_type,
    count_type,
    number_type,
    readable,
    schema_range,
    whole_type,
)
from squeal_delay.cli.pipeline import run_check_config, run_pipeline_step
from squeal_delay.cli.signals import run_tf_metrics
from squeal_delay.cli.simulation import run_orbit, run_orbit_branch, run_simulate
from squeal_delay.cli.stability import run_propensity, run_roots, run_stability
from squeal_delay.pipeline.config import schema_default
from squeal_delay.pipeline.specs import CHARTS
from squeal_delay.schemas import load_schema

__all__ = ["build_parser"]

#: The most points ``orbit-branch --points`` gives a branch: each is an orbit solved, about 10 ms (1000 points of
#: one branch take 11 s; 5000 took 61 s, with nothing on a pipe for 30 s).
MAX_BRANCH_POINTS = 1000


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
        super().error(readable(message))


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
    add_mode_options(p)
    p.add_argument(
        "--tau-max-s", required=True, type=bounded_type("positive", "s"), metavar="T", help="largest delay, s (> 0)"
    )
    p.set_defaults(handler=run_stability)

    p = sub.add_parser(
        "roots",
        help="rightmost characteristic roots at one delay (collocation + Newton)",
        description="The N rightmost roots of s^2 + 2 n s + omega_n^2 = k_n exp(-tau s) (Eq. (2)), from a "
        "Chebyshev collocation of the delay equation, each refined by Newton's method.",
    )
    add_mode_options(p)
    p.add_argument(
        "--delay-s", required=True, type=bounded_type("nonnegative", "s"), metavar="TAU", help="delay tau, s (>= 0)"
    )
    p.add_argument(
        "--count",
        type=count_type,
        default=6,
        metavar="N",
        help="number of roots, conjugates counted separately (1..200, default 6)",
    )
    p.set_defaults(handler=run_roots)

    p = sub.add_parser(
        "coupled-stability",
        help="exact crossings over the delay of a model of n degrees of freedom (coupled modes)",
        description="Every delay 0 <= tau <= T at which roots of M x'' + C x' + K x = D x(t - tau) cross the "
        "imaginary axis, with their tendency, multiplicity and the unstable-root count on each side; the delay "
        "margin and its onset frequency. MODEL is a YAML or JSON file of the matrices (docs/coupled.md).",
    )
    p.add_argument("model", metavar="MODEL", help="the model file (YAML or JSON: mass_kg, damping_N_s_per_m, ...)")
    p.add_argument(
        "--tau-max-s", required=True, type=bounded_type("positive", "s"), metavar="T", help="largest delay, s (> 0)"
    )
    p.add_argument(
        "--format",
        choices=("table", "csv", "json"),
        default="table",
        help="output format (default: table; csv and json carry full double precision)",
    )
    p.add_argument(
        "--route",
        choices=("auto", "exact", "sweep"),
        default="auto",
        help="how the crossing frequencies are found: exact (the Kronecker eigenproblem, up to 24 degrees of "
        "freedom), sweep (the unit-circle eigenvalues over a frequency grid, up to 100), or auto (exact up to 16, "
        "where it stops paying; default)",
    )
    p.set_defaults(handler=run_coupled_stability)

    p = sub.add_parser(
        "coupled-roots",
        help="rightmost characteristic roots of a coupled model at one delay (collocation + Newton)",
        description="The N rightmost roots with Im s >= 0 of det(s^2 M + s C + K - D exp(-s tau)) = 0, from a "
        "Chebyshev collocation of the n-DOF delay equation, each refined by Newton's method and repeated by its "
        "multiplicity, with its residual.",
    )
    p.add_argument("model", metavar="MODEL", help="the model file (YAML or JSON)")
    p.add_argument(
        "--delay-s", required=True, type=bounded_type("nonnegative", "s"), metavar="TAU", help="delay tau, s (>= 0)"
    )
    p.add_argument(
        "--count", type=count_type, default=6, metavar="N", help="number of roots with Im s >= 0 (1..200, default 6)"
    )
    p.add_argument(
        "--format",
        choices=("table", "csv", "json"),
        default="table",
        help="output format (default: table; csv and json carry full double precision)",
    )
    p.set_defaults(handler=run_coupled_roots)

    p = sub.add_parser(
        "coupled-chart",
        help="the exact stability chart of a coupled model over (friction coefficient, delay)",
        description="The unstable-root count of a model given with friction (K_f, mu, beta) on a grid of friction "
        "coefficients and delays, by the exact method at each mu, with the crossing curves tau_l(mu) and the "
        "flutter boundary of the delay-free model: counts.parquet, curves.csv, chart.json and the figure "
        "chart.png/.svg under --out.",
    )
    p.add_argument("model", metavar="MODEL", help="the model file, with friction: {coupling_N_per_m, ...}")
    p.add_argument(
        "--friction-from",
        required=True,
        type=bounded_type("nonnegative", "dimensionless"),
        metavar="MU",
        help="first friction coefficient (>= 0)",
    )
    p.add_argument(
        "--friction-to",
        required=True,
        type=bounded_type("positive", "dimensionless"),
        metavar="MU",
        help="last friction coefficient (> --friction-from)",
    )
    p.add_argument(
        "--tau-max-s", required=True, type=bounded_type("positive", "s"), metavar="T", help="largest delay, s (> 0)"
    )
    p.add_argument(
        "--friction-points",
        type=whole_type(2, 2000),
        default=200,
        metavar="N",
        help="friction coefficients on the grid (2..2000, default 200)",
    )
    p.add_argument(
        "--delay-points",
        type=whole_type(2, 2000),
        default=200,
        metavar="N",
        help="delays on the grid (2..2000, default 200)",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="folder for the chart's files")
    p.set_defaults(handler=run_coupled_chart)
    add_coupled_simulate_command(sub)
    add_coupled_orbit_commands(sub)

    p = sub.add_parser(
        "simulate",
        help="time response of Eq. (1), linear or with contact separation (Sec. 4.1, 4.2)",
        description="Integrate Eq. (1) from rest with fixed-step RK4 and write t_s,x_m,v_m_s,a_m_s2 (plus "
        "normal_force_N with contact separation) to a CSV or Parquet file, chosen by the file's ending.",
    )
    add_mode_options(p, with_format=False)
    delay = p.add_mutually_exclusive_group(required=True)
    delay.add_argument("--delay-s", type=bounded_type("positive", "s"), metavar="TAU", help="constant delay, s (>= dt)")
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
    dt_range, dt_allowed = schema_range("simulation", "dt_s")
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
        (
            p,
            "--output-dt-s",
            "positive",
            "s",
            "DT_OUT",
            None,
            False,
            "write the run every DT_OUT s (> 0) instead of at every step, read off the scheme's history "
            "interpolant (quintic with rk6, cubic with hermite), so --dt-s may be coarser than the output",
        ),
        (excitation, "--impulse-amplitude-m-s2", "any", "m/s^2", "A", amp, False, f"m/s^2 (default {amp:g})"),
        (excitation, "--impulse-start-s", "nonnegative", "s", "S", start, False, f"s (>= 0, default {start:g})"),
        (excitation, "--impulse-width-s", "positive", "s", "W", width, False, f"s (> 0, default {width:g})"),
        (contact, "--normal-force-N", "normal_force_N", "N", "N0", None, False, "preload N0, N"),
        (contact, "--friction-coefficient", "friction_coefficient", "", "MU", None, False, f"mu (default {mu:g})"),
        (contact, "--modal-mass-kg", "modal_mass_kg", "kg", "M", None, False, f"m, kg (default {mass:g})"),
    ):
        if kind in ("any", "positive", "nonnegative"):
            convert = number_type if kind == "any" else bounded_type(kind, unit or "dimensionless")
        else:  # a key of the config's simulation.contact: the same range
            convert, allowed = schema_range("simulation.contact", kind)
            text = text.replace("(", f"({allowed}, ") if "(" in text else f"{text} ({allowed})"
        group.add_argument(flag, type=convert, default=default, required=required, metavar=metavar, help=text)
    p.add_argument("--out", required=True, metavar="FILE", help="output file, .csv or .parquet")
    p.set_defaults(handler=run_simulate)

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
        type=bounded_type("positive", "Hz"),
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
    window_range, window_allowed = schema_range("timefreq", "metrics_window_s")
    p.add_argument(
        "--window-s",
        type=window_range,
        default=window,
        metavar="W",
        help=f"spectrogram window, s ({window_allowed}, default {window:g})",
    )
    p.add_argument(
        "--threshold",
        type=bounded_type("positive", "the signal's unit"),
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
    p.set_defaults(handler=run_tf_metrics)

    add_noise_command(sub)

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
    p.set_defaults(handler=run_propensity)

    p = sub.add_parser(
        "orbit",
        help="the squeal limit cycle at one delay, as a periodic orbit, with its Floquet stability (Sec. 4.2.1)",
        description="The periodic orbit of Eq. (1) with contact separation at one delay, computed directly by "
        "collocation on a mesh through the switching times (not by simulation): period, frequency, largest and "
        "smallest displacement, the fraction of the period the contact is open, and the Floquet multipliers. "
        "status is orbit, no_orbit_equilibrium_stable (no squeal) or unbounded (separation cannot bound it).",
    )
    add_mode_options(p, with_format=False)
    p.add_argument(
        "--delay-s", required=True, type=bounded_type("positive", "s"), metavar="TAU", help="delay tau, s (> 0)"
    )
    add_contact_options(p)
    p.add_argument(
        "--waveform", metavar="FILE", help="also write one period of the orbit (t_s, x_m) to a .csv or .parquet file"
    )
    p.add_argument(
        "--format",
        choices=("table", "csv", "json"),
        default="table",
        help="output format (default: table; csv and json carry full double precision)",
    )
    p.set_defaults(handler=run_orbit)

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
    add_mode_options(p, with_format=False)
    for flag, unit, text in (
        ("--delay-from-s", "s", "first delay of the range, s (> 0)"),
        ("--delay-to-s", "s", "last delay of the range, s (> --delay-from-s)"),
        ("--delay-s", "s", "the fixed delay of a coupling branch, s (> 0)"),
    ):
        p.add_argument(flag, type=bounded_type("positive", unit), metavar="TAU", help=text)
    for flag, text in (
        ("--coupling-from-per-s2", "first k_n of a coupling branch, 1/s^2"),
        ("--coupling-to-per-s2", "last k_n of a coupling branch, 1/s^2 (> --coupling-from-per-s2)"),
    ):
        p.add_argument(flag, type=schema_range("mode", "coupling_per_s2")[0], metavar="K", help=text)
    add_contact_options(p)
    p.add_argument(
        "--points",
        type=whole_type(2, MAX_BRANCH_POINTS),
        metavar="N",
        help=f"give every branch at N evenly spaced values of the parameter (2..{MAX_BRANCH_POINTS}, about 10 ms "
        "each; default: the continuation's own points, closer where the orbit changes fast)",
    )
    p.set_defaults(handler=run_orbit_branch)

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
        p.set_defaults(handler=run_pipeline_step)

    p = sub.add_parser(
        "check-config",
        help="check config files as the pipeline would, before snakemake reads them",
        description="Read and check YAML config files as the pipeline does (merged key by key over "
        "config/config.yaml of the current folder, if there is one, and the schema's defaults): a key given twice, "
        "a number with a leading zero, a file that is not a regular UTF-8 file holding a mapping, and every value "
        "against the schema; then the mode sheet and the models sheet the config names, with every model file, as "
        "the workflow reads them when it starts. Snakemake reads --configfile itself before the workflow's checks "
        "run, and some of these (a FIFO, /dev/zero, a file holding 42) it reports only with a traceback or waits "
        "on for ever: run this first, as `make report CONFIG=...` does.",
    )
    p.add_argument("configfile", nargs="+", metavar="FILE", help="the config files, in the order snakemake gets them")
    p.set_defaults(handler=run_check_config)
    return parser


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


def option_table(parser: argparse.ArgumentParser) -> dict[str, bool]:
    """Every long option of ``parser`` and its subcommands, and whether it takes a value (read from the parser,
    so that no list is kept by hand)."""
    out: dict[str, bool] = {}
    for action in parser._actions:  # argparse keeps no public list of a parser's arguments
        for flag in action.option_strings:
            out[flag] = action.nargs != 0
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                out.update(option_table(sub))
    return out


def normalized_argv(argv: list[str], takes_value: dict[str, bool]) -> list[str]:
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


def unknown_option_message(token: str, known) -> str:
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


def unit_slip_warnings(args) -> list[str]:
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
