# Squeal propensity maps: nonlinear runs over (tau, parameter), one job per shard, then gathered.


rule map_plan:
    output:
        "results/maps/plan.parquet",
    log:
        "results/logs/map_plan.log",
    priority: 10
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "maps"),
    script:
        "../scripts/map_plan.py"


rule map_shard:
    input:
        "results/maps/plan.parquet",
    output:
        "results/maps/shards/shard_{shard}.parquet",
    log:
        "results/logs/map_shard_{shard}.log",
    priority: 10
    conda:
        CONDA_ENV
    threads: SPECS.maps.threads_per_shard
    resources:
        mem_mb=SPECS.maps.mem_mb_per_shard,
        runtime=SPECS.maps.runtime_min_per_shard,
    params:
        library=LIBRARY,
        specs=lambda wildcards: specs("mode", "maps", shard=int(wildcards.shard)),
    script:
        "../scripts/map_shard.py"


rule map_gather:
    input:
        expand(
            "results/maps/shards/shard_{shard}.parquet",
            shard=range(SPECS.maps.shards),
        ),
    output:
        **RESULTS.propensity_map(),
    log:
        "results/logs/map_gather.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/map_gather.py"


rule map_amplitude:
    input:
        "results/maps/propensity_map.parquet",
    output:
        reported("results/figures/map_amplitude.png", "map_amplitude"),
        "results/figures/map_amplitude.svg",
    log:
        "results/logs/map_amplitude.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "maps", quantity="amplitude_m"),
    script:
        "../scripts/fig_map.py"


rule map_frequency:
    input:
        "results/maps/propensity_map.parquet",
    output:
        reported("results/figures/map_frequency.png", "map_frequency"),
        "results/figures/map_frequency.svg",
    log:
        "results/logs/map_frequency.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "maps", quantity="freq_hz"),
    script:
        "../scripts/fig_map.py"
