"""Generate the bundled stand-in for the paper's measured squeal signal (Fig. 21): test_signal.csv + .json.

A closed-form amplitude- and frequency-modulated burst (squeal_delay.signals.measured.burst_signal), not a run of the
delay model. Run from the project root:  python data/test_signal/make_test_signal.py [OUT_DIR]
tests/test_signals.py checks that this reproduces the committed files byte for byte.
"""

import sys
from pathlib import Path

from squeal_delay.io import write_columns, write_json
from squeal_delay.signals.measured import BurstSpec, burst_signal

#: One stroke (1 s) of a 0.5 Hz reciprocating test; the burst and its sensor noise as in data/test_signal/README.md.
SPEC = BurstSpec(
    sampling_rate_hz=25600.0,
    duration_s=1.0,
    t_bounded_s=0.35,
    t_fade_s=0.65,
    growth_1_s=60.0,
    decay_1_s=25.0,
    f_grow_hz=1730.0,
    f_bounded_hz=1690.0,
    drop_time_s=0.002,
    amplitude=20.0,
    harmonic=0.12,
    offset=0.05,
    snr_db=30.0,
    reciprocating_hz=0.5,
    seed=20080516,
)


def main(out_dir: Path) -> None:
    data = burst_signal(SPEC)
    columns = {
        "t_s": data["t_s"],
        "accel_m_s2": data["value"],
        "true_envelope_m_s2": data["true_envelope"],
        "true_freq_hz": data["true_freq_hz"],
    }
    write_columns(out_dir / "test_signal.csv", columns)
    write_json(
        out_dir / "test_signal.json",
        {
            "what": "stand-in for the measured squeal signal of Chen et al. (2008), Fig. 21; NOT a measurement",
            "test": {"reciprocating_frequency_hz": 0.5, "displacement_amplitude_m": 0.002, "normal_force_N": 200.0},
            "sampling_rate_hz": SPEC.sampling_rate_hz,
            "units": {"t_s": "s", "accel_m_s2": "m/s^2", "true_envelope_m_s2": "m/s^2", "true_freq_hz": "Hz"},
            "generator": "data/test_signal/make_test_signal.py (squeal_delay.signals.measured.burst_signal)",
            "spec": SPEC.as_dict(),
            "truth": SPEC.truth(),
        },
    )


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent)
