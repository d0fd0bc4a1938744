"""``sweep``, ``chart`` and ``map``: the pipeline's files (and with ``--figures`` its figures) without Snakemake,
the config merged as Snakemake merges it and the paths taken from the results layout.
"""

from __future__ import annotations

import os
from pathlib import Path

from squeal_delay.cli.options import ProgressBar, steps_bar
from squeal_delay.errors import ConfigError, InputError, UsageError
from squeal_delay.pipeline.layout import ResultsLayout


def pipeline_specs(args, option: str = "--configfile"):
    """The specs the pipeline would use, merged as Snakemake merges them: the schema's complete defaults (the
    paper's set-up), then config/config.yaml of the current folder if there is one (the Snakefile's configfile),
    then each --configfile, key by key. Returns the specs and the files read."""
    import copy

    from squeal_delay.pipeline.specs import _merge, build_specs, default_specs
    from squeal_delay.yamlfile import read_config_file

    files = (["config/config.yaml"] if Path("config/config.yaml").is_file() else []) + list(args.configfile or [])
    merged = copy.deepcopy(default_specs().config)
    for f in files:
        try:
            update = read_config_file(f)
        except ConfigError as err:
            raise UsageError(option, str(err)) from None
        _merge(merged, update)
    return build_specs(merged), files


def run_check_config(args) -> str:
    """check-config: the config files read and checked as the pipeline reads them (a mistake is an error naming
    the file or key, exit 2)."""
    from squeal_delay.model.sheet import read_model_sheet
    from squeal_delay.stability.modesheet import read_mode_sheet

    try:
        specs, files = pipeline_specs(args, "FILE")
    except ConfigError as err:
        raise UsageError("FILE", str(err)) from None
    # the sheets the config names, as the workflow reads them when it starts (every model file of the models sheet)
    for key, read, path in (
        ("mode_sheet", read_mode_sheet, specs.mode_sheet.path),
        ("coupled.sheet", read_model_sheet, specs.coupled.sheet),
        ("campaign.sheet", _check_recordings, specs),
    ):
        try:
            read(path)
        except InputError as err:
            raise UsageError("FILE", f"config key '{key}': {err}") from None
    sheets = "mode, models and recording sheets" if specs.campaign.sheet else "mode and models sheets"
    return f"valid: {' + '.join(files)} (merged over the schema's defaults), with its {sheets}\n"


def _check_recordings(specs) -> None:
    """The recording sheet as the workflow checks it when it starts: every file there, its header readable, and
    of a sound-pressure recording its trigger, condition channels and calibration (nothing for the stand-in)."""
    from squeal_delay.campaign.noise_test import open_noise_record
    from squeal_delay.campaign.recordings import read_recording_sheet
    from squeal_delay.io import input_file_problem
    from squeal_delay.signals.readers import probe_recording
    from squeal_delay.stability.modesheet import read_mode_sheet

    if specs.campaign.sheet is None:
        return
    sheet = specs.campaign.sheet
    for r in read_recording_sheet(sheet, mode_names=read_mode_sheet(specs.mode_sheet.path).names):
        problem = input_file_problem(r.path)
        if problem is not None:
            raise InputError(f"{sheet}: recording {r.name!r}: {r.path}: {problem}")
        try:
            probe_recording(r.path, r.channel)
        except InputError as err:
            raise InputError(f"{sheet}: recording {r.name!r}: {err}") from None
        if r.quantity == "sound_pressure":
            try:
                open_noise_record(r)
            except InputError as err:  # it names the recording and the column
                raise InputError(f"{sheet}: {err}") from None


def results_dir(option: str, path: str) -> Path:
    if not path.strip():
        raise UsageError(option, "must name a folder, got an empty string")
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise UsageError(option, f"{path!r} is a file, not a folder")
    probe = out
    while not probe.exists():
        probe = probe.parent
    if not os.access(probe.resolve(), os.W_OK) or probe.resolve().parts[1:2] in (("proc",), ("sys",), ("dev",)):
        raise UsageError(option, f"cannot write under {path!r}")
    return out


