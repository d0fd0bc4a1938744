# Coupled propensity maps (beyond the paper): for each model whose file names contacts, runs with contact
# separation over (mu, tau) and over (tau, N0), one job per shard, gathered, and drawn over the exact crossings.


wildcard_constraints:
    mapkind="friction|preload",


rule coupled_map_plan:
    input:
        model_file,
    output:
        plan=RESULTS.coupled("{model}/map_{mapkind}/plan.parquet"),
        curves=RESULTS.coupled("{model}/map_{mapkind}/crossings.csv"),
    log:
        RESULTS.log("coupled/{model}_map_{mapkind}_plan"),
    priority: 10
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(
            "coupled",
            sheet_model=COUPLED_MODELS[wildcards.model],
            kind=wildcards.mapkind,
        ),
    script:
        "../scripts/coupled_map_plan.py"


rule coupled_map_shard:
    input:
        model=model_file,
        plan=RESULTS.coupled("{model}/map_{mapkind}/plan.parquet"),
    output:
        RESULTS.coupled("{model}/map_{mapkind}/shards/shard_{shard}.parquet"),
    log:
        RESULTS.log("coupled/{model}_map_{mapkind}_shard_{shard}"),
    priority: 10
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(
            "coupled",
            sheet_model=COUPLED_MODELS[wildcards.model],
            kind=wildcards.mapkind,
            shard=int(wildcards.shard),
        ),
    script:
        "../scripts/coupled_map_shard.py"


rule coupled_map_gather:
    input:
        model=model_file,
        shards=expand(
            RESULTS.coupled("{{model}}/map_{{mapkind}}/shards/shard_{shard}.parquet"),
            shard=range(SPECS.coupled.maps.shards),
        ),
    output:
        table=RESULTS.coupled("{model}/map_{mapkind}.parquet"),
        summary=RESULTS.coupled("{model}/map_{mapkind}.json"),
    log:
        RESULTS.log("coupled/{model}_map_{mapkind}_gather"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(
            "coupled",
            sheet_model=COUPLED_MODELS[wildcards.model],
            kind=wildcards.mapkind,
        ),
    script:
        "../scripts/coupled_map_gather.py"


rule coupled_map:
    input:
        table=RESULTS.coupled("{model}/map_{mapkind}.parquet"),
        summary=RESULTS.coupled("{model}/map_{mapkind}.json"),
        curves=RESULTS.coupled("{model}/map_{mapkind}/crossings.csv"),
    output:
        reported(RESULTS.coupled("{model}/map_{mapkind}.png"), "coupled_map"),
        RESULTS.coupled("{model}/map_{mapkind}.svg"),
    log:
        RESULTS.log("coupled/{model}_map_{mapkind}"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(sheet_model=COUPLED_MODELS[wildcards.model]),
    script:
        "../scripts/fig_coupled_map.py"


rule coupled_maps:
    input:
        expand(
            RESULTS.coupled("{model}/map_{mapkind}.png"),
            model=MAP_MODELS,
            mapkind=["friction", "preload"],
        ),
