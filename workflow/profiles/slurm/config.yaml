# Run the workflow on a SLURM cluster (snakemake-executor-plugin-slurm, pinned in
# pyproject.toml), e.g. the paper-scale profile:
#
#   snakemake --workflow-profile workflow/profiles/slurm --config profile=full
#
# Every simulation becomes one SLURM job; the judgements (rule group `analysis`) go
# 20 to a job, and the figures and tables run on the submitting node (localrules).
# The repository (with its .venv, made by `make`) must be on a file system the nodes
# share, or add `software-deployment-method: conda` to use workflow/envs/mifluid.yaml.
# Set your account and partition here or on the command line:
#   --default-resources slurm_account=ACCOUNT slurm_partition=PARTITION
#
# A case too large for one node runs in LAMMPS with MPI: `engine: lammps` on its variant in
# config/config.yaml (or on the profile, for all), e.g. every E3_street variant of the full
# profile, one SLURM job each on `threads` MPI ranks (raise the profile's threads and
# cpus_per_task below together):
#   snakemake --workflow-profile workflow/profiles/slurm \
#     --config profile=full 'only_experiments=[E3_street]'
# The job writes the deck beside its result, runs mpirun -np THREADS lmp, imports the dump
# (mifluid import) and removes the deck; what LAMMPS runs by its nearest equivalent (the
# forcing) is named in the result's lammps_approximations.
executor: slurm
jobs: 100                    # jobs queued at once
latency-wait: 60             # shared file systems show outputs late
retries: 1
default-resources:
  runtime: 60                # minutes
  mem_mb: 4000
  cpus_per_task: 1
set-resources:
  simulate:
    runtime: 120
    cpus_per_task: 2         # matches the full profile's `threads`
group-components:
  - analysis=20              # judge jobs bundled 20 to a SLURM job