def run_pipeline_step(args) -> str:
    """sweep, chart, map: the pipeline's files for the configured sweeps, charts or map, without Snakemake."""
    specs, files = pipeline_specs(args)
    root = results_dir("--results-dir", args.results_dir)
    configured = {"sweep": specs.sweeps, "chart": specs.charts}.get(args.command)
    names = list(getattr(args, "names", None) or (configured or {}))
    if configured is not None:
        unknown = [n for n in names if n not in configured]
        if unknown:
            allowed = ", ".join(configured) or "none"
            raise UsageError(
                "PARAMETER" if args.command == "sweep" else "PLANE",
                f"{unknown[0]!r} is not one of the config's {args.command}s ({allowed})",
            )
    written: list[Path] = []
    layout = ResultsLayout(str(root))
    source = " + ".join(files) or "the schema's defaults"
    if configured is not None and not names:
        return f"nothing to do: the config has no {args.command}s (config: {source})\n"
    if args.command == "sweep":
        from squeal_delay.stability.sensitivity import write_sweep

        for n in steps_bar(names, "sweeps"):
            paths = [Path(p) for p in layout.sweep(n).values()]
            write_sweep(specs.sweeps[n], specs.mode, *paths)
            written += paths
    elif args.command == "chart":
        from squeal_delay.stability.sensitivity import chart_from_spec, write_chart

        for n in steps_bar(names, "charts"):
            paths = [Path(p) for p in layout.chart(n).values()]
            write_chart(chart_from_spec(specs.mode, specs.charts[n]), *paths)
            written += paths
    else:
        from squeal_delay.io import write_columns, write_json
        from squeal_delay.simulation.maps import map_summary, propensity_map

        jobs = specs.maps
        bar = ProgressBar("map", "s simulated")
        try:
            columns = propensity_map(jobs.map, specs.mode, jobs.contact, jobs.excitation, progress=bar)
        finally:
            bar.close()
        paths = [Path(p) for p in layout.propensity_map().values()]
        write_columns(paths[0], columns)
        write_json(paths[1], map_summary(columns))
        written += paths
    if args.figures:
        written += draw_figures(args.command, names, specs, root)
    return "".join(f"wrote {p}\n" for p in written) + f"(config: {source})\n"


#: The figures the pipeline draws from each sweep: (rule name, kind of plot_sweep).
SWEEP_FIGURES = {
    "natural_frequency": (("fig07", "min_delay"), ("fig08", "onset_frequency")),
    "damping_ratio": (("fig09", "min_delay"),),
    "coupling": (("fig10", "min_delay"),),
}


def draw_figures(command: str, names, specs, root: Path) -> list[Path]:
    """The figures of the pipeline's figure rules for what ``command`` wrote under ``root`` (same functions, same
    inputs: the same bytes), as PNG and SVG under ``root``/figures."""
    from squeal_delay.plotting.simulation import plot_map
    from squeal_delay.plotting.stability import plot_chart, plot_sweep
    from squeal_delay.plotting.style import save_figure

    layout = ResultsLayout(str(root))
    out: list[Path] = []

    def save(fig, name):
        paths = [Path(p) for p in layout.figure(name).values()]
        save_figure(fig, *paths)
        out.extend(paths)

    if command == "sweep":
        for n in names:
            data = list(layout.sweep(n).values())
            for name, kind in SWEEP_FIGURES.get(n, ()):
                save(plot_sweep(*data, kind), name)
    elif command == "chart":
        for n in names:
            save(plot_chart(*layout.chart(n).values()), f"chart_{n}")
    else:
        from squeal_delay.simulation.maps import map_crossing_curves

        spec, mode = specs.maps.map, specs.mode
        curves = map_crossing_curves(spec, mode)
        table = layout.propensity_map()["table"]
        for quantity, name in (("amplitude_m", "map_amplitude"), ("freq_hz", "map_frequency")):
            save(plot_map(table, quantity, spec.parameter, spec.spacing, mode.coupling_per_s2, curves), name)
    return out
