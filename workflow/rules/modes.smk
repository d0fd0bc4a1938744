# A brake's modes (the mode sheet, config key mode_sheet): per mode the crossing table (Table 1's columns)
# and the exact stability chart over (tau, k_n) around its k_n; for all modes the propensity table and figure.


wildcard_constraints:
    mode="|".join(re.escape(m) for m in MODES),


rule mode_stability:
    input:
        SPECS.mode_sheet.path,
    output:
        RESULTS.modes("{mode}/stability.csv"),
        record=record(RESULTS.modes("{mode}/stability.csv")),
    log:
        RESULTS.log("modes/{mode}_stability"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(
            "mode_sheet", sheet_mode=MODE_SHEET.mode(wildcards.mode)
        ),
    script:
        "../scripts/mode_stability.py"


rule mode_chart_data:
    input:
        SPECS.mode_sheet.path,
    output:
        **RESULTS.mode_chart("{mode}"),
    log:
        RESULTS.log("modes/{mode}_chart_data"),
    conda:
        CONDA_ENV
    params:
        specs=lambda wildcards: specs(
            "mode_sheet", sheet_mode=MODE_SHEET.mode(wildcards.mode)
        ),
    script:
        "../scripts/stability_chart.py"


use rule chart_tau_coupling as mode_chart with:
    input:
        **RESULTS.mode_chart("{mode}"),
    output:
        reported(RESULTS.modes("{mode}/chart.png"), "mode_chart"),
    log:
        RESULTS.log("modes/{mode}_chart"),


rule propensity_table:
    input:
        SPECS.mode_sheet.path,
    output:
        RESULTS.modes("propensity.csv"),
        record=record(RESULTS.modes("propensity.csv")),
    log:
        RESULTS.log("modes/propensity_table"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
    script:
        "../scripts/propensity_table.py"


rule propensity:
    input:
        RESULTS.modes("propensity.csv"),
    output:
        reported(RESULTS.modes("propensity.png"), "propensity"),
        RESULTS.modes("propensity.svg"),
    log:
        RESULTS.log("modes/propensity"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
    script:
        "../scripts/fig_propensity.py"


rule modes:
    input:
        RESULTS.modes("propensity.csv"),
        RESULTS.modes("propensity.png"),
        expand(RESULTS.modes("{mode}/stability.csv"), mode=MODES),
        expand(RESULTS.modes("{mode}/chart.png"), mode=MODES),
