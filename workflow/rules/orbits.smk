# Squeal limit cycles as periodic orbits (beyond the paper; squeal_delay.orbits): the branches in tau and in k_n
# at the configured mode and contact, long simulations inside their bands, the exact band edges against the
# describing function, and every cell of the propensity map computed as an orbit beside its simulation.


rule orbit_branch_delay:
    output:
        table="results/orbits/branch_delay.csv",
        meta="results/orbits/branch_delay.json",
    log:
        "results/logs/orbit_branch_delay.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "orbits", parameter="delay"),
    script:
        "../scripts/orbit_branch.py"


rule orbit_branch_coupling:
    output:
        table="results/orbits/branch_coupling.csv",
        meta="results/orbits/branch_coupling.json",
    log:
        "results/logs/orbit_branch_coupling.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "orbits", parameter="coupling"),
    script:
        "../scripts/orbit_branch.py"


rule orbit_checks:
    input:
        meta="results/orbits/branch_{parameter}.json",
    output:
        "results/orbits/checks_{parameter}.csv",
    log:
        "results/logs/orbit_checks_{parameter}.log",
    wildcard_constraints:
        parameter="delay|coupling",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "orbits", "simulation"),
    script:
        "../scripts/orbit_checks.py"


rule orbit_band_edges:
    input:
        "results/orbits/branch_delay.json",
        "results/orbits/branch_coupling.json",
    output:
        reported("results/tables/orbit_band_edges.csv", "orbit_band_edges"),
    log:
        "results/logs/orbit_band_edges.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/orbit_band_edges.py"


rule fig_orbit_delay:
    input:
        table="results/orbits/branch_delay.csv",
        meta="results/orbits/branch_delay.json",
        checks="results/orbits/checks_delay.csv",
    output:
        reported("results/figures/fig_orbit_delay.png", "fig_orbit_delay"),
        "results/figures/fig_orbit_delay.svg",
    log:
        "results/logs/fig_orbit_delay.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameter="delay",
    script:
        "../scripts/fig_orbit_branch.py"


rule fig_orbit_coupling:
    input:
        table="results/orbits/branch_coupling.csv",
        meta="results/orbits/branch_coupling.json",
        checks="results/orbits/checks_coupling.csv",
    output:
        reported("results/figures/fig_orbit_coupling.png", "fig_orbit_coupling"),
        "results/figures/fig_orbit_coupling.svg",
    log:
        "results/logs/fig_orbit_coupling.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameter="coupling",
    script:
        "../scripts/fig_orbit_branch.py"


rule map_orbit_shard:
    output:
        "results/maps/orbit_shards/shard_{shard}.parquet",
    log:
        "results/logs/map_orbit_shard_{shard}.log",
    priority: 10
    conda:
        CONDA_ENV
    threads: 1
    resources:
        mem_mb=SPECS.maps.mem_mb_per_shard,
        runtime=SPECS.maps.runtime_min_per_shard,
    params:
        library=LIBRARY,
        specs=lambda wildcards: specs("mode", "maps", shard=int(wildcards.shard)),
    script:
        "../scripts/map_orbit_shard.py"


rule map_orbits:
    input:
        shards=expand(
            "results/maps/orbit_shards/shard_{shard}.parquet",
            shard=range(SPECS.maps.shards),
        ),
        map="results/maps/propensity_map.parquet",
        edges="results/maps/band_edges.csv",
    output:
        table="results/maps/orbit_map.parquet",
        summary="results/maps/orbit_vs_simulation.json",
        edges="results/maps/band_edges_vs_simulation.json",
    log:
        "results/logs/map_orbits.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        parameter=SPECS.maps.map.parameter,
    script:
        "../scripts/map_orbits.py"


rule map_band_edges:
    output:
        "results/maps/band_edges.csv",
    log:
        "results/logs/map_band_edges.log",
    priority: 10
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "maps"),
    script:
        "../scripts/map_band_edges.py"


rule fig_map_orbits:
    input:
        map="results/maps/propensity_map.parquet",
        orbits="results/maps/orbit_map.parquet",
    output:
        reported("results/figures/fig_map_orbits.png", "fig_map_orbits"),
        "results/figures/fig_map_orbits.svg",
    log:
        "results/logs/fig_map_orbits.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("maps"),
    script:
        "../scripts/fig_map_orbits.py"


rule orbits:
    input:
        rules.fig_orbit_delay.output,
        rules.fig_orbit_coupling.output,
        rules.orbit_band_edges.output,
        rules.fig_map_orbits.output,
        rules.map_orbits.output,
        rules.map_band_edges.output,
