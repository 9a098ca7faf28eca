#!/bin/sh
# usage: rank_file_limit.sh RANK BLOCKS COMMAND [ARGS...]
# Runs COMMAND (as an MPI rank under mpirun) with a file-size limit of
# BLOCKS (`ulimit -f`: 512 B in dash, Debian's sh) on rank RANK only,
# SIGXFSZ ignored: that rank's writes past the limit fail with EFBIG, as on
# a full disk, and the others write as usual.
rank=$1 blocks=$2
shift 2
trap '' XFSZ
if [ "${OMPI_COMM_WORLD_RANK:-0}" = "$rank" ]; then
  ulimit -f "$blocks"
fi
exec "$@"
