# Coupled modes (beyond the paper; the models sheet, config key coupled.sheet): per model of n degrees of freedom
# with friction, the exact crossing table, the CEA picture over the friction coefficient (at tau = 0 and at the
# sheet's delays), the exact (mu, tau) chart and the onset mode shape; for all models the summary table.


wildcard_constraints:
    model="|".join(re.escape(m) for m in MODELS),
    kind="linear|contact",


rule coupled_stability:
    input:
        model_file,
    output:
        RESULTS.coupled("{model}/crossings.csv"),
        RESULTS.coupled("{model}/stability.json"),
        record=record(RESULTS.coupled("{model}/crossings.csv")),
    log:
        RESULTS.log("coupled/{model}_stability"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(sheet_model=COUPLED_MODELS[wildcards.model]),
    script:
        "../scripts/coupled_stability.py"


rule coupled_cea_data:
    input:
        model_file,
    output:
        table=RESULTS.coupled("{model}/cea.parquet"),
        summary=RESULTS.coupled("{model}/cea.json"),
    log:
        RESULTS.log("coupled/{model}_cea_data"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(
            "coupled", sheet_model=COUPLED_MODELS[wildcards.model]
        ),
    script:
        "../scripts/coupled_cea_data.py"


rule coupled_chart_data:
    input:
        model_file,
    output:
        counts=RESULTS.coupled("{model}/chart_counts.parquet"),
        curves=RESULTS.coupled("{model}/chart_curves.csv"),
        summary=RESULTS.coupled("{model}/chart.json"),
    log:
        RESULTS.log("coupled/{model}_chart_data"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(
            "coupled", sheet_model=COUPLED_MODELS[wildcards.model]
        ),
    script:
        "../scripts/coupled_chart_data.py"


rule coupled_cea:
    input:
        table=RESULTS.coupled("{model}/cea.parquet"),
        summary=RESULTS.coupled("{model}/cea.json"),
    output:
        reported(RESULTS.coupled("{model}/cea.png"), "coupled_cea"),
        RESULTS.coupled("{model}/cea.svg"),
    log:
        RESULTS.log("coupled/{model}_cea"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(sheet_model=COUPLED_MODELS[wildcards.model]),
    script:
        "../scripts/fig_coupled_cea.py"


rule coupled_chart:
    input:
        counts=RESULTS.coupled("{model}/chart_counts.parquet"),
        curves=RESULTS.coupled("{model}/chart_curves.csv"),
        summary=RESULTS.coupled("{model}/chart.json"),
    output:
        reported(RESULTS.coupled("{model}/chart.png"), "coupled_chart"),
        RESULTS.coupled("{model}/chart.svg"),
    log:
        RESULTS.log("coupled/{model}_chart"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(sheet_model=COUPLED_MODELS[wildcards.model]),
    script:
        "../scripts/fig_coupled_chart.py"


rule coupled_onset:
    input:
        stability=RESULTS.coupled("{model}/stability.json"),
        cea=RESULTS.coupled("{model}/cea.json"),
    output:
        reported(RESULTS.coupled("{model}/onset_mode.png"), "coupled_onset"),
        RESULTS.coupled("{model}/onset_mode.svg"),
    log:
        RESULTS.log("coupled/{model}_onset"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(sheet_model=COUPLED_MODELS[wildcards.model]),
    script:
        "../scripts/fig_coupled_onset.py"


rule coupled_table:
    input:
        stability=expand(RESULTS.coupled("{model}/stability.json"), model=MODELS),
        cea=expand(RESULTS.coupled("{model}/cea.json"), model=MODELS),
    output:
        reported(RESULTS.coupled("models.csv"), "coupled_table"),
        record=record(RESULTS.coupled("models.csv")),
    log:
        RESULTS.log("coupled/table"),
    conda:
        CONDA_ENV
    params:
        specs=specs("coupled", models=list(COUPLED_MODELS.values())),
    script:
        "../scripts/coupled_table.py"


rule coupled_run:
    input:
        model_file,
    output:
        RESULTS.coupled("{model}/run_{kind}.parquet"),
    log:
        RESULTS.log("coupled/{model}_run_{kind}"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(
            "coupled", sheet_model=COUPLED_MODELS[wildcards.model], kind=wildcards.kind
        ),
    script:
        "../scripts/coupled_run.py"


rule coupled_run_summary:
    input:
        model=model_file,
        runs=lambda wildcards: run_files(wildcards.model),
    output:
        RESULTS.coupled("{model}/runs.json"),
    log:
        RESULTS.log("coupled/{model}_run_summary"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(
            "coupled", sheet_model=COUPLED_MODELS[wildcards.model]
        ),
    script:
        "../scripts/coupled_run_summary.py"


rule coupled_runs:
    input:
        runs=lambda wildcards: run_files(wildcards.model),
        summary=RESULTS.coupled("{model}/runs.json"),
    output:
        reported(RESULTS.coupled("{model}/runs.png"), "coupled_runs"),
        RESULTS.coupled("{model}/runs.svg"),
    log:
        RESULTS.log("coupled/{model}_runs"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(sheet_model=COUPLED_MODELS[wildcards.model]),
    script:
        "../scripts/fig_coupled_runs.py"


rule coupled:
    input:
        RESULTS.coupled("models.csv"),
        expand(RESULTS.coupled("{model}/crossings.csv"), model=MODELS),
        expand(RESULTS.coupled("{model}/cea.png"), model=MODELS),
        expand(RESULTS.coupled("{model}/chart.png"), model=MODELS),
        expand(RESULTS.coupled("{model}/onset_mode.png"), model=MODELS),
        expand(RESULTS.coupled("{model}/runs.png"), model=RUN_MODELS),
        expand(
            RESULTS.coupled("{model}/map_{mapkind}.png"),
            model=MAP_MODELS,
            mapkind=["friction", "preload"],
        ),
        expand(RESULTS.coupled("{model}/orbit_branch.png"), model=ORBIT_MODELS),
