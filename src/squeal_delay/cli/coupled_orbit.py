"""``coupled-orbit`` and ``coupled-orbit-branch``: the squeal limit cycles of a model of n degrees of freedom with
contact separation at its contacts, as periodic orbits (docs/coupled.md)."""

from __future__ import annotations

from squeal_delay.cli.coupled import read_model_parts
from squeal_delay.cli.options import ProgressBar, bounded_type, check_output_file, whole_type
from squeal_delay.errors import InputError, UsageError
from squeal_delay.io import csv_text, json_text

#: The library's parameters as these commands' options.
OPTIONS = {
    "delay_s": "--delay-s",
    "stop_s": "--delay-to-s",
    "through_s": "--delay-s",
    "param": "--friction-from",
}

#: The most points ``coupled-orbit-branch`` gives a branch.
MAX_BRANCH_POINTS = 400


def add_coupled_orbit_commands(sub) -> None:
    """The ``coupled-orbit`` and ``coupled-orbit-branch`` subcommands' options."""
    p = sub.add_parser(
        "coupled-orbit",
        help="the squeal limit cycle of a coupled model at one delay, as a periodic orbit, with its Floquet stability",
        description="The periodic orbit of a model file's model (docs/coupled.md) with contact separation at every "
        "contact it names, at one delay: collocation on a mesh through every contact's switching times, started "
        "from a settled run with contact separation or from the branches born at the stability chart's "
        "crossings. Gives the period, frequency, each degree of freedom's amplitude and extremes, each contact's "
        "open share of the period, and the Floquet multipliers. status is orbit, no_orbit_equilibrium_stable "
        "(no squeal) or unbounded (separation cannot bound it).",
    )
    p.add_argument("model", metavar="MODEL", help="the model file (YAML or JSON), with its friction and contacts")
    p.add_argument(
        "--delay-s", required=True, type=bounded_type("positive", "s"), metavar="TAU", help="delay tau, s (> 0)"
    )
    p.add_argument(
        "--waveform",
        metavar="FILE",
        help="also write one period of the orbit (t_s, x_<dof>_m) to a .csv or .parquet file",
    )
    p.add_argument(
        "--format",
        choices=("table", "csv", "json"),
        default="table",
        help="output format (default: table; csv and json carry full double precision)",
    )
    p.set_defaults(handler=run_coupled_orbit)

    p = sub.add_parser(
        "coupled-orbit-branch",
        help="the branches of a coupled model's squeal limit cycles over the delay or the friction coefficient (CSV)",
        description="Pseudo-arclength continuation of a coupled model's periodic orbits with contact separation: "
        "over the delay (--delay-from-s/--delay-to-s), every branch born at a crossing of the exact chart; over "
        "the friction coefficient (--friction-from/--friction-to with --delay-s), the branch through the orbit "
        "at the model file's own mu, both ways. Each branch ends at the bounded band's edge (amplitude -> "
        "infinity), at a crossing, or at the range's end. Prints CSV rows, then a comment line (#) per branch "
        "and per change of stability.",
    )
    p.add_argument("model", metavar="MODEL", help="the model file (YAML or JSON), with its friction and contacts")
    p.add_argument("--delay-from-s", type=bounded_type("positive", "s"), metavar="TAU", help="first delay, s (> 0)")
    p.add_argument(
        "--delay-to-s", type=bounded_type("positive", "s"), metavar="TAU", help="last delay, s (> --delay-from-s)"
    )
    p.add_argument(
        "--delay-s",
        type=bounded_type("positive", "s"),
        metavar="TAU",
        help="the fixed delay of a friction branch, s; with a delay range, also the branch through the orbit a run "
        "settles on at this delay",
    )
    p.add_argument(
        "--friction-from",
        type=bounded_type("nonnegative", "dimensionless"),
        metavar="MU",
        help="first friction coefficient of a friction branch (>= 0)",
    )
    p.add_argument(
        "--friction-to",
        type=bounded_type("positive", "dimensionless"),
        metavar="MU",
        help="last friction coefficient (> --friction-from)",
    )
    p.add_argument(
        "--points",
        type=whole_type(2, MAX_BRANCH_POINTS),
        metavar="N",
        help=f"at most N orbits a branch, evenly spread over its points (2..{MAX_BRANCH_POINTS}; default: all the "
        "continuation's points)",
    )
    p.set_defaults(handler=run_coupled_orbit_branch)


