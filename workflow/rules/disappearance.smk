# Paper Sec. 4.2.2 (Figs 18-20): squeal disappearance under a delay that changes with time, with contact
# separation, and the reverse case. (Fig 18 is the paper's Simulink diagram; squeal_delay.simulation.simulate implements
# its variable delay.)


rule simulate_disappearance:
    output:
        "results/simulations/disappearance.parquet",
    log:
        "results/logs/simulate_disappearance.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "simulation", scenario=SPECS.disappearance.falling),
    script:
        "../scripts/simulate_scenario.py"


rule simulate_delay_rising:
    output:
        "results/simulations/delay_rising.parquet",
    log:
        "results/logs/simulate_delay_rising.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "simulation", scenario=SPECS.disappearance.rising),
    script:
        "../scripts/simulate_scenario.py"


rule disappearance_prediction:
    input:
        "results/simulations/disappearance.parquet",
    output:
        table="results/tables/disappearance_prediction.csv",
        summary="results/tables/disappearance_prediction.json",
        envelopes="results/simulations/disappearance_envelopes.parquet",
    log:
        "results/logs/disappearance_prediction.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "disappearance"),
    script:
        "../scripts/disappearance_prediction.py"


rule fig19:
    output:
        reported("results/figures/fig19.png", "fig19"),
        "results/figures/fig19.svg",
    log:
        "results/logs/fig19.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "disappearance"),
    script:
        "../scripts/fig19.py"


rule fig20:
    input:
        run="results/simulations/disappearance.parquet",
        envelopes="results/simulations/disappearance_envelopes.parquet",
        summary="results/tables/disappearance_prediction.json",
    output:
        reported("results/figures/fig20.png", "fig20"),
        "results/figures/fig20.svg",
    log:
        "results/logs/fig20.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/fig20.py"


rule fig_delay_rising:
    input:
        "results/simulations/delay_rising.parquet",
    output:
        reported("results/figures/fig_delay_rising.png", "fig_delay_rising"),
        "results/figures/fig_delay_rising.svg",
    log:
        "results/logs/fig_delay_rising.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/fig_delay_rising.py"
