# Limit cycles of coupled modes (beyond the paper): for each model whose file names contacts, the branches of
# periodic orbits over the delay at the file's friction coefficient, with their band edges and stability, and
# the orbit at the sheet's run delay beside the run with contact separation there.


rule coupled_orbit_branch_data:
    input:
        model=model_file,
        runs=lambda wildcards: (
            [RESULTS.coupled(f"{wildcards.model}/runs.json")]
            if wildcards.model in RUN_MODELS
            else []
        ),
    output:
        table=RESULTS.coupled("{model}/orbit_branch.csv"),
        summary=RESULTS.coupled("{model}/orbit_branch.json"),
        waveform=RESULTS.coupled("{model}/orbit_waveform.parquet"),
        record=record(RESULTS.coupled("{model}/orbit_branch.csv"), model=ORBIT_MODELS),
    log:
        RESULTS.log("coupled/{model}_orbit_branch_data"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(
            "coupled", sheet_model=COUPLED_MODELS[wildcards.model]
        ),
    script:
        "../scripts/coupled_orbit_branch_data.py"


rule coupled_orbit_branch:
    input:
        table=RESULTS.coupled("{model}/orbit_branch.csv"),
        summary=RESULTS.coupled("{model}/orbit_branch.json"),
        waveform=RESULTS.coupled("{model}/orbit_waveform.parquet"),
    output:
        reported(RESULTS.coupled("{model}/orbit_branch.png"), "coupled_orbit_branch"),
        RESULTS.coupled("{model}/orbit_branch.svg"),
    log:
        RESULTS.log("coupled/{model}_orbit_branch"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(sheet_model=COUPLED_MODELS[wildcards.model]),
    script:
        "../scripts/fig_coupled_orbit_branch.py"


rule coupled_orbits:
    input:
        expand(RESULTS.coupled("{model}/orbit_branch.png"), model=ORBIT_MODELS),
