"""``coupled-simulate``: the time response of a model of n degrees of freedom, linear or with contact separation
at its contacts (docs/coupled.md)."""

from __future__ import annotations

import math

from squeal_delay.cli.coupled import read_model_parts
from squeal_delay.cli.options import (
    ProgressBar,
    blame,
    bounded_type,
    check_output_file,
    interactive,
    number_type,
    warn,
)
from squeal_delay.errors import InputError, UsageError
from squeal_delay.pipeline.config import schema_default

#: The library's parameters as this command's options.
OPTIONS = {
    "delay_s": "--delay-s",
    "delay_schedule": "--delay-schedule",
    "dt_s": "--dt-s",
    "duration_s": "--duration-s",
    "amplitude_N": "--impulse-amplitude-N",
    "start_s": "--impulse-start-s",
    "width_s": "--impulse-width-s",
    "dof": "--impulse-dof",
    "initial_displacement_m": "--initial-displacement-m",
    "scheme": "--scheme",
    "history": "--history",
}


def add_coupled_simulate_command(sub) -> None:
    """The ``coupled-simulate`` subcommand's options."""
    p = sub.add_parser(
        "coupled-simulate",
        help="time response of a model of n degrees of freedom (coupled modes), linear or with contact separation",
        description="Integrate M x'' + C x' + K x = D x(t - tau) + e_k p(t) of a model file (docs/coupled.md) from the "
        "constant history x(t) = x0, x'(t) = 0 (t <= 0) with fixed-step RK4 (Hermite or linear history) or RK6 "
        "(quintic history), a rectangular force pulse on one degree of freedom, and with --contact-separation the "
        "one-sided law at each contact the model file names (its normal force cut at 0 while it is open, and its "
        "friction with it). Writes t_s, x_<dof>_m and v_<dof>_m_s for every degree of freedom and "
        "normal_force_<contact>_N for every contact to a CSV or Parquet file.",
    )
    p.add_argument(
        "model", metavar="MODEL", help="the model file (YAML or JSON), with contacts for --contact-separation"
    )
    delay = p.add_mutually_exclusive_group(required=True)
    delay.add_argument("--delay-s", type=bounded_type("positive", "s"), metavar="TAU", help="constant delay, s (>= dt)")
    delay.add_argument(
        "--delay-schedule",
        metavar="T0:TAU0,T1:TAU1,...",
        help="delay piecewise linear through (time, delay) knots in s, constant outside them",
    )
    p.add_argument(
        "--duration-s", required=True, type=bounded_type("positive", "s"), metavar="T", help="simulated time, s (> 0)"
    )
    dt = schema_default("simulation.dt_s")
    p.add_argument(
        "--dt-s",
        type=bounded_type("positive", "s"),
        default=dt,
        metavar="DT",
        help=f"time step, s (> 0, <= every delay, small enough for the model's fastest root; default {dt:g})",
    )
    p.add_argument(
        "--scheme",
        choices=("rk4", "rk6"),
        default="rk4",
        help="rk4: classical fourth-order Runge-Kutta; rk6: Butcher's sixth-order method; default rk4",
    )
    p.add_argument(
        "--history",
        choices=("hermite", "linear", "quintic"),
        default=None,
        help="interpolation of the delayed state: hermite (default) or linear (Simulink) with rk4, quintic with rk6",
    )
    p.add_argument(
        "--initial-displacement-m",
        metavar="X1,...,XN",
        help="the constant history x(t) = x0 for t <= 0, one displacement per degree of freedom, m (default 0)",
    )
    pulse = p.add_argument_group("excitation (a rectangular force pulse on one degree of freedom)")
    amp, start, width = (schema_default(f"simulation.excitation.{k}") for k in ("amplitude_m_s2", "start_s", "width_s"))
    pulse.add_argument(
        "--impulse-dof", metavar="DOF", help="the degree of freedom it acts on: a name or a number from 1 (default 1)"
    )
    pulse.add_argument(
        "--impulse-amplitude-N",
        dest="impulse_amplitude_N",
        type=number_type,
        default=amp,
        metavar="F",
        help=f"the pulse's force, N (default {amp:g}; 0: none)",
    )
    pulse.add_argument(
        "--impulse-start-s",
        type=bounded_type("nonnegative", "s"),
        default=start,
        metavar="S",
        help=f"s (>= 0, default {start:g})",
    )
    pulse.add_argument(
        "--impulse-width-s",
        type=bounded_type("positive", "s"),
        default=width,
        metavar="W",
        help=f"s (> 0, default {width:g})",
    )
    p.add_argument(
        "--contact-separation",
        action="store_true",
        help="each contact of the model file opens when its normal force would fall below 0",
    )
    p.add_argument("--out", required=True, metavar="FILE", help="output file, .csv or .parquet")
    p.set_defaults(handler=run_coupled_simulate)


