# A brake's modes (the mode sheet, config key mode_sheet): per mode the crossing table (Table 1's columns)
# and the exact stability chart over (tau, k_n) around its k_n; for all modes the propensity table and figure.


wildcard_constraints:
    mode="|".join(re.escape(m) for m in MODES),


rule mode_stability:
    input:
        SPECS.mode_sheet.path,
    output:
        "results/modes/{mode}/stability.csv",
    log:
        "results/logs/modes/{mode}_stability.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=lambda wildcards: specs(
            "mode_sheet", sheet_mode=MODE_SHEET.mode(wildcards.mode)
        ),
    script:
        "../scripts/mode_stability.py"


rule mode_chart_data:
    input:
        SPECS.mode_sheet.path,
    output:
        counts="results/modes/{mode}/chart.npy",
        axes="results/modes/{mode}/chart.json",
        curves="results/modes/{mode}/chart_curves.parquet",
    log:
        "results/logs/modes/{mode}_chart_data.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=lambda wildcards: specs(
            "mode_sheet", sheet_mode=MODE_SHEET.mode(wildcards.mode)
        ),
    script:
        "../scripts/stability_chart.py"


rule mode_chart:
    input:
        counts="results/modes/{mode}/chart.npy",
        axes="results/modes/{mode}/chart.json",
        curves="results/modes/{mode}/chart_curves.parquet",
    output:
        reported("results/modes/{mode}/chart.png", "mode_chart"),
    log:
        "results/logs/modes/{mode}_chart.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/fig_chart.py"


rule propensity_table:
    input:
        SPECS.mode_sheet.path,
    output:
        "results/modes/propensity.csv",
    log:
        "results/logs/modes/propensity_table.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/propensity_table.py"


rule propensity:
    input:
        "results/modes/propensity.csv",
    output:
        reported("results/modes/propensity.png", "propensity"),
        "results/modes/propensity.svg",
    log:
        "results/logs/modes/propensity.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/fig_propensity.py"


rule modes:
    input:
        "results/modes/propensity.csv",
        "results/modes/propensity.png",
        expand("results/modes/{mode}/stability.csv", mode=MODES),
        expand("results/modes/{mode}/chart.png", mode=MODES),
