# A test campaign (Sec. 5 for many recordings): one job per recording of the recording sheet finds its squeal
# events; the events are gathered and matched to the mode sheet's onset frequencies; two figures.


wildcard_constraints:
    recording="|".join(re.escape(r) for r in RECORDINGS),


rule campaign_stand_in:
    output:
        [f"{STAND_IN_FOLDER}/{file}" for _, file, *_ in STAND_IN_CAMPAIGN],
        sheet=f"{STAND_IN_FOLDER}/recordings.tsv",
    log:
        "results/logs/campaign_stand_in.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
    script:
        "../scripts/campaign_stand_in.py"


rule recording_events:
    input:
        lambda wildcards: RECORDINGS[wildcards.recording].path,
    output:
        "results/recordings/{recording}/events.csv",
    log:
        "results/logs/recordings/{recording}.log",
    conda:
        CONDA_ENV
    threads: SPECS.campaign.threads_per_job
    resources:
        mem_mb=SPECS.campaign.mem_mb_per_job,
        runtime=SPECS.campaign.runtime_min_per_job,
    params:
        library=LIBRARY,
        specs=lambda wildcards: specs(
            "timefreq", "campaign", recording=RECORDINGS[wildcards.recording]
        ),
    script:
        "../scripts/recording_events.py"


rule campaign_events:
    input:
        events=expand("results/recordings/{recording}/events.csv", recording=RECORDINGS),
        mode_sheet=SPECS.mode_sheet.path,
    output:
        "results/recordings/events.csv",
    log:
        "results/logs/campaign_events.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        given={r.name: r.mode for r in RECORDINGS.values() if r.mode is not None},
    script:
        "../scripts/campaign_events.py"


rule fig_campaign:
    input:
        events="results/recordings/events.csv",
        mode_sheet=SPECS.mode_sheet.path,
    output:
        reported("results/figures/fig_campaign.png", "fig_campaign"),
        "results/figures/fig_campaign.svg",
    log:
        "results/logs/fig_campaign.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        kind="frequency",
    script:
        "../scripts/fig_campaign.py"


rule fig_campaign_drops:
    input:
        events="results/recordings/events.csv",
        mode_sheet=SPECS.mode_sheet.path,
    output:
        reported("results/figures/fig_campaign_drops.png", "fig_campaign_drops"),
        "results/figures/fig_campaign_drops.svg",
    log:
        "results/logs/fig_campaign_drops.log",
    conda:
        CONDA_ENV
    params:
        library=LIBRARY,
        kind="drops",
    script:
        "../scripts/fig_campaign.py"


rule campaign:
    input:
        rules.campaign_events.output,
        rules.fig_campaign.output,
        rules.fig_campaign_drops.output,