#: The model argument needs contacts, and why (read_model_parts).
ORBIT_CONTACTS = ("MODEL", "an orbit needs contact separation")


def _flat(data: dict) -> dict:
    """The orbit's keys with each per-DOF or per-contact mapping spread into columns (x_max_<dof>_m, ...)."""
    out = {}
    for key, value in data.items():
        if key == "multipliers":
            continue
        if isinstance(value, dict):
            stem, unit = (key[: -len("_m")], "_m") if key.endswith("_m") else (key, "")
            out.update({f"{stem}_{name}{unit}": v for name, v in value.items()})
        else:
            out[key] = value
    return out


def run_coupled_orbit(args) -> str:
    from squeal_delay.io import TABLE_FORMATS, write_columns
    from squeal_delay.orbits.coupled_orbit import coupled_periodic_orbit

    read = read_model_parts(args.model, ORBIT_CONTACTS)
    if args.waveform is not None:
        check_output_file("--waveform", args.waveform, TABLE_FORMATS)
    bar = ProgressBar("coupled-orbit", "step", lines=True)
    try:
        orbit = coupled_periodic_orbit(read, args.delay_s, progress=bar)
    except InputError as err:
        raise UsageError(OPTIONS.get(err.parameter, "--delay-s"), str(err)) from None
    finally:
        bar.close()
    if args.waveform is not None:
        if orbit.point is None:
            raise UsageError("--waveform", f"no orbit to write: the status at this delay is {orbit.status}")
        columns = {"t_s": orbit.t_s} | {f"x_{n}_m": orbit.x_m[:, k] for k, n in enumerate(orbit.dof_names)}
        write_columns(args.waveform, columns, metadata={"orbit": orbit.as_dict(), "model_digest": read.digest})
    data = orbit.as_dict()
    if args.format == "json":
        return json_text(data)
    if args.format == "csv":
        flat = _flat(data)
        return csv_text(list(flat), [flat])
    lines = [
        f"Orbit of {args.model} at tau = {args.delay_s:g} s, mu = {orbit.friction_coefficient:g} "
        f"({len(orbit.dof_names)} degrees of freedom, contacts {', '.join(orbit.contact_names)})",
        f"  unstable roots of the equilibrium: {orbit.unstable_roots}",
    ]
    p = orbit.point
    if p is None:
        why = {
            "no_orbit_equilibrium_stable": "no orbit: the equilibrium is stable at this delay, the vibration decays",
            "unbounded": "unbounded: the equilibrium is unstable, no run settles and no branch of orbits reaches "
            "this delay, so contact separation cannot bound the growth",
        }[orbit.status]
        return "\n".join(lines + [f"  status: {why}"]) + "\n"
    settles = "stable: the squeal settles on it" if p.stable else "unstable: the squeal does not settle on it"
    lines += [f"  status: orbit, {settles}", f"  frequency: {p.freq_hz:.10g} Hz (period {p.period_s:.10g} s)"]
    for name, amp, hi, lo in zip(orbit.dof_names, p.amplitude_m, p.x_max_m, p.x_min_m):
        lines.append(f"  {name}: amplitude {amp:.8g} m (x_max = {hi:.8g} m, x_min = {lo:.8g} m)")
    for name, share in zip(orbit.contact_names, p.open_fraction):
        lines.append(f"  contact {name} open {100 * share:.2f} % of the period")
    lines += [
        f"  Floquet: largest |multiplier| but the trivial one = {p.floquet_max_abs:.8f} "
        f"({'< 1, stable' if p.stable else '>= 1, unstable'}); trivial multiplier off 1 by "
        f"{p.trivial_multiplier_error:.1e}",
        f"  found by {orbit.method}",
    ]
    return "\n".join(lines) + "\n"


