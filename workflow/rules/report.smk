# Parameterized notebooks (papermill) and the one-page HTML report.


rule notebook_stability:
    input:
        notebook="notebooks/stability.ipynb",
        table="results/tables/table1_stability.csv",
        vs_paper="results/tables/table1_vs_paper.csv",
        pairs="results/tables/rekasius_pairs_vs_paper.csv",
        scan="results/tables/stability_scan.csv",
        figure="results/figures/fig_unstable_count.png",
    output:
        "results/notebooks/stability.ipynb",
    log:
        "results/logs/notebook_stability.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=lambda wildcards, input: {
            "table_csv": input.table,
            "vs_paper_csv": input.vs_paper,
            "pairs_csv": input.pairs,
            "scan_csv": input.scan,
            "figure_png": input.figure,
            "natural_frequency_hz": config["mode"]["natural_frequency_hz"],
            "damping_ratio": config["mode"]["damping_ratio"],
            "coupling_per_s2": config["mode"]["coupling_per_s2"],
            "tau_max_s": config["stability"]["tau_max_s"],
        },
    script:
        "../scripts/run_notebook.py"


rule notebook_sensitivity:
    input:
        notebook="notebooks/sensitivity.ipynb",
        sweeps=expand("results/sweeps/min_delay_vs_{parameter}.json", parameter=SWEEPS),
        onset="results/sweeps/onset_frequency_vs_delay.json",
        charts=expand("results/charts/chart_{plane}.json", plane=CHARTS),
        figures=expand(
            "results/figures/{name}.png",
            name=[
                "fig07",
                "fig08",
                "fig09",
                "fig10",
                "fig14",
                "chart_tau_coupling",
                "chart_tau_frequency",
            ],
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


rule notebook_simulation:
    input:
        notebook="notebooks/simulation.ipynb",
        summary="results/tables/simulation_summary.json",
        sim_vs_roots="results/tables/sim_vs_roots.csv",
        amplitudes="results/tables/amplitude_vs_preload.csv",
        figures=expand(
            "results/figures/{name}.png",
            name=["fig12", "fig13", "fig14", "fig16", "fig17"],
        ),
    output:
        "results/notebooks/simulation.ipynb",
    log:
        "results/logs/notebook_simulation.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=lambda wildcards, input: {
            "summary_json": input.summary,
            "sim_vs_roots_csv": input.sim_vs_roots,
            "amplitude_csv": input.amplitudes,
            "figures": {Path(f).stem: f for f in input.figures},
        },
    script:
        "../scripts/run_notebook.py"


rule notebook_timefrequency:
    input:
        notebook="notebooks/timefrequency.ipynb",
        prediction_json="results/tables/disappearance_prediction.json",
        prediction_csv="results/tables/disappearance_prediction.csv",
        comparison="results/tables/tf_comparison.csv",
        msim="results/tables/tf_metrics_simulation.json",
        msig="results/tables/tf_metrics_signal.json",
        figures=expand(
            "results/figures/{name}.png",
            name=["fig19", "fig20", "fig_delay_rising", "fig21", "fig22", "fig23"],
        ),
    output:
        "results/notebooks/timefrequency.ipynb",
    log:
        "results/logs/notebook_timefrequency.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=lambda wildcards, input: {
            "prediction_json": input.prediction_json,
            "prediction_csv": input.prediction_csv,
            "comparison_csv": input.comparison,
            "metrics_simulation_json": input.msim,
            "metrics_signal_json": input.msig,
            "signal_label": config["timefreq"]["signal"]["label"],
            "figures": {Path(f).stem: f for f in input.figures},
        },
    script:
        "../scripts/run_notebook.py"


rule notebook_maps:
    input:
        notebook="notebooks/maps.ipynb",
        summary="results/maps/propensity_map.json",
        figures=expand(
            "results/figures/{name}.png", name=["map_amplitude", "map_frequency"]
        ),
    output:
        "results/notebooks/maps.ipynb",
    log:
        "results/logs/notebook_maps.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=lambda wildcards, input: {
            "summary_json": input.summary,
            "figures": {Path(f).stem: f for f in input.figures},
        },
    script:
        "../scripts/run_notebook.py"


rule notebook_scorecard:
    input:
        notebook="notebooks/scorecard.ipynb",
        scorecard="results/tables/scorecard.csv",
    output:
        "results/notebooks/scorecard.ipynb",
    log:
        "results/logs/notebook_scorecard.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameters=lambda wildcards, input: {"scorecard_csv": input.scorecard},
    script:
        "../scripts/run_notebook.py"


rule report:
    input:
        notebooks=[
            "results/notebooks/scorecard.ipynb",
            "results/notebooks/stability.ipynb",
            "results/notebooks/sensitivity.ipynb",
            "results/notebooks/simulation.ipynb",
            "results/notebooks/timefrequency.ipynb",
            "results/notebooks/maps.ipynb",
        ],
    output:
        "results/report/report.html",
    log:
        "results/logs/report.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        title=config["report"]["title"],
        config=config,
    script:
        "../scripts/report.py"
