# Snakemake 7 profile for a Slurm cluster (Debian's snakemake 7.21 has the --slurm executor):
#   snakemake -s studies/Snakefile --profile studies/profiles/slurm all
# Each point is one batch job with the rule's threads as cpus and its runtime estimate
# (studies/campaign.py: 3x the cost model, at least 10 min) as the time limit. Set the account
# and partition of your cluster below (or on the command line with --default-resources).
# A job past its limit gets SIGTERM: sphlub writes its checkpoint and exits, the point stays
# incomplete, and the next invocation resumes it from the checkpoint (--rerun-incomplete).
slurm: true
jobs: 200
default-resources:
  - slurm_account=CHANGE_ME
  - slurm_partition=CHANGE_ME
  - mem_mb=4000
rerun-incomplete: true
rerun-triggers: mtime
keep-going: true
latency-wait: 60
retries: 2
printshellcmds: true