def _spread(points, count):
    if count is None or len(points) <= count:
        return list(points)
    idx = sorted({round(i * (len(points) - 1) / (count - 1)) for i in range(count)})
    return [points[i] for i in idx]


def run_coupled_orbit_branch(args) -> str:
    from dataclasses import replace

    from squeal_delay.orbits.coupled_collocation import coupled_problem
    from squeal_delay.orbits.coupled_continuation import coupled_branch_rows, delay_branches, friction_branches
    from squeal_delay.orbits.coupled_studies import branch_columns, change_kind

    delay_range = (args.delay_from_s, args.delay_to_s)
    friction_range = (args.friction_from, args.friction_to)
    if any(v is not None for v in delay_range) == any(v is not None for v in friction_range):
        raise UsageError(
            "--delay-from-s", "give either --delay-from-s and --delay-to-s, or --friction-from, --friction-to and "
            "--delay-s",
        )  # fmt: skip
    read = read_model_parts(args.model, ORBIT_CONTACTS)
    bar = ProgressBar("coupled-orbit-branch", "branch", lines=True)
    try:
        if args.delay_from_s is not None or args.delay_to_s is not None:
            if None in delay_range or not args.delay_from_s < args.delay_to_s:
                raise UsageError("--delay-to-s", "needs --delay-from-s and a larger --delay-to-s")
            branches = delay_branches(read, args.delay_from_s, args.delay_to_s, args.delay_s, progress=bar)
            what = f"delay from {args.delay_from_s:g} to {args.delay_to_s:g} s"
        else:
            if None in friction_range or not args.friction_from < args.friction_to:
                raise UsageError("--friction-to", "needs --friction-from and a larger --friction-to")
            if args.delay_s is None:
                raise UsageError("--delay-s", "a friction branch needs its fixed delay, s")
            branches = friction_branches(read, args.delay_s, args.friction_from, args.friction_to, progress=bar)
            what = f"friction coefficient from {args.friction_from:g} to {args.friction_to:g}"
            what += f" at tau = {args.delay_s:g} s"
    except InputError as err:
        raise UsageError(OPTIONS.get(err.parameter, "MODEL"), str(err)) from None
    finally:
        bar.close()
    pr, _ = coupled_problem(read.model, read.contacts, read.friction)
    branches = [replace(b, points=tuple(_spread(b.points, args.points))) for b in branches]
    columns = branch_columns(pr.dof_names, pr.contact_names)
    text = csv_text(columns, coupled_branch_rows(branches, pr.dof_names, pr.contact_names))
    notes = [f"# {len(branches)} branch{'es' if len(branches) != 1 else ''} over the {what}"]
    for i, b in enumerate(branches, start=1):
        if b.birth is not None:
            unit = " s" if b.parameter == "delay" else ""
            born = f"born at {b.birth:.9g}{unit} ({b.birth_freq_hz:.6g} Hz)"
        else:
            born = f"through the orbit a run settles on, begins: {b.begins}"
        notes.append(f"# branch {i}: {born}; {len(b.points)} orbits; ends: {b.end}")
        for e in b.edges:
            notes.append(
                f"#   band edge (amplitude -> infinity) at delay {e.delay_s:.9g} s, mu {e.friction_coefficient:.9g}"
            )
        for c in b.changes:
            where = f"delay {c.delay_s:.9g} s, mu {c.friction_coefficient:.9g}"
            notes.append(f"#   {change_kind(c)}: the stability changes at {where}")
    return text + "\n".join(notes) + "\n"
