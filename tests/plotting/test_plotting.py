"""The figures' module draws result data only: it imports no science module of the library."""

import ast
from pathlib import Path

import pytest

from squeal_delay.plotting.signals import plot_timefreq
from squeal_delay.plotting.simulation import plot_map
from squeal_delay.plotting.style import STYLE, save_figure


def test_plotting_imports_no_science_module():
    """Every figure module imports only the base io and its own style: the views draw what rules computed."""
    import squeal_delay.plotting as plotting

    imported = set()
    for path in Path(plotting.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("squeal_delay"):
                imported.add(node.module)
            elif isinstance(node, ast.Import):
                imported |= {a.name for a in node.names if a.name.startswith("squeal_delay")}
    assert len(list(Path(plotting.__file__).parent.glob("*.py"))) > 3  # the walk found the figure modules
    assert imported <= {"squeal_delay.errors", "squeal_delay.io", "squeal_delay.plotting.style"}, imported


@pytest.mark.slow
def test_the_spectrogram_has_no_stray_ridge_point_and_its_legend_and_colour_bar_are_readable():
    """The "stray ridge point near 1910 Hz" of Figs 22/23 was the legend's marker: its black label vanished on the
    dark spectrogram. The ridge of the bundled stand-in stays within the frequencies the signal is made of
    (1690 and 1730 Hz, data/test_signal/README.md) wherever it is drawn; the legend is framed, and a colour bar
    gives the power in dB."""
    import numpy as np

    from squeal_delay.pipeline.specs import default_specs
    from squeal_delay.signals.events import tf_metrics
    from squeal_delay.signals.timefreq import timefreq_view

    tf = default_specs().timefreq
    sig = tf.signal.read()
    m = tf_metrics(sig.values, sig.sampling_rate_hz, window_s=tf.metrics_window_s)
    metrics = dict(m.as_dict(), details=m.details)
    view = timefreq_view(sig.values, sig.sampling_rate_hz, metrics, tf.window_s, tf.hop_s, tf.detail_halfwidth_s)
    assert len(view.ridge_f_hz) > 50
    assert np.all((view.ridge_f_hz > 1680) & (view.ridge_f_hz < 1740))
    fig = plot_timefreq(view, metrics, "stand-in")
    spectrogram_axes = fig.axes[0]
    legend = spectrogram_axes.get_legend()
    assert legend.get_frame().get_visible() and legend.get_frame().get_facecolor()[:3] == (1.0, 1.0, 1.0)
    colour_bars = [ax for ax in fig.axes if ax.get_ylabel() == "power (dB re the loudest)"]
    assert len(colour_bars) == 1
    assert colour_bars[0].get_ylim() == (-60.0, 0.0)


def test_a_figure_saved_as_svg_keeps_its_text_searchable_and_its_ids_its_own(tmp_path):
    """SVG text stays text (the report's reader can search "delay τ (s)"); two files of one figure share no
    referenced id (clip path, marker); saving twice gives the same bytes, with no date."""
    import re

    import matplotlib.pyplot as plt

    def figure():
        with plt.rc_context(STYLE):
            fig, ax = plt.subplots()
            ax.plot([0.0, 0.001], [1.0, 2.0], label="direct method")
            ax.set_xlabel("delay τ (s)")
            ax.legend()
        return fig

    png, a, b = tmp_path / "f.png", tmp_path / "a.svg", tmp_path / "b.svg"
    save_figure(figure(), png, a)
    save_figure(figure(), b)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text_a = a.read_text()
    assert "delay τ (s)" in text_a and "direct method" in text_a

    def referenced(text):  # clip paths, markers, glyphs: what a page of several inline figures must not mix up
        return set(re.findall(r'(?:url\(#|href="#)([^")]+)', text))

    assert referenced(text_a) and not referenced(text_a) & referenced(b.read_text())
    first = a.read_bytes()
    save_figure(figure(), a)
    assert a.read_bytes() == first and b"<dc:date>" not in first


def test_every_curve_of_the_map_is_in_its_legend(tmp_path):
    """The map's red and blue crossing curves, its dashed k_n/2 curves, its dotted k_n line and its grey cells
    each have a legend entry (the issue found them unexplained)."""
    import numpy as np

    from squeal_delay.io import write_columns

    d, v = np.meshgrid(np.linspace(1e-4, 1e-3, 4), np.array([1e6, 1e7]))
    path = write_columns(
        tmp_path / "m.parquet",
        {
            "delay_s": d.ravel(),
            "parameter_value": v.ravel(),
            "status": np.array(["bounded", "unbounded", "not settled", "stable"] * 2),
            "amplitude_m": np.full(8, 1e-5),
        },
    )
    curves = [(1.0, 1, 0, np.array([2e-4, 3e-4])), (0.5, -1, 0, np.array([4e-4, 5e-4]))]
    fig = plot_map(path, "amplitude_m", "coupling", "log", 3e6, curves)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    for words in ("destabilizing", "(stabilizing)", "k_n/2", "configured mode's k_n", "unbounded", "not settled"):
        assert any(words in t for t in labels), (words, labels)


@pytest.mark.parametrize("layout", ["tight_layout", "constrained", None])
def test_a_saved_figure_is_what_matplotlib_saves_with_its_own_layout_pass(tmp_path, layout):
    """save_figure skips the layout pass of a layout already fixed: its PNG and SVG are, byte for byte, what
    matplotlib's savefig writes with that pass, for a figure laid out by tight_layout(), by the constrained engine,
    or not at all; and the figure is closed."""
    import matplotlib.pyplot as plt

    def figure():
        with plt.rc_context(STYLE):
            fig, (a, b) = plt.subplots(1, 2, layout="constrained" if layout == "constrained" else None)
            a.plot([0.0, 0.001], [1.0, 2.0], label="direct method")
            a.set_xlabel("delay τ (s)")
            mesh = b.pcolormesh([[0, 1], [2, 3]])
            fig.colorbar(mesh, ax=b, label="roots with Re s > 0")
            a.legend()
            if layout == "tight_layout":
                fig.tight_layout()
        return fig

    ours, theirs = tmp_path / "ours", tmp_path / "theirs"
    ours.mkdir(), theirs.mkdir()
    fig = figure()
    save_figure(fig, ours / "f.png", ours / "f.svg")
    assert not plt.fignum_exists(fig.number)
    fig = figure()
    for name, metadata in (("f.png", {"Software": None}), ("f.svg", {"Date": None, "Creator": None})):
        with plt.rc_context(STYLE | {"svg.hashsalt": f"squeal-delay:{name}"}):
            fig.savefig(theirs / name, metadata=metadata)
    plt.close(fig)
    for name in ("f.png", "f.svg"):
        assert (ours / name).read_bytes() == (theirs / name).read_bytes(), name
