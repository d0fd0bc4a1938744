# squeal-delay: reproduce and extend Chen, Liu, Jin, Zhou (2008),
# "Stability analysis of a squealing vibration model with time delay", J. Sound Vib. 311, 516-536.
#
#   snakemake --cores all            everything, ending in results/report/report.html
#   snakemake --cores 1 table1       one target (see README for the list)
#
# The config is validated against workflow/schemas/config.schema.yaml (the only source of defaults) and
# turned into typed specs once, in workflow/rules/common.smk, before any job starts.

from snakemake.utils import min_version

# the executor plugins, the `--sdm` spelling and the report's categories need Snakemake 9
min_version("9.0")


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/stability.smk"
include: "workflow/rules/sensitivity.smk"
include: "workflow/rules/modes.smk"
include: "workflow/rules/simulation.smk"
include: "workflow/rules/disappearance.smk"
include: "workflow/rules/timefreq.smk"
include: "workflow/rules/maps.smk"
include: "workflow/rules/orbits.smk"
include: "workflow/rules/campaign.smk"
include: "workflow/rules/coupled.smk"
include: "workflow/rules/coupled_maps.smk"
include: "workflow/rules/coupled_orbits.smk"
include: "workflow/rules/scorecard.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        rules.table1.input,
        rules.fig_unstable_count.output,
        rules.fig07.output,
        rules.fig08.output,
        rules.fig09.output,
        rules.fig10.output,
        rules.fig14.output,
        rules.chart_tau_coupling.output,
        rules.chart_tau_frequency.output,
        rules.sweep_all.input,
        rules.modes.input,
        rules.fig12.output,
        rules.fig13.output,
        rules.fig16.output,
        rules.fig17.output,
        rules.fig19.output,
        rules.fig20.output,
        rules.fig_delay_rising.output,
        rules.fig21.output,
        rules.fig22.output,
        rules.fig23.output,
        rules.tf_comparison.output,
        rules.map_amplitude.output,
        rules.map_frequency.output,
        rules.orbits.input,
        rules.campaign.input,
        rules.coupled.input,
        rules.scorecard.output,
        all_records(),
        "results/report/report.html",
