# Paper Sec. 3.2-3.4 and 4.1: sweeps of the minimum destabilizing delay (Figs 7-10), the rightmost
# root over the delay (Fig 14), and the exact two-parameter stability charts.


wildcard_constraints:
    parameter="|".join(SWEEPS),
    plane="|".join(CHARTS),


rule sweep:
    output:
        **RESULTS.sweep("{parameter}"),
    log:
        RESULTS.log("sweep_{parameter}"),
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=lambda wildcards: specs("mode", sweep=SPECS.sweeps[wildcards.parameter]),
    script:
        "../scripts/sweep.py"


rule onset_frequency_vs_delay:
    output:
        csv="results/sweeps/onset_frequency_vs_delay.csv",
        json="results/sweeps/onset_frequency_vs_delay.json",
    log:
        "results/logs/onset_frequency_vs_delay.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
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
        library=LIBRARY,
        specs=lambda wildcards: specs("mode", chart=SPECS.charts[wildcards.plane]),
    script:
        "../scripts/stability_chart.py"


rule fig07:
    input:
        "results/sweeps/min_delay_vs_natural_frequency.csv",
        "results/sweeps/min_delay_vs_natural_frequency.json",
    output:
        reported("results/figures/fig07.png", "fig07"),
        "results/figures/fig07.svg",
    log:
        "results/logs/fig07.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        kind="min_delay",
    script:
        "../scripts/fig_sweep.py"


rule fig08:
    input:
        "results/sweeps/min_delay_vs_natural_frequency.csv",
        "results/sweeps/min_delay_vs_natural_frequency.json",
    output:
        reported("results/figures/fig08.png", "fig08"),
        "results/figures/fig08.svg",
    log:
        "results/logs/fig08.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        kind="onset_frequency",
    script:
        "../scripts/fig_sweep.py"


rule fig09:
    input:
        "results/sweeps/min_delay_vs_damping_ratio.csv",
        "results/sweeps/min_delay_vs_damping_ratio.json",
    output:
        reported("results/figures/fig09.png", "fig09"),
        "results/figures/fig09.svg",
    log:
        "results/logs/fig09.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        kind="min_delay",
    script:
        "../scripts/fig_sweep.py"


rule fig10:
    input:
        "results/sweeps/min_delay_vs_coupling.csv",
        "results/sweeps/min_delay_vs_coupling.json",
    output:
        reported("results/figures/fig10.png", "fig10"),
        "results/figures/fig10.svg",
    log:
        "results/logs/fig10.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        kind="min_delay",
    script:
        "../scripts/fig_sweep.py"


rule fig14:
    input:
        "results/sweeps/onset_frequency_vs_delay.csv",
        "results/tables/table1_stability.csv",
        "results/tables/sim_vs_roots.csv",
    output:
        reported("results/figures/fig14.png", "fig14"),
        "results/figures/fig14.svg",
    log:
        "results/logs/fig14.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/fig14.py"


rule chart_tau_coupling:
    input:
        counts="results/charts/chart_tau_coupling.npy",
        axes="results/charts/chart_tau_coupling.json",
        curves="results/charts/chart_tau_coupling_curves.parquet",
    output:
        reported("results/figures/chart_tau_coupling.png", "chart_tau_coupling"),
        "results/figures/chart_tau_coupling.svg",
    log:
        "results/logs/chart_tau_coupling.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/fig_chart.py"


rule chart_tau_frequency:
    input:
        counts="results/charts/chart_tau_frequency.npy",
        axes="results/charts/chart_tau_frequency.json",
        curves="results/charts/chart_tau_frequency_curves.parquet",
    output:
        reported("results/figures/chart_tau_frequency.png", "chart_tau_frequency"),
        "results/figures/chart_tau_frequency.svg",
    log:
        "results/logs/chart_tau_frequency.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/fig_chart.py"


rule sweep_all:
    input:
        expand(
            "results/sweeps/min_delay_vs_{parameter}.{ext}",
            parameter=SWEEPS,
            ext=["csv", "json"],
        ),
        rules.onset_frequency_vs_delay.output,
