# Squeal limit cycles as periodic orbits (beyond the paper; squeal_delay.orbits): the branches in tau and in k_n
# at the configured mode and contact, long simulations inside their bands, the exact band edges against the
# describing function, and every cell of the propensity map computed as an orbit beside its simulation.


rule orbit_branch_delay:
    output:
        table=RESULTS.orbits("branch_delay.csv"),
        meta=RESULTS.orbits("branch_delay.json"),
        record=record(RESULTS.orbits("branch_delay.csv")),
    log:
        RESULTS.log("orbit_branch_delay"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "orbits", parameter="delay"),
    script:
        "../scripts/orbit_branch.py"


use rule orbit_branch_delay as orbit_branch_coupling with:
    output:
        table=RESULTS.orbits("branch_coupling.csv"),
        meta=RESULTS.orbits("branch_coupling.json"),
        record=record(RESULTS.orbits("branch_coupling.csv")),
    log:
        RESULTS.log("orbit_branch_coupling"),
    params:
        specs=specs("mode", "orbits", parameter="coupling"),


rule orbit_checks:
    input:
        meta=RESULTS.orbits("branch_{branch}.json"),
    output:
        RESULTS.orbits("checks_{branch}.csv"),
        record=record(RESULTS.orbits("checks_{branch}.csv")),
    log:
        RESULTS.log("orbit_checks_{branch}"),
    wildcard_constraints:
        branch="|".join(ORBIT_BRANCHES),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "orbits", "simulation"),
    script:
        "../scripts/orbit_checks.py"


rule orbit_band_edges:
    input:
        RESULTS.orbits("branch_delay.json"),
        RESULTS.orbits("branch_coupling.json"),
    output:
        reported(RESULTS.tables("orbit_band_edges.csv"), "orbit_band_edges"),
        record=record(RESULTS.tables("orbit_band_edges.csv")),
    log:
        RESULTS.log("orbit_band_edges"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
    script:
        "../scripts/orbit_band_edges.py"


rule fig_orbit_delay:
    input:
        table=RESULTS.orbits("branch_delay.csv"),
        meta=RESULTS.orbits("branch_delay.json"),
        checks=RESULTS.orbits("checks_delay.csv"),
    output:
        **figure_outputs("fig_orbit_delay"),
    log:
        RESULTS.log("fig_orbit_delay"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
        parameter="delay",
    script:
        "../scripts/fig_orbit_branch.py"


use rule fig_orbit_delay as fig_orbit_coupling with:
    input:
        table=RESULTS.orbits("branch_coupling.csv"),
        meta=RESULTS.orbits("branch_coupling.json"),
        checks=RESULTS.orbits("checks_coupling.csv"),
    output:
        **figure_outputs("fig_orbit_coupling"),
    log:
        RESULTS.log("fig_orbit_coupling"),
    params:
        parameter="coupling",


rule map_orbit_shard:
    output:
        RESULTS.maps("orbit_shards/shard_{shard}.parquet"),
    log:
        RESULTS.log("map_orbit_shard_{shard}"),
    priority: 10
    conda:
        CONDA_ENV
    threads: 1
    resources:
        mem_mb=SPECS.maps.mem_mb_per_shard,
        runtime=SPECS.maps.runtime_min_per_shard,
    params:
        specs=lambda wildcards: specs("mode", "maps", shard=int(wildcards.shard)),
    script:
        "../scripts/map_orbit_shard.py"


rule map_orbits:
    input:
        shards=expand(
            RESULTS.maps("orbit_shards/shard_{shard}.parquet"),
            shard=range(SPECS.maps.shards),
        ),
        map=RESULTS.maps("propensity_map.parquet"),
        edges=RESULTS.maps("band_edges.csv"),
    output:
        table=RESULTS.maps("orbit_map.parquet"),
        summary=RESULTS.maps("orbit_vs_simulation.json"),
        edges=RESULTS.maps("band_edges_vs_simulation.json"),
    log:
        RESULTS.log("map_orbits"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
        parameter=SPECS.maps.map.parameter,
    script:
        "../scripts/map_orbits.py"


rule map_band_edges:
    output:
        RESULTS.maps("band_edges.csv"),
        record=record(RESULTS.maps("band_edges.csv")),
    log:
        RESULTS.log("map_band_edges"),
    priority: 10
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "maps"),
    script:
        "../scripts/map_band_edges.py"


rule fig_map_orbits:
    input:
        map=RESULTS.maps("propensity_map.parquet"),
        orbits=RESULTS.maps("orbit_map.parquet"),
    output:
        **figure_outputs("fig_map_orbits"),
    log:
        RESULTS.log("fig_map_orbits"),
    conda:
        CONDA_ENV
    params:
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
