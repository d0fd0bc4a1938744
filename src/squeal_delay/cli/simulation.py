"""``simulate``, ``orbit`` and ``orbit-branch``: runs of Eq. (1) (Sec. 4) and its limit cycles."""

from __future__ import annotations

import math
import sys

from squeal_delay import __version__
from squeal_delay.cli.options import (
    OPTIONS,
    SIMULATE_OPTIONS,
    ProgressBar,
    blame,
    check_output_file,
    contact_of,
    interactive,
    mode_of,
    warn,
)
from squeal_delay.errors import InputError, UsageError
from squeal_delay.io import csv_text, json_text
from squeal_delay.model.mode import ModeParameters
from squeal_delay.pipeline.config import schema_default


def run_orbit(args) -> str:
    from squeal_delay.io import TABLE_FORMATS, write_columns
    from squeal_delay.orbits.orbit import periodic_orbit

    contact = contact_of(args)
    if args.waveform is not None:
        check_output_file("--waveform", args.waveform, TABLE_FORMATS)
    try:
        bar = ProgressBar("orbit", "step", lines=True)
        try:
            orbit = periodic_orbit(mode_of(args), args.delay_s, contact, progress=bar)
        finally:
            bar.close()
    except InputError as err:
        raise blame(err, OPTIONS, "--delay-s") from None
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
    mode = mode_of(args)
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


def run_orbit_branch(args) -> str:
    from squeal_delay.orbits.bands import branch_rows, describing_function_edge, stable_band
    from squeal_delay.orbits.continuation import coupling_branches, orbit_branches
    from squeal_delay.orbits.points import BRANCH_COLUMNS

    contact = contact_of(args)
    mode = mode_of(args)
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
    if hi - lo < 1e-9 * hi:  # no continuation step falls inside: it printed only comments
        flag = "--delay-to-s" if delay_range else "--coupling-to-per-s2"
        raise UsageError(
            flag,
            f"the range {lo!r} .. {hi!r} {unit} is narrower than 1e-9 of its values: for the orbit at one value use "
            "squeal-delay orbit --delay-s TAU (with --coupling-per-s2 K)",
        )
    bar = ProgressBar("orbit-branch", "branch", lines=True)
    try:
        if delay_range:
            branches = orbit_branches(mode, contact, args.delay_from_s, args.delay_to_s, progress=bar)
        else:
            branches = coupling_branches(
                mode, contact, args.delay_s, args.coupling_from_per_s2, args.coupling_to_per_s2, progress=bar
            )
    except InputError as err:
        options = OPTIONS | {
            "start": "--coupling-from-per-s2",
            "stop": "--coupling-to-per-s2",
            "stop_s": "--delay-to-s",
        }
        raise blame(err, options, "--delay-to-s" if delay_range else "--delay-s") from None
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