def _dof(text: str | None, names) -> int:
    if text is None:
        return 0
    if text in names:
        return list(names).index(text)
    try:
        k = int(text)
    except ValueError:
        k = 0
    if not 1 <= k <= len(names):
        raise UsageError(
            "--impulse-dof",
            f"must be a degree of freedom's name ({', '.join(names)}) or 1 .. {len(names)}, got {text!r}",
        )
    return k - 1


def _initial(text: str | None, names):
    if text is None:
        return None
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise UsageError("--initial-displacement-m", f"must be numbers separated by commas, got {text!r}") from None
    if len(values) != len(names) or not all(math.isfinite(v) for v in values):
        raise UsageError(
            "--initial-displacement-m",
            f"needs {len(names)} finite displacements in m, one per degree of freedom ({', '.join(names)}), "
            f"got {text!r}",
        )
    return values


def run_coupled_simulate(args) -> str:
    """coupled-simulate: a model file's time response, written with its parameters in the file's metadata."""
    import numpy as np

    from squeal_delay import __version__
    from squeal_delay.io import TABLE_FORMATS, write_columns
    from squeal_delay.simulation.coupled import ForcePulse, coupled_simulate
    from squeal_delay.simulation.inputs import parse_delay_schedule

    check_output_file("--out", args.out, TABLE_FORMATS)
    needs = ("--contact-separation", "contact separation needs the contacts it opens")
    contacts = needs if args.contact_separation else None
    read = read_model_parts(args.model, contacts)
    model = read.model
    dof = _dof(args.impulse_dof, model.dof_names)
    x0 = _initial(args.initial_displacement_m, model.dof_names)
    watch = None
    try:
        delay = parse_delay_schedule(args.delay_schedule) if args.delay_schedule is not None else args.delay_s
        pulse = None
        if args.impulse_amplitude_N != 0.0:
            pulse = ForcePulse(dof, args.impulse_amplitude_N, args.impulse_start_s, args.impulse_width_s)
        watch = ProgressBar("coupled-simulate", "step") if interactive() else None
        result = coupled_simulate(
            model,
            delay,
            args.duration_s,
            args.dt_s,
            pulse,
            args.scheme,
            args.history,
            read.contacts if args.contact_separation else (),
            x0,
            watch,
        )
    except InputError as err:
        raise blame(err, OPTIONS, "--delay-s" if args.delay_schedule is None else "--delay-schedule") from None
    finally:
        if watch is not None:
            watch.close()
    finite = np.all(np.isfinite(result.x_m), axis=1) & np.all(np.isfinite(result.v_m_s), axis=1)
    bad = None if finite.all() else int(np.argmin(finite))
    columns = result.columns([c.name for c in read.contacts] if args.contact_separation else ())
    if bad is not None:
        columns = {k: v[:bad] for k, v in columns.items()}
    peak = np.abs(result.x_m[:bad]).max(axis=0) if (bad is None or bad > 0) else np.zeros(model.dof)
    skip = {"handler", "command", "out"}
    metadata = {
        "made_by": f"squeal-delay {__version__} coupled-simulate",
        "parameters": {k: v for k, v in sorted(vars(args).items()) if k not in skip},
        "model_digest": read.digest,
        "dof_names": list(model.dof_names),
        "contacts": [c.name for c in read.contacts] if args.contact_separation else [],
        "rows": len(columns["t_s"]),
        "max_abs_x_m": {n: (math.inf if bad is not None else float(p)) for n, p in zip(model.dof_names, peak)},
        "overflow_at_s": None if bad is None else float(result.t_s[bad]),
        "settings": result.settings,
    }
    write_columns(args.out, columns, metadata=metadata)
    if bad is not None:
        warn(
            args,
            f"the response grew past the floating-point range at t = {result.t_s[bad]:.6g} s; {args.out} holds the "
            "run up to there",
        )
    elif peak.max() > 1.0:  # as simulate warns
        warn(
            args,
            f"the response grows to |x| = {peak.max():.3g} m, past 1 m: far outside a brake's vibration (linear "
            "growth without bound; --contact-separation bounds it where the model's contacts allow)",
        )
    lines = [
        f"wrote {len(columns['t_s'])} rows to {args.out}: {model.dof} degree{'s' if model.dof > 1 else ''} of "
        f"freedom ({', '.join(model.dof_names)}), {result.settings['scheme']} at dt = {args.dt_s:g} s"
    ]
    lines.append("peak |x|: " + ", ".join(f"{n} {p:.4g} m" for n, p in zip(model.dof_names, peak)))
    if args.contact_separation and result.normal_force_N is not None:
        shares = (result.normal_force_N == 0.0).mean(axis=0)
        opened = [f"{c.name} {100 * s:.1f}% of the time" for c, s in zip(read.contacts, shares)]
        lines.append("open: " + ", ".join(opened))
    return "\n".join(lines) + "\n"
