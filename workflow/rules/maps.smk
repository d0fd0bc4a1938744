# Squeal propensity maps: nonlinear runs over (tau, parameter), one job per shard, then gathered.


rule map_plan:
    output:
        RESULTS.maps("plan.parquet"),
    log:
        RESULTS.log("map_plan"),
    priority: 10
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "maps"),
    script:
        "../scripts/map_plan.py"


rule map_shard:
    input:
        RESULTS.maps("plan.parquet"),
    output:
        RESULTS.maps("shards/shard_{shard}.parquet"),
    log:
        RESULTS.log("map_shard_{shard}"),
    priority: 10
    conda:
        CONDA_ENV
    threads: SPECS.maps.threads_per_shard
    resources:
        mem_mb=SPECS.maps.mem_mb_per_shard,
        runtime=SPECS.maps.runtime_min_per_shard,
    params:
        specs=lambda wildcards: specs("mode", "maps", shard=int(wildcards.shard)),
    script:
        "../scripts/map_shard.py"


rule map_gather:
    input:
        expand(
            RESULTS.maps("shards/shard_{shard}.parquet"),
            shard=range(SPECS.maps.shards),
        ),
    output:
        **RESULTS.propensity_map(),
    log:
        RESULTS.log("map_gather"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
    script:
        "../scripts/map_gather.py"


rule map_amplitude:
    input:
        RESULTS.maps("propensity_map.parquet"),
    output:
        **figure_outputs("map_amplitude"),
    log:
        RESULTS.log("map_amplitude"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "maps", quantity="amplitude_m"),
    script:
        "../scripts/fig_map.py"


use rule map_amplitude as map_frequency with:
    output:
        **figure_outputs("map_frequency"),
    log:
        RESULTS.log("map_frequency"),
    params:
        specs=specs("mode", "maps", quantity="freq_hz"),
