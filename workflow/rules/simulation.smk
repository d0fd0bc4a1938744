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
        specs=specs("mode", "simulation", run=SPECS.simulation.contact_run),
    script:
        "../scripts/simulate_run.py"


rule sim_vs_roots:
    output:
        RESULTS.tables("sim_vs_roots.csv"),
        record=record(RESULTS.tables("sim_vs_roots.csv")),
    log:
        RESULTS.log("sim_vs_roots"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "simulation"),
    script:
        "../scripts/sim_vs_roots.py"


rule amplitude_vs_preload:
    output:
        RESULTS.tables("amplitude_vs_preload.csv"),
        record=record(RESULTS.tables("amplitude_vs_preload.csv")),
    log:
        RESULTS.log("amplitude_vs_preload"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "simulation"),
    script:
        "../scripts/amplitude_vs_preload.py"


rule fig12:
    input:
        linear_runs(SPECS.simulation.linear.unstable_runs),
    output:
        **figure_outputs("fig12"),
    log:
        RESULTS.log("fig12"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
        title="Fig. 12: unstable vibration (linear model)",
    script:
        "../scripts/fig_runs.py"


use rule fig12 as fig13 with:
    input:
        linear_runs(SPECS.simulation.linear.stable_runs),
    output:
        **figure_outputs("fig13"),
    log:
        RESULTS.log("fig13"),
    params:
        title="Fig. 13: stable vibration (linear model)",


rule fig16:
    input:
        RESULTS.contact_run(),
    output:
        **figure_outputs("fig16"),
    log:
        RESULTS.log("fig16"),
    conda:
        CONDA_ENV
    params:
        specs=specs("simulation"),
    script:
        "../scripts/fig16.py"


rule fig17:
    input:
        RESULTS.tables("amplitude_vs_preload.csv"),
    output:
        **figure_outputs("fig17"),
    log:
        RESULTS.log("fig17"),
    conda:
        CONDA_ENV
    params:
        specs=specs("simulation"),
    script:
        "../scripts/fig17.py"


rule simulation_summary:
    input:
        linear=linear_runs(SPECS.simulation.linear.runs),
        contact=RESULTS.contact_run(),
        amplitudes=RESULTS.tables("amplitude_vs_preload.csv"),
    output:
        RESULTS.tables("simulation_summary.json"),
    log:
        RESULTS.log("simulation_summary"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "simulation"),
    script:
        "../scripts/simulation_summary.py"