def run_simulate(args) -> str:
    from tqdm import tqdm

    from squeal_delay.io import TABLE_FORMATS, write_columns
    from squeal_delay.simulation.inputs import ContactSeparation, Excitation, parse_delay_schedule
    from squeal_delay.simulation.simulate import SCHEMES, simulate

    check_output_file("--out", args.out, TABLE_FORMATS)
    contact_options = {
        "--normal-force-N": args.normal_force_N,
        "--friction-coefficient": args.friction_coefficient,
        "--modal-mass-kg": args.modal_mass_kg,
    }
    if args.contact_separation and args.normal_force_N is None:
        raise UsageError("--normal-force-N", "is required with --contact-separation")
    given = [k for k, v in contact_options.items() if v is not None]
    if given and not args.contact_separation:
        raise UsageError(given[0], "only applies with --contact-separation")
    if args.history is None:  # this command's default history depends on its scheme
        args.history = schema_default("simulation.history") if args.scheme == "rk4" else SCHEMES[args.scheme][0]
    options = {  # the library's parameters as this command's options: the library checks every value once
        **SIMULATE_OPTIONS,
        "delay_s": "--delay-s" if args.delay_schedule is None else "--delay-schedule",
    }
    watch = None
    try:
        if args.delay_schedule is not None:
            delay = parse_delay_schedule(args.delay_schedule)
        else:
            delay = args.delay_s
        contact = None
        if args.contact_separation:
            mu, mass = args.friction_coefficient, args.modal_mass_kg
            contact = ContactSeparation(
                args.normal_force_N,
                schema_default("simulation.contact.friction_coefficient") if mu is None else mu,
                schema_default("simulation.contact.modal_mass_kg") if mass is None else mass,
            )
        excitation = Excitation(args.impulse_amplitude_m_s2, args.impulse_start_s, args.impulse_width_s)
        watch = ProgressBar("simulate", "step") if interactive() else None
        result = simulate(
            mode_of(args),
            delay,
            args.duration_s,
            args.dt_s,
            args.history,
            excitation,
            contact,
            args.scheme,
            watch,
            output_dt_s=args.output_dt_s,
        )
    except InputError as err:
        raise blame(err, options, "--delay-s") from None
    finally:
        if watch is not None:
            watch.close()
    steps = len(result.t_s) - 1
    big = steps > 400_000 and interactive()
    bar = (lambda it: tqdm(it, desc=f"writing {args.out}", unit="chunk", file=sys.stderr, delay=1.0)) if big else None
    import numpy as np

    overflow = result.overflow_index
    finite = result.before_overflow()
    peak = float(np.max(np.abs(finite.x_m))) if len(finite.x_m) else 0.0
    margin = accuracy_margin(mode_of(args), args.dt_s, args.scheme)
    accurate = margin >= 1.0
    metadata = {
        "made_by": f"squeal-delay {__version__} simulate",
        "parameters": run_parameters(args),
        "rows": len(finite.t_s),
        "max_abs_x_m": math.inf if overflow is not None else peak,  # of the run, not only of the rows written
        "grew_past_1_m": peak > 1.0 or overflow is not None,
        "overflow_at_s": None if overflow is None else float(result.t_s[overflow]),
        "accurate": accurate,
        "accurate_dt_s_max": args.dt_s * margin,  # RK4: amplitude drift under 1e-3 a period; RK6: resolved
    }
    write_columns(args.out, finite.columns(), progress=bar, metadata=metadata)
    if not accurate:
        warn(
            args,
            f"--dt-s {args.dt_s:g} leaves the range where RK4 is accurate for this mode: an amplitude error of about "
            f"{rk4_drift(args.dt_s, mode_of(args)):.1e} per period (under 1e-3 needs --dt-s <= "
            f"{args.dt_s * margin:.3g}, or --scheme rk6)",
        )
    if overflow is not None:
        warn(
            args,
            f"the response passes the floating-point range at t = {result.t_s[overflow]:.6g} s: it grows without "
            "bound, far outside a brake's vibration (--contact-separation bounds it where the model allows)",
        )
    elif peak > 1.0:
        warn(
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
RK4_ACCURATE = 0.45


def rk4_drift(dt_s: float, mode: ModeParameters) -> float:
    from squeal_delay.model.mode import ModeArrays
    from squeal_delay.simulation.inputs import MAX_RATE_STEP, largest_step_s

    y = dt_s * MAX_RATE_STEP / float(largest_step_s(ModeArrays.of(mode).atleast_1d())[0])
    return 2 * math.pi * y**5 / 144


def accuracy_margin(mode: ModeParameters, dt_s: float, scheme: str) -> float:
    """How many times over the step could grow and stay accurate (>= 1: accurate): RK4 within dt |s|_max <= 0.45,
    RK6 wherever it resolves the mode (its amplitude error is 2.4e-6 a step at its limit)."""
    from squeal_delay.model.mode import ModeArrays
    from squeal_delay.simulation.inputs import MAX_RATE_STEP, largest_step_s

    largest = float(largest_step_s(ModeArrays.of(mode).atleast_1d(), scheme)[0])
    if scheme == "rk6":
        return largest / dt_s
    return largest * RK4_ACCURATE / MAX_RATE_STEP / dt_s


def run_parameters(args) -> dict:
    """The command's parameters, under the unit-named option names (how the file was made)."""
    skip = {"handler", "command", "out", "format"}
    return {k: v for k, v in sorted(vars(args).items()) if k not in skip}
