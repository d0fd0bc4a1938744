# Parameterized notebooks (papermill) and the one-page HTML report.

# The notebooks that go beyond the paper, after its sections in the report.
REPORT_EXTENSIONS = ["modes", "campaign", "maps", "orbits", "coupled"]


rule notebook_scorecard:
    input:
        notebook="notebooks/scorecard.ipynb",
        scorecard_csv=RESULTS.tables("scorecard.csv"),
    output:
        RESULTS.notebook("scorecard"),
    log:
        RESULTS.log("notebook_scorecard"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
        parameters=lambda wildcards, input: notebook_parameters(wildcards, input)
        | {"is_paper_mode": SPECS.is_paper_mode},
    script:
        "../scripts/run_notebook.py"


use rule notebook_scorecard as notebook_stability with:
    input:
        notebook="notebooks/stability.ipynb",
        table_csv=RESULTS.tables("table1_stability.csv"),
        table_json=RESULTS.tables("table1_stability.json"),
        vs_paper_csv=RESULTS.tables("table1_vs_paper.csv"),
        pairs_csv=RESULTS.tables("rekasius_pairs_vs_paper.csv"),
        scan_csv=RESULTS.tables("stability_scan.csv"),
        figures=list(figures("fig_unstable_count").values()),
    output:
        RESULTS.notebook("stability"),
    log:
        RESULTS.log("notebook_stability"),
    params:
        parameters=lambda wildcards, input: notebook_parameters(wildcards, input)
        | {"is_paper_mode": SPECS.is_paper_mode},


use rule notebook_scorecard as notebook_sensitivity with:
    input:
        notebook="notebooks/sensitivity.ipynb",
        sweeps=expand(RESULTS.sweeps("min_delay_vs_{parameter}.json"), parameter=SWEEPS),
        onset=RESULTS.sweeps("onset_frequency_vs_delay.json"),
        charts=expand(RESULTS.charts("chart_{plane}.json"), plane=CHARTS),
        figures=list(
            figures(
                "fig07",
                "fig08",
                "fig09",
                "fig10",
                "fig14",
                "chart_tau_coupling",
                "chart_tau_frequency",
            ).values()
        ),
    output:
        RESULTS.notebook("sensitivity"),
    log:
        RESULTS.log("notebook_sensitivity"),
    params:
        parameters=lambda wildcards, input: {
            "sweep_json": dict(zip(SWEEPS, input.sweeps)),
            "onset_json": input.onset,
            "chart_json": dict(zip(CHARTS, input.charts)),
            "figures": {Path(f).stem: f for f in input.figures},
            "captions": {Path(f).stem: CAPTIONS[Path(f).stem] for f in input.figures},
        },


use rule notebook_scorecard as notebook_modes with:
    input:
        notebook="notebooks/modes.ipynb",
        propensity_csv=RESULTS.modes("propensity.csv"),
        figures=[RESULTS.modes("propensity.svg")],
    output:
        RESULTS.notebook("modes"),
    log:
        RESULTS.log("notebook_modes"),
    params:
        parameters=lambda wildcards, input: notebook_parameters(wildcards, input)
        | {"sheet_path": SPECS.mode_sheet.path},


use rule notebook_scorecard as notebook_campaign with:
    input:
        notebook="notebooks/campaign.ipynb",
        events_csv=RESULTS.recordings("events.csv"),
        applications_csv=RESULTS.campaign("applications.csv"),
        occurrence_csv=RESULTS.campaign("occurrence.csv"),
        figures=[
            RESULTS.figure("fig_campaign")["svg"],
            RESULTS.figure("fig_campaign_drops")["svg"],
            RESULTS.figure("fig_noise_matrix")["svg"],
            RESULTS.figure("fig_occurrence")["svg"],
        ],
    output:
        RESULTS.notebook("campaign"),
    log:
        RESULTS.log("notebook_campaign"),
    params:
        parameters=lambda wildcards, input: notebook_parameters(wildcards, input)
        | {
            "sheet_path": SPECS.campaign.sheet or "(the bundled stand-in campaign)",
            "recordings": len(RECORDINGS),
            "noise_recordings": len(NOISE_RECORDINGS),
            "threshold_dBA": SPECS.campaign.noise.threshold_dBA,
            "match_tolerance_rel": SPECS.campaign.noise.match_tolerance_rel,
        },


use rule notebook_scorecard as notebook_simulation with:
    input:
        notebook="notebooks/simulation.ipynb",
        summary_json=RESULTS.tables("simulation_summary.json"),
        sim_vs_roots_csv=RESULTS.tables("sim_vs_roots.csv"),
        amplitude_csv=RESULTS.tables("amplitude_vs_preload.csv"),
        figures=list(figures("fig12", "fig13", "fig14", "fig16", "fig17").values()),
    output:
        RESULTS.notebook("simulation"),
    log:
        RESULTS.log("notebook_simulation"),
    params:
        parameters=notebook_parameters,


use rule notebook_scorecard as notebook_disappearance with:
    input:
        notebook="notebooks/disappearance.ipynb",
        prediction_json=RESULTS.tables("disappearance_prediction.json"),
        prediction_csv=RESULTS.tables("disappearance_prediction.csv"),
        figures=list(figures("fig19", "fig20", "fig_delay_rising").values()),
    output:
        RESULTS.notebook("disappearance"),
    log:
        RESULTS.log("notebook_disappearance"),
    params:
        parameters=notebook_parameters,


use rule notebook_scorecard as notebook_timefrequency with:
    input:
        notebook="notebooks/timefrequency.ipynb",
        comparison_csv=RESULTS.tables("tf_comparison.csv"),
        metrics_simulation_json=RESULTS.tables("tf_metrics_simulation.json"),
        metrics_signal_json=RESULTS.tables("tf_metrics_signal.json"),
        figures=list(figures("fig21", "fig22", "fig23").values()),
    output:
        RESULTS.notebook("timefrequency"),
    log:
        RESULTS.log("notebook_timefrequency"),
    params:
        parameters=lambda wildcards, input: notebook_parameters(wildcards, input)
        | {"signal_label": SPECS.timefreq.signal.label},


use rule notebook_scorecard as notebook_maps with:
    input:
        notebook="notebooks/maps.ipynb",
        summary_json=RESULTS.maps("propensity_map.json"),
        figures=list(figures("map_amplitude", "map_frequency").values()),
    output:
        RESULTS.notebook("maps"),
    log:
        RESULTS.log("notebook_maps"),
    params:
        parameters=notebook_parameters,


use rule notebook_scorecard as notebook_orbits with:
    input:
        notebook="notebooks/orbits.ipynb",
        edges_csv=RESULTS.tables("orbit_band_edges.csv"),
        delay_json=RESULTS.orbits("branch_delay.json"),
        checks_delay_csv=RESULTS.orbits("checks_delay.csv"),
        checks_coupling_csv=RESULTS.orbits("checks_coupling.csv"),
        map_json=RESULTS.maps("orbit_vs_simulation.json"),
        map_edges_json=RESULTS.maps("band_edges_vs_simulation.json"),
        figures=list(
            figures("fig_orbit_delay", "fig_orbit_coupling", "fig_map_orbits").values()
        ),
    output:
        RESULTS.notebook("orbits"),
    log:
        RESULTS.log("notebook_orbits"),
    params:
        parameters=notebook_parameters,


use rule notebook_scorecard as notebook_coupled with:
    input:
        notebook="notebooks/coupled.ipynb",
        models_csv=RESULTS.coupled("models.csv"),
        stability=expand(RESULTS.coupled("{model}/stability.json"), model=MODELS),
        cea=expand(RESULTS.coupled("{model}/cea.json"), model=MODELS),
        figures=expand(
            RESULTS.coupled("{model}/{figure}.svg"),
            model=MODELS,
            figure=["cea", "chart", "onset_mode"],
        ),
        runs=expand(RESULTS.coupled("{model}/runs.json"), model=RUN_MODELS),
        runs_figures=expand(RESULTS.coupled("{model}/runs.svg"), model=RUN_MODELS),
        maps=expand(
            RESULTS.coupled("{model}/map_{mapkind}.json"),
            model=MAP_MODELS,
            mapkind=["friction", "preload"],
        ),
        maps_figures=expand(
            RESULTS.coupled("{model}/map_{mapkind}.svg"),
            model=MAP_MODELS,
            mapkind=["friction", "preload"],
        ),
        orbits=expand(RESULTS.coupled("{model}/orbit_branch.json"), model=ORBIT_MODELS),
        orbits_figures=expand(
            RESULTS.coupled("{model}/orbit_branch.svg"), model=ORBIT_MODELS
        ),
    output:
        RESULTS.notebook("coupled"),
    log:
        RESULTS.log("notebook_coupled"),
    params:
        parameters=lambda wildcards, input: {
            "models_csv": input.models_csv,
            "sheet_path": SPECS.coupled.sheet,
            "stability_json": dict(zip(MODELS, input.stability)),
            "cea_json": dict(zip(MODELS, input.cea)),
            "figures": {
                m: {
                    f: RESULTS.coupled(f"{m}/{f}.svg")
                    for f in ["cea", "chart", "onset_mode"]
                }
                for m in MODELS
            },
            "runs_json": dict(zip(RUN_MODELS, input.runs)),
            "runs_figures": dict(zip(RUN_MODELS, input.runs_figures)),
            "maps_json": {
                m: {
                    k: RESULTS.coupled(f"{m}/map_{k}.json")
                    for k in ["friction", "preload"]
                }
                for m in MAP_MODELS
            },
            "maps_figures": {
                m: {
                    k: RESULTS.coupled(f"{m}/map_{k}.svg")
                    for k in ["friction", "preload"]
                }
                for m in MAP_MODELS
            },
            "orbits_json": dict(zip(ORBIT_MODELS, input.orbits)),
            "orbits_figures": dict(zip(ORBIT_MODELS, input.orbits_figures)),
            "captions": {
                name: CAPTIONS[name]
                for name in [
                    "coupled_cea",
                    "coupled_chart",
                    "coupled_onset",
                    "coupled_runs",
                    "coupled_map",
                    "coupled_orbit_branch",
                ]
            },
        },


rule report:
    input:
        notebooks=expand(
            RESULTS.notebook("{name}"),
            name=[
                "scorecard",
                "stability",
                "sensitivity",
                "simulation",
                "disappearance",
                "timefrequency",
                *REPORT_EXTENSIONS,
            ],
        ),
    output:
        RESULTS.report("report.html"),
    log:
        RESULTS.log("report"),
    conda:
        CONDA_ENV
    params:
        specs=specs(
            "mode", "simulation", "mode_sheet", is_paper_mode=SPECS.is_paper_mode
        ),
        title=SPECS.report_title,
        config=SPECS.config,
        extensions=REPORT_EXTENSIONS,
    script:
        "../scripts/report.py"
