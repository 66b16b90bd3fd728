#!/usr/bin/env bash
# A stand-in for sbatch, for tests: run the jobscript (the last argument) as its
# own process in the background, record it in $FAKE_CLUSTER_DIR/submitted.log
# (its first target, how many jobs it runs, the other arguments), and print a job id.
set -euo pipefail
jobscript="${@: -1}"
dir="${FAKE_CLUSTER_DIR:?set FAKE_CLUSTER_DIR}"
mkdir -p "$dir"
id="job$(date +%s%N)$$"
target=$(grep -o -- "--target-jobs [^ ]*" "$jobscript" | head -n 1 || true)
jobs=$(grep -o -- "--target-jobs .* --allowed-rules" "$jobscript" | grep -o "[a-z_]*:variant=" | wc -l)
echo "$id $target jobs=$jobs ${*:1:$#-1}" >> "$dir/submitted.log"
# the exit code is written under a temporary name and renamed: a status query
# must never read a created but still empty .rc file (it would say "failed")
setsid bash -c 'bash "$1" > "$2/$3.out" 2>&1; echo $? > "$2/$3.rc.tmp"; mv "$2/$3.rc.tmp" "$2/$3.rc"' \
    _ "$jobscript" "$dir" "$id" \
    < /dev/null > /dev/null 2>&1 &
echo "$id"
