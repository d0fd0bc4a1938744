# A test campaign (Sec. 5 for many recordings, and a noise test as SAE J2521 counts squeal): one job per recording
# of the recording sheet. An acceleration record's job finds its squeal events (Sec. 5); a sound-pressure record's
# judges its brake applications. Events and applications are gathered and matched to the mode sheet's onset
# frequencies; the occurrence over the test; four figures.


wildcard_constraints:
    recording="|".join(re.escape(r) for r in RECORDINGS),


rule campaign_stand_in:
    output:
        [r.path for r in RECORDINGS.values()],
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
        record=record(
            RESULTS.recordings("{recording}/events.csv"), recording=EVENT_RECORDINGS
        ),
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
            RESULTS.recordings("{recording}/events.csv"), recording=EVENT_RECORDINGS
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


rule recording_applications:
    input:
        lambda wildcards: RECORDINGS[wildcards.recording].path,
    output:
        RESULTS.recordings("{recording}/applications.csv"),
        record=record(
            RESULTS.recordings("{recording}/applications.csv"),
            recording=NOISE_RECORDINGS,
        ),
    log:
        RESULTS.log("recordings/{recording}_applications"),
    conda:
        CONDA_ENV
    threads: SPECS.campaign.threads_per_job
    resources:
        mem_mb=SPECS.campaign.mem_mb_per_job,
        runtime=SPECS.campaign.runtime_min_per_job,
    params:
        specs=lambda wildcards: specs(
            "campaign", recording=RECORDINGS[wildcards.recording]
        ),
    script:
        "../scripts/recording_applications.py"


rule campaign_applications:
    input:
        applications=expand(
            RESULTS.recordings("{recording}/applications.csv"),
            recording=NOISE_RECORDINGS,
        ),
        mode_sheet=SPECS.mode_sheet.path,
    output:
        RESULTS.campaign("applications.csv"),
        record=record(RESULTS.campaign("applications.csv")),
    log:
        RESULTS.log("campaign_applications"),
    conda:
        CONDA_ENV
    params:
        specs=specs("campaign"),
        given={r.name: r.mode for r in RECORDINGS.values() if r.mode is not None},
    script:
        "../scripts/campaign_applications.py"


rule campaign_occurrence:
    input:
        RESULTS.campaign("applications.csv"),
    output:
        RESULTS.campaign("occurrence.csv"),
        record=record(RESULTS.campaign("occurrence.csv")),
    log:
        RESULTS.log("campaign_occurrence"),
    conda:
        CONDA_ENV
    params:
        specs=specs("campaign"),
    script:
        "../scripts/campaign_occurrence.py"


rule fig_noise_matrix:
    input:
        applications=RESULTS.campaign("applications.csv"),
        occurrence=RESULTS.campaign("occurrence.csv"),
        mode_sheet=SPECS.mode_sheet.path,
    output:
        **figure_outputs("fig_noise_matrix"),
    log:
        RESULTS.log("fig_noise_matrix"),
    conda:
        CONDA_ENV
    params:
        specs=specs("campaign"),
        kind="matrix",
    script:
        "../scripts/fig_noise.py"


use rule fig_noise_matrix as fig_occurrence with:
    output:
        **figure_outputs("fig_occurrence"),
    log:
        RESULTS.log("fig_occurrence"),
    params:
        specs=specs("campaign"),
        kind="occurrence",


rule campaign:
    input:
        rules.campaign_events.output,
        rules.fig_campaign.output,
        rules.fig_campaign_drops.output,
        rules.campaign_occurrence.output,
        rules.fig_noise_matrix.output,
        rules.fig_occurrence.output,
