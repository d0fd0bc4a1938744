# Paper Sec. 3.2-3.4 and 4.1: sweeps of the minimum destabilizing delay (Figs 7-10), the rightmost
# root over the delay (Fig 14), and the exact two-parameter stability charts.


wildcard_constraints:
    parameter="|".join(SWEEPS),
    plane="|".join(CHARTS),


rule sweep:
    output:
        **RESULTS.sweep("{parameter}"),
        record=record(RESULTS.sweep("{parameter}")["csv"]),
    log:
        RESULTS.log("sweep_{parameter}"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs("mode", sweep=SPECS.sweeps[wildcards.parameter]),
    script:
        "../scripts/sweep.py"


rule onset_frequency_vs_delay:
    output:
        csv=RESULTS.sweeps("onset_frequency_vs_delay.csv"),
        json=RESULTS.sweeps("onset_frequency_vs_delay.json"),
        record=record(RESULTS.sweeps("onset_frequency_vs_delay.csv")),
    log:
        RESULTS.log("onset_frequency_vs_delay"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "onset"),
    script:
        "../scripts/onset_frequency_vs_delay.py"


rule stability_chart:
    output:
        **RESULTS.chart("{plane}"),
    log:
        RESULTS.log("stability_chart_{plane}"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs("mode", chart=SPECS.charts[wildcards.plane]),
    script:
        "../scripts/stability_chart.py"


rule fig07:
    input:
        **RESULTS.sweep("natural_frequency"),
    output:
        **figure_outputs("fig07"),
    log:
        RESULTS.log("fig07"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
        kind="min_delay",
    script:
        "../scripts/fig_sweep.py"


use rule fig07 as fig08 with:
    output:
        **figure_outputs("fig08"),
    log:
        RESULTS.log("fig08"),
    params:
        kind="onset_frequency",


use rule fig07 as fig09 with:
    input:
        **RESULTS.sweep("damping_ratio"),
    output:
        **figure_outputs("fig09"),
    log:
        RESULTS.log("fig09"),


use rule fig07 as fig10 with:
    input:
        **RESULTS.sweep("coupling"),
    output:
        **figure_outputs("fig10"),
    log:
        RESULTS.log("fig10"),


rule fig14:
    input:
        RESULTS.sweeps("onset_frequency_vs_delay.csv"),
        RESULTS.tables("table1_stability.csv"),
        RESULTS.tables("sim_vs_roots.csv"),
    output:
        **figure_outputs("fig14"),
    log:
        RESULTS.log("fig14"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
    script:
        "../scripts/fig14.py"


rule chart_tau_coupling:
    input:
        **RESULTS.chart("tau_coupling"),
    output:
        **figure_outputs("chart_tau_coupling"),
    log:
        RESULTS.log("chart_tau_coupling"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
    script:
        "../scripts/fig_chart.py"


use rule chart_tau_coupling as chart_tau_frequency with:
    input:
        **RESULTS.chart("tau_frequency"),
    output:
        **figure_outputs("chart_tau_frequency"),
    log:
        RESULTS.log("chart_tau_frequency"),


rule sweep_all:
    input:
        expand(
            RESULTS.sweeps("min_delay_vs_{parameter}.{ext}"),
            parameter=SWEEPS,
            ext=["csv", "json"],
        ),
        rules.onset_frequency_vs_delay.output,
