# Parameterized notebooks (papermill) and the one-page HTML report.


rule notebook_stability:
    input:
        notebook="notebooks/stability.ipynb",
        table="results/tables/table1_stability.csv",
        vs_paper="results/tables/table1_vs_paper.csv",
        pairs="results/tables/rekasius_pairs_vs_paper.csv",
        scan="results/tables/stability_scan.csv",
        figure="results/figures/fig_unstable_count.png",
    output:
        "results/notebooks/stability.ipynb",
    log:
        "results/logs/notebook_stability.log",
    conda:
        CONDA_ENV
    params:
        parameters=lambda wildcards, input: {
            "table_csv": input.table,
            "vs_paper_csv": input.vs_paper,
            "pairs_csv": input.pairs,
            "scan_csv": input.scan,
            "figure_png": input.figure,
            "natural_frequency_hz": config["mode"]["natural_frequency_hz"],
            "damping_ratio": config["mode"]["damping_ratio"],
            "coupling_per_s2": config["mode"]["coupling_per_s2"],
            "tau_max_s": config["stability"]["tau_max_s"],
        },
    script:
        "../scripts/run_notebook.py"


rule report:
    input:
        notebooks=["results/notebooks/stability.ipynb"],
    output:
        "results/report/report.html",
    log:
        "results/logs/report.log",
    conda:
        CONDA_ENV
    params:
        title=config["report"]["title"],
        config=config,
    script:
        "../scripts/report.py"
