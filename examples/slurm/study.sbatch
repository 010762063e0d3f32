#!/bin/bash
# A shakebox study over Slurm (docs/mpi.md): rank 0 hands out the runs and
# analyses at the end, the other 40 ranks run one job each at a time.
# Submit from the checkout on a shared filesystem:  sbatch examples/slurm/study.sbatch
# Size --ntasks and --time first:
#   build/shakebox study studies/rise-vs-radius.toml -o "$OUT" --plan --ranks 41
#SBATCH --job-name=rise-vs-radius
#SBATCH --ntasks=41
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=1G
#SBATCH --time=04:00:00
#SBATCH --output=rise-vs-radius-%j.log
set -euo pipefail
# The output folder and its cache must be on a filesystem every node sees.
OUT=${OUT:-$HOME/shakebox-studies/rise-vs-radius}
# Open MPI under srun needs Slurm's PMIx (or PMI2): `srun --mpi=list` shows them.
srun --mpi="${SHAKEBOX_SRUN_MPI:-pmix}" build/shakebox study studies/rise-vs-radius.toml -o "$OUT"
# A time limit or a lost node: submit again; finished runs come from the
# cache and a run cut short resumes from its checkpoint.
