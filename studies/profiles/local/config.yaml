# Snakemake 7 profile for one machine:
#   snakemake -s studies/Snakefile --profile studies/profiles/local fig3_top
# Points are run one per core (lubrication dynamics is single-threaded; an SPH point takes
# 2 threads). A stopped campaign resumes where it stopped.
cores: 2
rerun-incomplete: true
rerun-triggers: mtime
keep-going: true
printshellcmds: false
