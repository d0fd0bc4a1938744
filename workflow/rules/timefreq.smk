# Paper Sec. 5 (Figs 21-23): time-frequency analysis of the simulated disappearance run and of the measured
# (by default the stand-in) signal, and their comparison.


rule tf_metrics_simulation:
    input:
        RESULTS.simulations("disappearance.parquet"),
    output:
        RESULTS.tables("tf_metrics_simulation.json"),
    log:
        RESULTS.log("tf_metrics_simulation"),
    conda:
        CONDA_ENV
    params:
        specs=specs("timefreq", signal=None),
    script:
        "../scripts/tf_metrics.py"


rule tf_metrics_signal:
    input:
        SPECS.timefreq.signal.path,
    output:
        RESULTS.tables("tf_metrics_signal.json"),
    log:
        RESULTS.log("tf_metrics_signal"),
    conda:
        CONDA_ENV
    params:
        specs=specs("timefreq", signal=SPECS.timefreq.signal),
    script:
        "../scripts/tf_metrics.py"


rule tf_comparison:
    input:
        simulation=RESULTS.tables("tf_metrics_simulation.json"),
        signal=RESULTS.tables("tf_metrics_signal.json"),
    output:
        reported(RESULTS.tables("tf_comparison.csv"), "tf_comparison"),
        record=record(RESULTS.tables("tf_comparison.csv")),
    log:
        RESULTS.log("tf_comparison"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
    script:
        "../scripts/tf_comparison.py"


rule fig21:
    input:
        SPECS.timefreq.signal.path,
    output:
        **figure_outputs("fig21"),
    log:
        RESULTS.log("fig21"),
    conda:
        CONDA_ENV
    params:
        specs=specs(signal=SPECS.timefreq.signal),
    script:
        "../scripts/fig21.py"


rule fig22:
    input:
        signal=RESULTS.simulations("disappearance.parquet"),
        metrics=RESULTS.tables("tf_metrics_simulation.json"),
    output:
        **figure_outputs("fig22"),
    log:
        RESULTS.log("fig22"),
    conda:
        CONDA_ENV
    params:
        specs=specs(
            "timefreq", signal=None, label="simulated disappearance run (Fig. 20)"
        ),
    script:
        "../scripts/fig_timefreq.py"


use rule fig22 as fig23 with:
    input:
        signal=SPECS.timefreq.signal.path,
        metrics=RESULTS.tables("tf_metrics_signal.json"),
    output:
        **figure_outputs("fig23"),
    log:
        RESULTS.log("fig23"),
    params:
        specs=specs(
            "timefreq", signal=SPECS.timefreq.signal, label=SPECS.timefreq.signal.label
        ),
