# Paper Sec. 2.2 and 3.1: the direct method, Table 1, and the independent spectral check.


rule stability_table:
    output:
        csv=reported(RESULTS.tables("table1_stability.csv"), "table1_stability"),
        md=RESULTS.tables("table1_stability.md"),
        json=RESULTS.tables("table1_stability.json"),
        record=record(RESULTS.tables("table1_stability.csv")),
    log:
        RESULTS.log("stability_table"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "stability"),
    script:
        "../scripts/stability_table.py"


rule table1_vs_paper:
    input:
        table1=SPECS.paper_table1,
        pairs=SPECS.paper_rekasius_pairs,
    output:
        table1=RESULTS.tables("table1_vs_paper.csv"),
        pairs=RESULTS.tables("rekasius_pairs_vs_paper.csv"),
        record_table1=record(RESULTS.tables("table1_vs_paper.csv")),
        record_pairs=record(RESULTS.tables("rekasius_pairs_vs_paper.csv")),
    log:
        RESULTS.log("table1_vs_paper"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "stability"),
    script:
        "../scripts/table1_vs_paper.py"


rule stability_scan:
    output:
        RESULTS.tables("stability_scan.csv"),
        record=record(RESULTS.tables("stability_scan.csv")),
    log:
        RESULTS.log("stability_scan"),
    conda:
        CONDA_ENV
    params:
        specs=specs("mode", "stability"),
    script:
        "../scripts/stability_scan.py"


rule fig_unstable_count:
    input:
        scan=RESULTS.tables("stability_scan.csv"),
        table=RESULTS.tables("table1_stability.csv"),
    output:
        **figure_outputs("fig_unstable_count"),
    log:
        RESULTS.log("fig_unstable_count"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
    script:
        "../scripts/fig_unstable_count.py"


rule table1:
    input:
        rules.stability_table.output,
        rules.table1_vs_paper.output,
