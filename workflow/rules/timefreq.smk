# Paper Sec. 4.2.2 (Figs 18-20): squeal disappearance under a changing delay, and the reverse case;
# Sec. 5 (Figs 21-23): time-frequency analysis of the simulation and of the measured (stand-in) signal.


rule simulate_disappearance:
    output:
        "results/simulations/disappearance.parquet",
    log:
        "results/logs/simulate_disappearance.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        mode=mode_params(),
        sim=config["simulation"],
        scenario=disappearance_scenario(),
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
        mode=mode_params(),
        sim=config["simulation"],
        scenario=rising_scenario(),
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
        mode=mode_params(),
        scenario=disappearance_scenario(),
    script:
        "../scripts/disappearance_prediction.py"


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
        column="a_m_s2",
        sampling_rate_hz=None,
        window_s=config["timefreq"]["metrics_window_s"],
    script:
        "../scripts/tf_metrics.py"


rule tf_metrics_signal:
    input:
        config["timefreq"]["signal"]["path"],
    output:
        "results/tables/tf_metrics_signal.json",
    log:
        "results/logs/tf_metrics_signal.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        column=config["timefreq"]["signal"]["column"],
        sampling_rate_hz=config["timefreq"]["signal"]["sampling_rate_hz"],
        window_s=config["timefreq"]["metrics_window_s"],
    script:
        "../scripts/tf_metrics.py"


rule tf_comparison:
    input:
        simulation="results/tables/tf_metrics_simulation.json",
        signal="results/tables/tf_metrics_signal.json",
    output:
        "results/tables/tf_comparison.csv",
    log:
        "results/logs/tf_comparison.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/tf_comparison.py"


rule fig19:
    output:
        "results/figures/fig19.png",
    log:
        "results/logs/fig19.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        mode=mode_params(),
        falling=disappearance_scenario(),
        rising=rising_scenario(),
    script:
        "../scripts/fig19.py"


rule fig20:
    input:
        run="results/simulations/disappearance.parquet",
        envelopes="results/simulations/disappearance_envelopes.parquet",
        summary="results/tables/disappearance_prediction.json",
    output:
        "results/figures/fig20.png",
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
        "results/figures/fig_delay_rising.png",
    log:
        "results/logs/fig_delay_rising.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        scenario=rising_scenario(),
    script:
        "../scripts/fig_delay_rising.py"


rule fig21:
    input:
        config["timefreq"]["signal"]["path"],
    output:
        "results/figures/fig21.png",
    log:
        "results/logs/fig21.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        signal=config["timefreq"]["signal"],
    script:
        "../scripts/fig21.py"


rule fig22:
    input:
        signal="results/simulations/disappearance.parquet",
        metrics="results/tables/tf_metrics_simulation.json",
    output:
        "results/figures/fig22.png",
    log:
        "results/logs/fig22.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        column="a_m_s2",
        sampling_rate_hz=None,
        label="simulated disappearance run (Fig. 20)",
        tf=config["timefreq"],
    script:
        "../scripts/fig_timefreq.py"


rule fig23:
    input:
        signal=config["timefreq"]["signal"]["path"],
        metrics="results/tables/tf_metrics_signal.json",
    output:
        "results/figures/fig23.png",
    log:
        "results/logs/fig23.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        column=config["timefreq"]["signal"]["column"],
        sampling_rate_hz=config["timefreq"]["signal"]["sampling_rate_hz"],
        label=config["timefreq"]["signal"]["label"],
        tf=config["timefreq"],
    script:
        "../scripts/fig_timefreq.py"
