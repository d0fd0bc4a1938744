"""The settings of the pipeline's limit cycles of coupled models (config ``coupled.orbits``), apart from the
solver (:mod:`squeal_delay.orbits.coupled_studies`), so that the pipeline's specs stay quick to import."""

from __future__ import annotations

from dataclasses import dataclass

from squeal_delay.errors import InputError

__all__ = ["CoupledOrbitSpec"]


@dataclass(frozen=True)
class CoupledOrbitSpec:
    """The orbit branches' settings (config ``coupled.orbits``): where the delay range starts, as a share of the
    sheet's tau_max_s; the continuation's largest step (scaled arclength); the points of the waveform written."""

    first_delay_fraction: float = 0.01
    max_step: float = 0.05
    waveform_points: int = 256

    def __post_init__(self) -> None:
        if not 0 < self.first_delay_fraction < 1:
            raise InputError("first_delay_fraction must lie in (0, 1)", parameter="first_delay_fraction")
        if not 0 < self.max_step <= 0.5:
            raise InputError("max_step must lie in (0, 0.5]", parameter="max_step")
        if not 16 <= self.waveform_points <= 100_000:
            raise InputError("waveform_points must lie in 16 .. 100000", parameter="waveform_points")
