"""The error model: every refusal of a user's value is an InputError naming the parameter that was made bad, the
command line blames the option of that parameter with the library's own wording, and any other exception is
not reported as the user's mistake."""

import math

import numpy as np
import pytest

from squeal_delay.cli import main as cli_main
from squeal_delay.cli.options import OPTIONS, SIMULATE_OPTIONS, blame
from squeal_delay.errors import ConfigError, InputError, UsageError
from squeal_delay.model.mode import PAPER_MODE, ModeParameters
from squeal_delay.simulation.inputs import ContactSeparation, Excitation, parse_delay_schedule
from squeal_delay.simulation.simulate import simulate
from squeal_delay.stability.sensitivity import SweepSpec

PULSE = Excitation(100.0, 0.01, 1e-4)


def run(**change):
    """simulate() at the paper's mode with one argument changed."""
    args = dict(delay=0.0003, duration_s=0.05, dt_s=1e-5, history="hermite", excitation=PULSE, scheme="rk4")
    args.update(change)
    return simulate(PAPER_MODE, **args)


# each case: a call with one value made bad, and the parameter that value was given as
CASES = [
    (lambda: ModeParameters(1500.0, -0.1, 3e7), "damping_ratio"),
    (lambda: ModeParameters(-1500.0, 0.005, 3e7), "natural_frequency_hz"),
    (lambda: ModeParameters(1500.0, 0.005, math.nan), "coupling_per_s2"),
    (lambda: run(dt_s=0.0), "dt_s"),
    (lambda: run(dt_s=2e-4), "dt_s"),  # cannot resolve a 1500 Hz mode (it needs dt_s <= 1.4e-4 s)
    (lambda: run(duration_s=-1.0), "duration_s"),
    (lambda: run(duration_s=1e4), "duration_s"),  # past the stored-size limit
    (lambda: run(delay=1e-6), "delay_s"),  # shorter than the step
    (lambda: run(scheme="rk5"), "scheme"),
    (lambda: run(history="quintic"), "history"),  # not a history of rk4
    (lambda: run(excitation=Excitation(100.0, 0.2, 1e-4)), "start_s"),  # starts after the run
    (lambda: run(excitation=Excitation(100.0, 0.01, 2e-6)), "width_s"),  # under half a step
    (lambda: run(excitation=Excitation(100.0, 0.01, 0.1)), "width_s"),  # does not end within the run
    (lambda: Excitation(100.0, -1.0, 1e-4), "start_s"),
    (lambda: Excitation(math.inf, 0.01, 1e-4), "amplitude_m_s2"),
    (lambda: ContactSeparation(0.0, 0.3, 0.1), "normal_force_N"),
    (lambda: ContactSeparation(50.0, 0.3, -0.1), "modal_mass_kg"),
    (lambda: parse_delay_schedule("a:b"), "delay_schedule"),
    (lambda: parse_delay_schedule("0:-1"), "delay_schedule"),
    (lambda: SweepSpec("coupling", 1.0, 2.0, 1), "points"),
    (lambda: SweepSpec("coupling", 1.0, 2.0, 10, "cubic"), "spacing"),
]


@pytest.mark.parametrize("call, parameter", CASES, ids=[f"{i}-{p}" for i, (_, p) in enumerate(CASES)])
def test_every_refusal_is_an_input_error_naming_the_parameter(call, parameter):
    with pytest.raises(InputError) as caught:
        call()
    assert caught.value.parameter == parameter
    assert str(caught.value)  # a message, not an empty refusal


def test_the_squeal_search_names_the_sampling_rate():
    from squeal_delay.signals.events import squeal_events

    with pytest.raises(InputError) as caught:
        squeal_events(np.zeros(400), 400.0, window_s=0.5)
    assert caught.value.parameter in ("sampling_rate_hz", "window_s")


def test_blame_maps_the_parameter_to_its_option():
    err = blame(InputError("dt_s is too large", parameter="dt_s"), OPTIONS, "--delay-s")
    assert isinstance(err, UsageError) and err.option == "--dt-s"
    assert blame(InputError("?", parameter="width_s"), SIMULATE_OPTIONS, "--delay-s").option == "--impulse-width-s"
    assert blame(InputError("?", parameter=None), OPTIONS, "--delay-s").option == "--delay-s"


@pytest.mark.parametrize(
    "options, change, option",
    [
        (["--dt-s", "2e-4"], {"dt_s": 2e-4}, "--dt-s"),
        (["--delay-s", "1e-6"], {"delay": 1e-6}, "--delay-s"),
        (["--duration-s", "1999"], {"duration_s": 1999.0}, "--duration-s"),
        (["--impulse-width-s", "0.1"], {"excitation": Excitation(100.0, 0.01, 0.1)}, "--impulse-width-s"),
    ],
)
def test_the_command_line_refuses_with_the_library_s_check_and_words(tmp_path, capsys, options, change, option):
    """One rule, checked once: the command's message is the library's own, under the option of its parameter."""
    base = {"--delay-s": "0.0003", "--duration-s": "0.05"}
    given = dict(zip(options[::2], options[1::2]))
    argv = ["simulate", "--natural-frequency-hz", "1500", "--damping-ratio", "0.005", "--coupling-per-s2", "3e7"]
    for key, value in (base | given).items():
        argv += [key, value]
    argv += ["--out", str(tmp_path / "run.csv")]
    with pytest.raises(SystemExit) as stop:
        cli_main.main(argv)
    assert stop.value.code == 2
    with pytest.raises(InputError) as library:
        run(**change)
    err = capsys.readouterr().err
    assert f"argument {option}: {library.value}" in err
    assert not (tmp_path / "run.csv").exists()


def test_a_programming_error_is_not_reported_as_the_user_s(monkeypatch):
    """A ValueError that is not an InputError is a bug: it propagates (a traceback), it does not exit 2."""
    from squeal_delay.cli import stability

    def broken(args):
        raise ValueError("an internal invariant failed")

    monkeypatch.setattr(stability, "analyse", lambda *a, **k: broken(None))
    with pytest.raises(ValueError, match="internal invariant"):
        cli_main.main(
            [
                "stability",
                *"--natural-frequency-hz 1500 --damping-ratio 0.005 --coupling 3e7".split(),
                *"--tau-max-s 0.003".split(),
            ]
        )


def test_a_config_refusal_names_the_key_of_the_parameter():
    from squeal_delay.pipeline.specs import _build

    with pytest.raises(ConfigError) as caught:
        _build("mode", ModeParameters, natural_frequency_hz=1500.0, damping_ratio=-0.1, coupling_per_s2=3e7)
    assert caught.value.key == "mode.damping_ratio"
    assert "config key 'mode.damping_ratio'" in str(caught.value)
    with pytest.raises(ConfigError) as caught:  # a positional argument: the section is all that can be named
        _build("simulation.excitation", Excitation, 100.0, -1.0, 1e-4)
    assert caught.value.key == "simulation.excitation"
