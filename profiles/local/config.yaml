# snakemake --profile profiles/local : everything on this machine.
cores: all
rerun-incomplete: true
printshellcmds: false
