# Parameterized notebooks (papermill) and the one-page HTML report.

# The notebooks that go beyond the paper, after its sections in the report.
REPORT_EXTENSIONS = ["modes", "campaign", "maps", "orbits"]


rule notebook_scorecard:
    input:
        notebook="notebooks/scorecard.ipynb",
        scorecard_csv="results/tables/scorecard.csv",
    output:
        "results/notebooks/scorecard.ipynb",
    log:
        "results/logs/notebook_scorecard.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=lambda wildcards, input: notebook_parameters(wildcards, input)
        | {"is_paper_mode": SPECS.is_paper_mode},
    script:
        "../scripts/run_notebook.py"


rule notebook_stability:
    input:
        notebook="notebooks/stability.ipynb",
        table_csv="results/tables/table1_stability.csv",
        table_json="results/tables/table1_stability.json",
        vs_paper_csv="results/tables/table1_vs_paper.csv",
        pairs_csv="results/tables/rekasius_pairs_vs_paper.csv",
        scan_csv="results/tables/stability_scan.csv",
        figure_svg="results/figures/fig_unstable_count.svg",
    output:
        "results/notebooks/stability.ipynb",
    log:
        "results/logs/notebook_stability.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=lambda wildcards, input: notebook_parameters(wildcards, input)
        | {"is_paper_mode": SPECS.is_paper_mode},
    script:
        "../scripts/run_notebook.py"


rule notebook_sensitivity:
    input:
        notebook="notebooks/sensitivity.ipynb",
        sweeps=expand("results/sweeps/min_delay_vs_{parameter}.json", parameter=SWEEPS),
        onset="results/sweeps/onset_frequency_vs_delay.json",
        charts=expand("results/charts/chart_{plane}.json", plane=CHARTS),
        figures=list(
            figures(
                "fig07",
                "fig08",
                "fig09",
                "fig10",
                "fig14",
                "chart_tau_coupling",
                "chart_tau_frequency",
            ).values()
        ),
    output:
        "results/notebooks/sensitivity.ipynb",
    log:
        "results/logs/notebook_sensitivity.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=lambda wildcards, input: {
            "sweep_json": dict(zip(SWEEPS, input.sweeps)),
            "onset_json": input.onset,
            "chart_json": dict(zip(CHARTS, input.charts)),
            "figures": {Path(f).stem: f for f in input.figures},
        },
    script:
        "../scripts/run_notebook.py"


rule notebook_modes:
    input:
        notebook="notebooks/modes.ipynb",
        propensity_csv="results/modes/propensity.csv",
        figures=["results/modes/propensity.svg"],
    output:
        "results/notebooks/modes.ipynb",
    log:
        "results/logs/notebook_modes.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=lambda wildcards, input: notebook_parameters(wildcards, input)
        | {"sheet_path": SPECS.mode_sheet.path},
    script:
        "../scripts/run_notebook.py"


rule notebook_campaign:
    input:
        notebook="notebooks/campaign.ipynb",
        events_csv="results/recordings/events.csv",
        figures=[
            "results/figures/fig_campaign.svg",
            "results/figures/fig_campaign_drops.svg",
        ],
    output:
        "results/notebooks/campaign.ipynb",
    log:
        "results/logs/notebook_campaign.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=lambda wildcards, input: notebook_parameters(wildcards, input)
        | {
            "sheet_path": SPECS.campaign.sheet or "(the bundled stand-in campaign)",
            "recordings": len(RECORDINGS),
        },
    script:
        "../scripts/run_notebook.py"


rule notebook_simulation:
    input:
        notebook="notebooks/simulation.ipynb",
        summary_json="results/tables/simulation_summary.json",
        sim_vs_roots_csv="results/tables/sim_vs_roots.csv",
        amplitude_csv="results/tables/amplitude_vs_preload.csv",
        figures=list(figures("fig12", "fig13", "fig14", "fig16", "fig17").values()),
    output:
        "results/notebooks/simulation.ipynb",
    log:
        "results/logs/notebook_simulation.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=notebook_parameters,
    script:
        "../scripts/run_notebook.py"


rule notebook_disappearance:
    input:
        notebook="notebooks/disappearance.ipynb",
        prediction_json="results/tables/disappearance_prediction.json",
        prediction_csv="results/tables/disappearance_prediction.csv",
        figures=list(figures("fig19", "fig20", "fig_delay_rising").values()),
    output:
        "results/notebooks/disappearance.ipynb",
    log:
        "results/logs/notebook_disappearance.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=notebook_parameters,
    script:
        "../scripts/run_notebook.py"


rule notebook_timefrequency:
    input:
        notebook="notebooks/timefrequency.ipynb",
        comparison_csv="results/tables/tf_comparison.csv",
        metrics_simulation_json="results/tables/tf_metrics_simulation.json",
        metrics_signal_json="results/tables/tf_metrics_signal.json",
        figures=list(figures("fig21", "fig22", "fig23").values()),
    output:
        "results/notebooks/timefrequency.ipynb",
    log:
        "results/logs/notebook_timefrequency.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=lambda wildcards, input: notebook_parameters(wildcards, input)
        | {"signal_label": SPECS.timefreq.signal.label},
    script:
        "../scripts/run_notebook.py"


rule notebook_maps:
    input:
        notebook="notebooks/maps.ipynb",
        summary_json="results/maps/propensity_map.json",
        figures=list(figures("map_amplitude", "map_frequency").values()),
    output:
        "results/notebooks/maps.ipynb",
    log:
        "results/logs/notebook_maps.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=notebook_parameters,
    script:
        "../scripts/run_notebook.py"


rule notebook_orbits:
    input:
        notebook="notebooks/orbits.ipynb",
        edges_csv="results/tables/orbit_band_edges.csv",
        delay_json="results/orbits/branch_delay.json",
        checks_delay_csv="results/orbits/checks_delay.csv",
        checks_coupling_csv="results/orbits/checks_coupling.csv",
        map_json="results/maps/orbit_vs_simulation.json",
        map_edges_json="results/maps/band_edges_vs_simulation.json",
        figures=list(
            figures("fig_orbit_delay", "fig_orbit_coupling", "fig_map_orbits").values()
        ),
    output:
        "results/notebooks/orbits.ipynb",
    log:
        "results/logs/notebook_orbits.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=notebook_parameters,
    script:
        "../scripts/run_notebook.py"


rule report:
    input:
        notebooks=expand(
            "results/notebooks/{name}.ipynb",
            name=[
                "scorecard",
                "stability",
                "sensitivity",
                "simulation",
                "disappearance",
                "timefrequency",
                *REPORT_EXTENSIONS,
            ],
        ),
    output:
        "results/report/report.html",
    log:
        "results/logs/report.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs(
            "mode", "simulation", "mode_sheet", is_paper_mode=SPECS.is_paper_mode
        ),
        title=SPECS.report_title,
        config=SPECS.config,
        extensions=REPORT_EXTENSIONS,
    script:
        "../scripts/report.py"
