# Paper Sec. 2.2 and 3.1: the direct method, Table 1, and the independent spectral check.


rule stability_table:
    output:
        csv=reported("results/tables/table1_stability.csv", "table1_stability"),
        md="results/tables/table1_stability.md",
        json="results/tables/table1_stability.json",
    log:
        "results/logs/stability_table.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "stability"),
    script:
        "../scripts/stability_table.py"


rule table1_vs_paper:
    input:
        table1=SPECS.paper_table1,
        pairs=SPECS.paper_rekasius_pairs,
    output:
        table1="results/tables/table1_vs_paper.csv",
        pairs="results/tables/rekasius_pairs_vs_paper.csv",
    log:
        "results/logs/table1_vs_paper.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "stability"),
    script:
        "../scripts/table1_vs_paper.py"


rule stability_scan:
    output:
        "results/tables/stability_scan.csv",
    log:
        "results/logs/stability_scan.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        specs=specs("mode", "stability"),
    script:
        "../scripts/stability_scan.py"


rule fig_unstable_count:
    input:
        scan="results/tables/stability_scan.csv",
        table="results/tables/table1_stability.csv",
    output:
        reported("results/figures/fig_unstable_count.png", "fig_unstable_count"),
        "results/figures/fig_unstable_count.svg",
    log:
        "results/logs/fig_unstable_count.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/fig_unstable_count.py"


rule table1:
    input:
        rules.stability_table.output,
        rules.table1_vs_paper.output,
