# Paper Sec. 4.1 and 4.2.1: linear runs (Figs 12, 13), simulated against the roots (Fig 14 overlay),
# contact separation (Fig 16) and the amplitude against the preload (Fig 17).
# (Figs 11 and 15 are the paper's Simulink block diagrams; squeal_delay.simulation.simulate implements them.)


wildcard_constraints:
    run="|".join(re.escape(name) for name in SPECS.simulation.linear.runs),


rule simulate_linear:
    output:
        RESULTS.linear_run("{run}"),
    log:
        RESULTS.log("simulate_linear_{run}"),
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=lambda wildcards: specs(
            "mode", "simulation", run=SPECS.simulation.linear_run(wildcards.run)
        ),
    script:
        "../scripts/simulate_run.py"


rule simulate_contact:
    output:
        RESULTS.contact_run(),
    log:
        RESULTS.log("simulate_contact"),
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "simulation", run=SPECS.simulation.contact_run),
    script:
        "../scripts/simulate_run.py"


rule sim_vs_roots:
    output:
        "results/tables/sim_vs_roots.csv",
    log:
        "results/logs/sim_vs_roots.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "simulation"),
    script:
        "../scripts/sim_vs_roots.py"


rule amplitude_vs_preload:
    output:
        "results/tables/amplitude_vs_preload.csv",
    log:
        "results/logs/amplitude_vs_preload.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "simulation"),
    script:
        "../scripts/amplitude_vs_preload.py"


rule fig12:
    input:
        linear_runs(SPECS.simulation.linear.unstable_runs),
    output:
        reported("results/figures/fig12.png", "fig12"),
        "results/figures/fig12.svg",
    log:
        "results/logs/fig12.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        title="Fig. 12: unstable vibration (linear model)",
    script:
        "../scripts/fig_runs.py"


rule fig13:
    input:
        linear_runs(SPECS.simulation.linear.stable_runs),
    output:
        reported("results/figures/fig13.png", "fig13"),
        "results/figures/fig13.svg",
    log:
        "results/logs/fig13.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        title="Fig. 13: stable vibration (linear model)",
    script:
        "../scripts/fig_runs.py"


rule fig16:
    input:
        RESULTS.contact_run(),
    output:
        reported("results/figures/fig16.png", "fig16"),
        "results/figures/fig16.svg",
    log:
        "results/logs/fig16.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("simulation"),
    script:
        "../scripts/fig16.py"


rule fig17:
    input:
        "results/tables/amplitude_vs_preload.csv",
    output:
        reported("results/figures/fig17.png", "fig17"),
        "results/figures/fig17.svg",
    log:
        "results/logs/fig17.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("simulation"),
    script:
        "../scripts/fig17.py"


rule simulation_summary:
    input:
        linear=linear_runs(SPECS.simulation.linear.runs),
        contact=RESULTS.contact_run(),
        amplitudes="results/tables/amplitude_vs_preload.csv",
    output:
        "results/tables/simulation_summary.json",
    log:
        "results/logs/simulation_summary.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "simulation"),
    script:
        "../scripts/simulation_summary.py"
