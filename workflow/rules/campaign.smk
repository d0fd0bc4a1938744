# A test campaign (Sec. 5 for many recordings): one job per recording of the recording sheet finds its squeal
# events; the events are gathered and matched to the mode sheet's onset frequencies; two figures.


wildcard_constraints:
    recording="|".join(re.escape(r) for r in RECORDINGS),


rule campaign_stand_in:
    output:
        [f"{STAND_IN_FOLDER}/{file}" for _, file, *_ in STAND_IN_CAMPAIGN],
        sheet=f"{STAND_IN_FOLDER}/recordings.tsv",
    log:
        RESULTS.log("campaign_stand_in"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
    script:
        "../scripts/campaign_stand_in.py"


rule recording_events:
    input:
        lambda wildcards: RECORDINGS[wildcards.recording].path,
    output:
        RESULTS.recordings("{recording}/events.csv"),
        record=record(RESULTS.recordings("{recording}/events.csv")),
    log:
        RESULTS.log("recordings/{recording}"),
    conda:
        CONDA_ENV
    threads: SPECS.campaign.threads_per_job
    resources:
        mem_mb=SPECS.campaign.mem_mb_per_job,
        runtime=SPECS.campaign.runtime_min_per_job,
    params:
        specs=lambda wildcards: specs(
            "timefreq", "campaign", recording=RECORDINGS[wildcards.recording]
        ),
    script:
        "../scripts/recording_events.py"


rule campaign_events:
    input:
        events=expand(
            RESULTS.recordings("{recording}/events.csv"), recording=RECORDINGS
        ),
        mode_sheet=SPECS.mode_sheet.path,
    output:
        RESULTS.recordings("events.csv"),
        record=record(RESULTS.recordings("events.csv")),
    log:
        RESULTS.log("campaign_events"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
        given={r.name: r.mode for r in RECORDINGS.values() if r.mode is not None},
    script:
        "../scripts/campaign_events.py"


rule fig_campaign:
    input:
        events=RESULTS.recordings("events.csv"),
        mode_sheet=SPECS.mode_sheet.path,
    output:
        **figure_outputs("fig_campaign"),
    log:
        RESULTS.log("fig_campaign"),
    conda:
        CONDA_ENV
    params:
        specs=specs(),
        kind="frequency",
    script:
        "../scripts/fig_campaign.py"


use rule fig_campaign as fig_campaign_drops with:
    output:
        **figure_outputs("fig_campaign_drops"),
    log:
        RESULTS.log("fig_campaign_drops"),
    params:
        kind="drops",


rule campaign:
    input:
        rules.campaign_events.output,
        rules.fig_campaign.output,
        rules.fig_campaign_drops.output,
