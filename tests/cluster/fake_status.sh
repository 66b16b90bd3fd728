#!/usr/bin/env bash
# A stand-in for a SLURM status query, for tests: running, success or failed.
dir="${FAKE_CLUSTER_DIR:?set FAKE_CLUSTER_DIR}"
rc="$dir/$1.rc"
if [ ! -f "$rc" ]; then echo running
elif [ "$(cat "$rc")" = 0 ]; then echo success
else echo failed
fi
