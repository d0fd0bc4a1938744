# Paper Sec. 5 (Figs 21-23): time-frequency analysis of the simulated disappearance run and of the measured
# (by default the stand-in) signal, and their comparison.


rule tf_metrics_simulation:
    input:
        "results/simulations/disappearance.parquet",
    output:
        "results/tables/tf_metrics_simulation.json",
    log:
        "results/logs/tf_metrics_simulation.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("timefreq", signal=None),
    script:
        "../scripts/tf_metrics.py"


rule tf_metrics_signal:
    input:
        SPECS.timefreq.signal.path,
    output:
        "results/tables/tf_metrics_signal.json",
    log:
        "results/logs/tf_metrics_signal.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("timefreq", signal=SPECS.timefreq.signal),
    script:
        "../scripts/tf_metrics.py"


rule tf_comparison:
    input:
        simulation="results/tables/tf_metrics_simulation.json",
        signal="results/tables/tf_metrics_signal.json",
    output:
        reported("results/tables/tf_comparison.csv", "tf_comparison"),
    log:
        "results/logs/tf_comparison.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/tf_comparison.py"


rule fig21:
    input:
        SPECS.timefreq.signal.path,
    output:
        reported("results/figures/fig21.png", "fig21"),
        "results/figures/fig21.svg",
    log:
        "results/logs/fig21.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs(signal=SPECS.timefreq.signal),
    script:
        "../scripts/fig21.py"


rule fig22:
    input:
        signal="results/simulations/disappearance.parquet",
        metrics="results/tables/tf_metrics_simulation.json",
    output:
        reported("results/figures/fig22.png", "fig22"),
        "results/figures/fig22.svg",
    log:
        "results/logs/fig22.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs(
            "timefreq", signal=None, label="simulated disappearance run (Fig. 20)"
        ),
    script:
        "../scripts/fig_timefreq.py"


rule fig23:
    input:
        signal=SPECS.timefreq.signal.path,
        metrics="results/tables/tf_metrics_signal.json",
    output:
        reported("results/figures/fig23.png", "fig23"),
        "results/figures/fig23.svg",
    log:
        "results/logs/fig23.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs(
            "timefreq",
            signal=SPECS.timefreq.signal,
            label=SPECS.timefreq.signal.label,
        ),
    script:
        "../scripts/fig_timefreq.py"
