# Paper Sec. 4.2.2 (Figs 18-20): squeal disappearance under a delay that changes with time, with contact
# separation, and the reverse case. (Fig 18 is the paper's Simulink diagram; squeal_delay.simulation.simulate implements
# its variable delay.)


rule simulate_disappearance:
    output:
        RESULTS.simulations("disappearance.parquet"),
    log:
        RESULTS.log("simulate_disappearance"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "simulation", scenario=SPECS.disappearance.falling),
    script:
        "../scripts/simulate_scenario.py"


use rule simulate_disappearance as simulate_delay_rising with:
    output:
        RESULTS.simulations("delay_rising.parquet"),
    log:
        RESULTS.log("simulate_delay_rising"),
    params:
        specs=specs("mode", "simulation", scenario=SPECS.disappearance.rising),


rule disappearance_prediction:
    input:
        RESULTS.simulations("disappearance.parquet"),
    output:
        table=RESULTS.tables("disappearance_prediction.csv"),
        summary=RESULTS.tables("disappearance_prediction.json"),
        envelopes=RESULTS.simulations("disappearance_envelopes.parquet"),
        record=record(RESULTS.tables("disappearance_prediction.csv")),
    log:
        RESULTS.log("disappearance_prediction"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "disappearance"),
    script:
        "../scripts/disappearance_prediction.py"


rule fig19:
    output:
        **figure_outputs("fig19"),
    log:
        RESULTS.log("fig19"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "disappearance"),
    script:
        "../scripts/fig19.py"


rule fig20:
    input:
        run=RESULTS.simulations("disappearance.parquet"),
        envelopes=RESULTS.simulations("disappearance_envelopes.parquet"),
        summary=RESULTS.tables("disappearance_prediction.json"),
    output:
        **figure_outputs("fig20"),
    log:
        RESULTS.log("fig20"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
    script:
        "../scripts/fig20.py"


rule fig_delay_rising:
    input:
        RESULTS.simulations("delay_rising.parquet"),
    output:
        **figure_outputs("fig_delay_rising"),
    log:
        RESULTS.log("fig_delay_rising"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
    script:
        "../scripts/fig_delay_rising.py"
