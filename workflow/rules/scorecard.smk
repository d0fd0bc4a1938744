# The reproduction scorecard: every claim of data/paper/claims.csv decided from the results.


rule scorecard:
    input:
        claims="data/paper/claims.csv",
        pairs=RESULTS.tables("rekasius_pairs_vs_paper.csv"),
        table1_vs_paper=RESULTS.tables("table1_vs_paper.csv"),
        table1=RESULTS.tables("table1_stability.json"),
        simulation_summary=RESULTS.tables("simulation_summary.json"),
        sim_vs_roots=RESULTS.tables("sim_vs_roots.csv"),
        sweep_natural_frequency=RESULTS.sweeps("min_delay_vs_natural_frequency.json"),
        sweep_damping_ratio=RESULTS.sweeps("min_delay_vs_damping_ratio.json"),
        sweep_coupling=RESULTS.sweeps("min_delay_vs_coupling.json"),
        onset=RESULTS.sweeps("onset_frequency_vs_delay.json"),
        disappearance=RESULTS.tables("disappearance_prediction.json"),
        tf_simulation=RESULTS.tables("tf_metrics_simulation.json"),
        amplitude=RESULTS.tables("amplitude_vs_preload.csv"),
    output:
        reported(RESULTS.tables("scorecard.csv"), "scorecard"),
        record=record(RESULTS.tables("scorecard.csv")),
    log:
        RESULTS.log("scorecard"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode"),
    script:
        "../scripts/scorecard.py"
