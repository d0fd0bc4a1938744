"""What the command groups share: option types that name their range, the mode and contact options, the
library's refusals mapped to options, output checks, warnings and progress bars.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

from squeal_delay.errors import UsageError
from squeal_delay.io import output_file_problem
from squeal_delay.model.mode import ModeParameters
from squeal_delay.pipeline.config import schema_default
from squeal_delay.progress import Step
from squeal_delay.schemas import load_schema

_LONG_WORD = re.compile(r"\S{121,}")


def readable(message: str) -> str:
    """``message`` with every echoed word over 120 characters cut to its start and end (a 100 000-digit number
    or a 100 kB channel name is refused by name, not printed whole)."""
    return _LONG_WORD.sub(lambda m: f"{m[0][:60]}...({len(m[0])} characters)...{m[0][-20:]}", message)


def number_type(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return value


def bounded_type(kind: str, unit: str):
    def convert(text: str) -> float:
        value = number_type(text)
        if kind == "positive" and not value > 0.0:
            raise argparse.ArgumentTypeError(f"must be > 0 ({unit}), got {text!r}")
        if kind == "nonnegative" and not value >= 0.0:
            raise argparse.ArgumentTypeError(f"must be >= 0 ({unit}), got {text!r}")
        return value

    convert.__name__ = f"{kind} number"
    return convert


def schema_range(section: str, key: str):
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
        value = number_type(text)
        if (
            (above is not None and not value > above)
            or (low is not None and not value >= low)
            or (high is not None and not value <= high)
        ):
            raise argparse.ArgumentTypeError(f"must be {allowed}, got {text!r}")
        return value

    convert.__name__ = "number"
    return convert, allowed


def count_type(text: str) -> int:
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


def add_mode_options(parser: argparse.ArgumentParser, with_format: bool = True) -> None:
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
        convert, allowed = schema_range("mode", key)
        group.add_argument(flag, required=True, type=convert, metavar=metavar, help=f"{text} ({allowed})")
    if not with_format:
        return
    parser.add_argument(
        "--format",
        choices=("table", "csv", "json"),
        default="table",
        help="output format (default: table, for people; csv and json carry full double precision)",
    )


def whole_type(low: int, high: int):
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


def add_contact_options(parser: argparse.ArgumentParser) -> None:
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
        convert, allowed = schema_range("simulation.contact", key)
        text = text.replace("(", f"({allowed}, ") if "(" in text else f"{text} ({allowed})"
        contact.add_argument(flag, type=convert, metavar=metavar, help=text)


def mode_of(args) -> ModeParameters:
    return ModeParameters(args.natural_frequency_hz, args.damping_ratio, args.coupling_per_s2)


#: The library's parameter names (:attr:`squeal_delay.errors.InputError.parameter`) as the commands' options.
OPTIONS = {
    "natural_frequency_hz": "--natural-frequency-hz",
    "damping_ratio": "--damping-ratio",
    "coupling_per_s2": "--coupling-per-s2",
    "delay_s": "--delay-s",
    "delay_schedule": "--delay-schedule",
    "tau_max_s": "--tau-max-s",
    "dt_s": "--dt-s",
    "output_dt_s": "--output-dt-s",
    "duration_s": "--duration-s",
    "scheme": "--scheme",
    "history": "--history",
    "normal_force_N": "--normal-force-N",
    "friction_coefficient": "--friction-coefficient",
    "modal_mass_kg": "--modal-mass-kg",
}

#: ``simulate``'s pulse: the :class:`squeal_delay.simulation.simulate.Excitation` fields as its options.
SIMULATE_OPTIONS = OPTIONS | {
    "amplitude_m_s2": "--impulse-amplitude-m-s2",
    "start_s": "--impulse-start-s",
    "width_s": "--impulse-width-s",
}


def blame(err: ValueError, options: dict[str, str], default: str) -> UsageError:
    """``err`` as the command line's error: the option that names the parameter the library blames (``options``
    maps the library's parameter names to this command's options), else ``default``."""
    parameter = getattr(err, "parameter", None)
    return UsageError(options.get(parameter, default), str(err))


def contact_of(args):
    from squeal_delay.simulation.inputs import ContactSeparation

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


def check_output_file(option: str, path: str, endings) -> None:
    out = Path(path)
    if out.suffix.lower() not in endings:
        raise UsageError(option, f"the file ending must be one of {', '.join(endings)}, got {path!r}")
    problem = output_file_problem(out)
    if problem is not None:
        raise UsageError(option, f"{path!r}: {problem}")


def steps_bar(names, what: str):
    """``names`` one by one, with a progress bar when there are several and they take over a second."""
    bar = ProgressBar(what, what)
    try:
        for k, n in enumerate(names):
            yield n
            bar(Step(f"{n} done", k + 1, len(names)))
    finally:
        bar.close()


def interactive() -> bool:
    """Progress bars only for a person at a terminal: silent when stdout (or stderr) is not one."""
    return sys.stdout.isatty() and sys.stderr.isatty()


class ProgressBar:
    """Progress of long library work: a tqdm bar on stderr, shown after a second, when :func:`interactive`;
    else the library's messages as lines on stderr (as a log shows them). Takes the library's
    :class:`squeal_delay.progress.Step` messages (plain strings count one each)."""

    def __init__(self, desc: str, unit: str, lines: bool = False):
        self.bar = None
        self.lines = lines
        if interactive():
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


def warn(args, text: str) -> None:
    print(f"squeal-delay {args.command}: warning: {text}", file=sys.stderr)
