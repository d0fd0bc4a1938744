"""The one typed boundary between the pipeline's configuration and the library.

:func:`build_specs` turns a validated configuration (:func:`squeal_delay.pipeline.config.validate_config`), exactly
once, into frozen typed specs: the mode, the simulation settings and scenarios, the sweeps, charts, map,
time-frequency settings, the mode sheet and the campaign. Rules, rule scripts and the command line take these
specs; nothing else unpacks the configuration. The library's dataclasses take no defaults for configured
quantities: the schema is the only source of them.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from squeal_delay.errors import ConfigError, InputError
from squeal_delay.model.mode import PAPER_MODE, ModeArrays, ModeParameters

# The science modules, the config's validation (jsonschema) and YAML are imported when specs are built, not when a
# job unpickles the few specs it is given (each rule's job did, 0.1 s apiece)
if TYPE_CHECKING:
    from squeal_delay.campaign.noise_test import NoiseTestSpec
    from squeal_delay.orbits.coupled_spec import CoupledOrbitSpec
    from squeal_delay.simulation.coupled_maps import CoupledMapSpec
    from squeal_delay.simulation.coupled_studies import CoupledRunSpec
    from squeal_delay.simulation.inputs import ContactSeparation, DelaySchedule, Excitation
    from squeal_delay.simulation.maps import MapSpec
    from squeal_delay.stability.sensitivity import SweepSpec

__all__ = [
    "StabilitySpec",
    "OnsetSpec",
    "ChartSpec",
    "LinearRunsSpec",
    "ContactRunSpec",
    "PreloadSpec",
    "SimulationRun",
    "SimulationSpec",
    "RampScenario",
    "DisappearanceSpec",
    "SignalSpec",
    "TimeFreqSpec",
    "MapJobsSpec",
    "ModeSheetSpec",
    "CampaignSpec",
    "CoupledSpec",
    "PipelineSpecs",
    "build_specs",
    "load_specs",
    "default_specs",
    "CHARTS",
]


#: Stability charts: plane name -> swept parameter (the rows).
CHARTS = {"tau_coupling": "coupling", "tau_frequency": "natural_frequency"}


def _default(module: str, name: str):
    """A dataclass field whose default is ``module.name()``, imported only when a default is made."""
    return field(default_factory=lambda: getattr(importlib.import_module(module), name)())


@dataclass(frozen=True)
class StabilitySpec:
    """The direct method's delay range (Sec. 2.2, Table 1) and the spectral scan's size."""

    tau_max_s: float
    scan_points: int


@dataclass(frozen=True)
class OnsetSpec:
    """Fig. 14: the rightmost root followed over ``points`` delays from ``start_s`` to ``stop_s``."""

    start_s: float
    stop_s: float
    points: int


@dataclass(frozen=True)
class ChartSpec:
    """An exact stability chart: delays 0..tau_max_s against the values of ``axis`` (the swept parameter)."""

    plane: str
    axis: SweepSpec
    tau_max_s: float
    tau_points: int
    marked_delays_s: tuple[float, ...]


@dataclass(frozen=True)
class LinearRunsSpec:
    """The linear runs of Figs 12, 13 and the frequency table of Sec. 4.1."""

    duration_s: float
    unstable_delays_s: tuple[float, ...]
    stable_delays_s: tuple[float, ...]
    table_delays_s: tuple[float, ...]
    table_duration_s: float
    fit_window_s: float

    @property
    def unstable_runs(self) -> tuple[str, ...]:
        """The run names of ``unstable_delays_s`` (Fig. 12): ``unstable_1``, ``unstable_2``, ..."""
        return tuple(f"unstable_{i}" for i in range(1, len(self.unstable_delays_s) + 1))

    @property
    def stable_runs(self) -> tuple[str, ...]:
        """The run names of ``stable_delays_s`` (Fig. 13): ``stable_1``, ``stable_2``, ..."""
        return tuple(f"stable_{i}" for i in range(1, len(self.stable_delays_s) + 1))

    @property
    def runs(self) -> dict[str, float]:
        """Every linear run's delay (s) by its run name, the unstable runs first. The name, not the delay, makes
        the file name, so the delay reaches its run with all its digits."""
        names = self.unstable_runs + self.stable_runs
        return dict(zip(names, self.unstable_delays_s + self.stable_delays_s, strict=True))


@dataclass(frozen=True)
class ContactRunSpec:
    """The contact-separation run of Fig. 16."""

    delay_s: float
    contact: ContactSeparation
    duration_s: float


@dataclass(frozen=True)
class PreloadSpec:
    """Fig. 17: the amplitude over the preloads ``normal_forces_N``."""

    normal_forces_N: tuple[float, ...]
    duration_s: float
    settle_s: float


@dataclass(frozen=True)
class SimulationRun:
    """One stored run of Figs 12, 13 or 16: its run name (the file's name) and the values it is made with."""

    name: str
    delay_s: float
    duration_s: float
    contact: ContactSeparation | None


@dataclass(frozen=True)
class SimulationSpec:
    """Sec. 4.1, 4.2.1: the step, the history interpolation, the excitation and the runs."""

    dt_s: float
    history: str
    excitation: Excitation
    linear: LinearRunsSpec
    contact: ContactRunSpec
    preload: PreloadSpec

    def linear_run(self, name: str) -> SimulationRun:
        """The linear run named ``name`` (one of :attr:`LinearRunsSpec.runs`)."""
        return SimulationRun(name, self.linear.runs[name], self.linear.duration_s, None)

    @property
    def contact_run(self) -> SimulationRun:
        """The contact-separation run of Fig. 16."""
        return SimulationRun("contact", self.contact.delay_s, self.contact.duration_s, self.contact.contact)


@dataclass(frozen=True)
class RampScenario:
    """A run whose delay is held, then ramped (Sec. 4.2.2, Fig. 19), with contact separation."""

    schedule: DelaySchedule
    tau_initial_s: float
    ramp_rate_s_per_s: float
    excitation: Excitation
    duration_s: float

    @property
    def ramp_start_s(self) -> float:
        return self.schedule.times_s[1]

    def crossing_time_s(self, delay_s: float) -> float:
        """When the ramp passes ``delay_s`` (s), extrapolating the ramp if it does not reach it."""
        return self.ramp_start_s + (delay_s - self.tau_initial_s) / self.ramp_rate_s_per_s


@dataclass(frozen=True)
class DisappearanceSpec:
    """Sec. 4.2.2: the falling delay (Figs 19, 20), the reverse case, and how the fade is timed."""

    falling: RampScenario
    rising: RampScenario
    bounded_window_s: tuple[float, float]
    fade_thresholds_rel: tuple[float, ...]


@dataclass(frozen=True)
class SignalSpec:
    """The measured signal compared with the simulation (Sec. 5, Fig. 21)."""

    path: str
    column: str | None
    sampling_rate_hz: float | None
    label: str
    time_unit: str | None = None

    def read(self, min_duration_s: float = 0.0):
        """The signal, read and checked (:func:`squeal_delay.signals.measured.read_signal`)."""
        from squeal_delay.signals.measured import read_signal

        return read_signal(
            self.path, self.sampling_rate_hz, self.column, min_duration_s=min_duration_s, time_unit=self.time_unit
        )

    def checked_size(self, min_duration_s: float = 0.0, cache=None, salt: str = "") -> tuple[int, float]:
        """(samples, sampling rate in Hz) of the signal after :meth:`read`'s checks, which raise as there.

        With ``cache`` (a JSON file) a file already checked is not read again while its size, modification
        time and inode, these settings and ``salt`` (the library's content hash) are unchanged; the Snakefile
        uses it so that a dry run does not parse the recording each time."""
        import hashlib
        import json

        from squeal_delay.io import write_json

        key = None
        if cache is not None:
            try:
                st = Path(self.path).stat()
                ident = [str(Path(self.path).resolve()), st.st_size, st.st_mtime_ns, st.st_ino]
            except OSError:
                ident = None
            if ident is not None:
                settings = [ident, self.column, self.sampling_rate_hz, self.time_unit, min_duration_s, salt]
                key = hashlib.sha256(json.dumps(settings, default=repr).encode()).hexdigest()[:24]
                try:
                    known = json.loads(Path(cache).read_text())
                except (OSError, ValueError):
                    known = {}
                if isinstance(known, dict) and isinstance(known.get(key), list) and len(known[key]) == 2:
                    return int(known[key][0]), float(known[key][1])
        signal = self.read(min_duration_s)
        size = (len(signal.values), float(signal.sampling_rate_hz))
        if key is not None:
            try:
                Path(cache).parent.mkdir(parents=True, exist_ok=True)
                write_json(cache, {key: list(size)})  # the latest check only: the file stays small
            except OSError:
                pass  # a cache that cannot be written only costs the next call a read
        return size


@dataclass(frozen=True)
class TimeFreqSpec:
    """Sec. 5, Figs 21-23: spectrogram settings and the measured signal."""

    window_s: float
    hop_s: float
    metrics_window_s: float
    detail_halfwidth_s: float
    signal: SignalSpec


@dataclass(frozen=True)
class MapJobsSpec:
    """A propensity map and how it is split into jobs."""

    map: MapSpec
    contact: ContactSeparation
    excitation: Excitation
    shards: int
    threads_per_shard: int
    mem_mb_per_shard: int
    runtime_min_per_shard: int


@dataclass(frozen=True)
class OrbitsSpec:
    """The branches of periodic orbits (squeal_delay.orbits): in tau over [delay_from_s, delay_to_s], in k_n over
    [coupling_from, coupling_to] at ``delay_s``, with ``contact``; ``points`` orbits per branch, and
    ``check_points`` long simulations (at most ``check_duration_s``, step ``check_dt_s``) per bounded band."""

    delay_from_s: float
    delay_to_s: float
    coupling_from: float
    coupling_to: float
    points: int
    check_points: int
    check_duration_s: float
    check_dt_s: float
    delay_s: float
    contact: ContactSeparation


@dataclass(frozen=True)
class ModeSheetSpec:
    """The mode sheet and how each of its modes is analysed."""

    path: str
    tau_max_periods: float
    chart_tau_points: int
    chart_coupling_points: int
    chart_coupling_factor: float


@dataclass(frozen=True)
class CampaignSpec:
    """A test campaign: the recording sheet (None: the bundled stand-in), the detection threshold (None:
    relative) and each recording job's resources."""

    sheet: str | None
    threshold: float | None
    threads_per_job: int
    mem_mb_per_job: int
    runtime_min_per_job: int
    noise: NoiseTestSpec = _default("squeal_delay.campaign.noise_test", "NoiseTestSpec")


@dataclass(frozen=True)
class CoupledSpec:
    """The coupled models' analysis: the models sheet and the resolution of each model's pictures."""

    sheet: str
    chart_friction_points: int
    chart_delay_points: int
    cea_friction_points: int
    cea_delay_friction_points: int
    cea_roots: int
    runs: CoupledRunSpec = _default("squeal_delay.simulation.coupled_studies", "CoupledRunSpec")
    maps: CoupledMapSpec = _default("squeal_delay.simulation.coupled_maps", "CoupledMapSpec")
    orbits: CoupledOrbitSpec = _default("squeal_delay.orbits.coupled_spec", "CoupledOrbitSpec")


@dataclass(frozen=True)
class PipelineSpecs:
    """Everything the pipeline is configured to do, typed; ``config`` is the validated configuration."""

    mode: ModeParameters
    stability: StabilitySpec
    sweeps: dict
    onset: OnsetSpec
    charts: dict
    simulation: SimulationSpec
    disappearance: DisappearanceSpec
    timefreq: TimeFreqSpec
    maps: MapJobsSpec
    orbits: OrbitsSpec
    mode_sheet: ModeSheetSpec
    campaign: CampaignSpec
    coupled: CoupledSpec
    paper_table1: str
    paper_rekasius_pairs: str
    report_title: str
    config: dict

    @property
    def is_paper_mode(self) -> bool:
        """Whether the configured mode is the paper's example mode of Sec. 3.1."""
        return self.mode == PAPER_MODE


def _build(key: str, factory, *args, **kwargs):
    """Call a constructor, turning the library's InputError into a ConfigError naming the config key: ``key``'s
    own key for the parameter the library blames, where ``key`` is a section given that parameter by name (a
    ModeParameters refusing ``damping_ratio`` under ``mode`` blames ``mode.damping_ratio``), else ``key``."""
    try:
        return factory(*args, **kwargs)
    except InputError as err:
        blamed = f"{key}.{err.parameter}" if err.parameter in kwargs else key
        raise ConfigError(blamed, str(err)) from None


def _ramp(key: str, r: dict, excitation: Excitation, start_s: float) -> RampScenario:
    from squeal_delay.simulation.inputs import DelaySchedule, Excitation

    schedule = _build(
        key, DelaySchedule.ramp, r["tau_initial_s"], r["ramp_start_s"], r["ramp_rate_s_per_s"], r["tau_final_s"]
    )
    return RampScenario(
        schedule=schedule,
        tau_initial_s=r["tau_initial_s"],
        ramp_rate_s_per_s=r["ramp_rate_s_per_s"],
        excitation=_build(key, Excitation, excitation.amplitude_m_s2, start_s, excitation.width_s, excitation.shape),
        duration_s=r["duration_s"],
    )


def build_specs(config: dict) -> PipelineSpecs:
    """Validate ``config`` (see :func:`validate_config`) and turn it into :class:`PipelineSpecs`."""
    from squeal_delay.orbits.coupled_spec import CoupledOrbitSpec
    from squeal_delay.pipeline.config import validate_config
    from squeal_delay.simulation.coupled_maps import CoupledMapSpec
    from squeal_delay.simulation.coupled_studies import CoupledRunSpec
    from squeal_delay.simulation.inputs import ContactSeparation, Excitation, check_resolved
    from squeal_delay.simulation.maps import MapSpec, map_axes
    from squeal_delay.stability.sensitivity import SweepSpec

    c = validate_config(config)
    mode = _build("mode", ModeParameters, **c["mode"])
    sweeps = {name: _build(f"sweeps.{name}", SweepSpec, parameter=name, **s) for name, s in c["sweeps"].items()}
    ch = c["charts"]
    charts = {
        plane: ChartSpec(
            plane=plane,
            axis=_build(
                f"sweeps.{parameter}",
                SweepSpec,
                parameter,
                c["sweeps"][parameter]["start"],
                c["sweeps"][parameter]["stop"],
                ch["parameter_points"],
                c["sweeps"][parameter]["spacing"],
            ),
            tau_max_s=ch["tau_max_s"],
            tau_points=ch["tau_points"],
            marked_delays_s=tuple(ch["marked_delays_s"]),
        )
        for plane, parameter in CHARTS.items()
    }
    s = c["simulation"]
    e = s["excitation"]
    excitation = _build("simulation.excitation", Excitation, e["amplitude_m_s2"], e["start_s"], e["width_s"], "rect")
    ct = s["contact"]
    contact = _build(
        "simulation.contact", ContactSeparation, ct["normal_force_N"], ct["friction_coefficient"], ct["modal_mass_kg"]
    )
    lin = s["linear"]
    table = lin["table_delays_s"]
    pre = s["preload"]
    simulation = SimulationSpec(
        dt_s=s["dt_s"],
        history=s["history"],
        excitation=excitation,
        linear=LinearRunsSpec(
            duration_s=lin["duration_s"],
            unstable_delays_s=tuple(lin["unstable_delays_s"]),
            stable_delays_s=tuple(lin["stable_delays_s"]),
            table_delays_s=tuple(float(v) for v in np.linspace(table["start"], table["stop"], table["points"])),
            table_duration_s=lin["table_duration_s"],
            fit_window_s=lin["fit_window_s"],
        ),
        contact=ContactRunSpec(delay_s=ct["delay_s"], contact=contact, duration_s=ct["duration_s"]),
        preload=PreloadSpec(
            normal_forces_N=tuple(float(v) for v in np.linspace(pre["start_N"], pre["stop_N"], pre["points"])),
            duration_s=pre["duration_s"],
            settle_s=pre["settle_s"],
        ),
    )
    d = c["disappearance"]
    disappearance = DisappearanceSpec(
        falling=_ramp("disappearance", d, excitation, d["excitation_start_s"]),
        rising=_ramp("disappearance.rising", d["rising"], excitation, d["excitation_start_s"]),
        bounded_window_s=tuple(d["bounded_window_s"]),
        fade_thresholds_rel=tuple(d["fade_thresholds_rel"]),
    )
    tf = c["timefreq"]
    sig = tf["signal"]
    timefreq = TimeFreqSpec(
        window_s=tf["window_s"],
        hop_s=tf["hop_s"],
        metrics_window_s=tf["metrics_window_s"],
        detail_halfwidth_s=tf["detail_halfwidth_s"],
        signal=SignalSpec(sig["path"], sig["column"], sig["sampling_rate_hz"], sig["label"], sig["time_unit"]),
    )
    m = c["maps"]
    map_keys = [k for k in MapSpec.__dataclass_fields__ if k != "dt_s"]
    maps = MapJobsSpec(
        map=_build("maps", MapSpec, **{k: m[k] for k in map_keys}, dt_s=s["dt_s"]),
        contact=contact,
        excitation=excitation,
        shards=m["shards"],
        threads_per_shard=m["threads_per_shard"],
        mem_mb_per_shard=m["mem_mb_per_shard"],
        runtime_min_per_shard=m["runtime_min_per_shard"],
    )
    # the step must resolve the configured mode, and every row of a coupling map
    _build("simulation.dt_s", check_resolved, ModeArrays.of(mode), s["dt_s"])
    if maps.map.parameter == "coupling":
        values, _ = map_axes(maps.map)
        rows = ModeArrays.of(mode).with_coupling(values)
        _build("maps.stop", check_resolved, rows, s["dt_s"])
    from squeal_delay.orbits.points import check_delay_periods

    # the orbit solver's reach (after the step's check: a mode the step cannot resolve is the first problem)
    for key, delay in (("orbits.delay_to_s", c["orbits"]["delay_to_s"]), ("simulation.contact.delay_s", ct["delay_s"])):
        _build(key, check_delay_periods, delay, mode.natural_frequency_hz)
    ms = c["modes"]
    mode_sheet = ModeSheetSpec(path=c["mode_sheet"], **ms)
    return PipelineSpecs(
        mode=mode,
        stability=StabilitySpec(**c["stability"]),
        sweeps=sweeps,
        onset=OnsetSpec(**c["onset_vs_delay"]),
        charts=charts,
        simulation=simulation,
        disappearance=disappearance,
        timefreq=timefreq,
        maps=maps,
        orbits=OrbitsSpec(**c["orbits"], delay_s=ct["delay_s"], contact=contact),
        mode_sheet=mode_sheet,
        campaign=CampaignSpec(
            **(c["campaign"] | {"noise": _build("campaign.noise", _noise_test, **c["campaign"]["noise"])})
        ),
        coupled=CoupledSpec(
            **(
                c["coupled"]
                | {
                    "runs": _build("coupled.runs", CoupledRunSpec, **c["coupled"]["runs"]),
                    "maps": _build("coupled.maps", CoupledMapSpec, **c["coupled"]["maps"]),
                    "orbits": _build("coupled.orbits", CoupledOrbitSpec, **c["coupled"]["orbits"]),
                }
            )  # fmt: skip
        ),
        paper_table1=c["paper"]["table1"],
        paper_rekasius_pairs=c["paper"]["rekasius_pairs"],
        report_title=c["report"]["title"],
        config=c,
    )


def _noise_test(**noise) -> NoiseTestSpec:
    from squeal_delay.campaign.noise_test import NoiseTestSpec

    for name in ("band_hz", "pressure_bins", "speed_bins", "temperature_bins"):
        if noise.get(name) is not None:
            noise[name] = tuple(float(v) for v in noise[name])
    spec = NoiseTestSpec(**noise)
    spec.criteria("corner")  # the threshold, the band and the window, checked
    return spec


def load_specs(*paths) -> PipelineSpecs:
    """Specs from YAML config files, later files overriding earlier ones key by key (as ``--configfile``)."""
    from squeal_delay.yamlfile import read_config_file

    merged: dict = {}
    for path in paths:
        _merge(merged, read_config_file(path))
    return build_specs(merged)


def _merge(base: dict, update: dict) -> None:
    for k, v in update.items():
        if isinstance(v, dict) and isinstance(base.get(k), dict):
            _merge(base[k], v)
        else:
            base[k] = v


def default_specs() -> PipelineSpecs:
    """The specs of the schema's defaults (the paper's set-up)."""
    return build_specs({})
