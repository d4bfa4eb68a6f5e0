#!/usr/bin/env bash
# scripts/slurm/submit on a real single-node Slurm cluster (tests/slurm/cluster.sh, in a fresh
# temp dir that is always stopped and removed on exit) against a local `mocap-render batch`:
#  1. submit --wait --gallery of a 5-clip lossless manifest exits 0; every video, poster and
#     contact sheet is byte-identical to the local batch's, the file sets are the same (the
#     .batch.json records all exist; their contents hold timings, so they are not compared),
#     and index.html shows every poster;
#  4. a manifest with one broken clip: its task fails (submit --wait exits 1 naming it), but the
#     gallery job still runs (afterany) and shows the clip's error beside the good clip;
#  2. submit --chunks 3 --wait (3 chunks per clip, then the join job): the same bytes, and no
#     OUTPUT.parts/ folder is left;
#  3. a slower 4-clip manifest in 2 shards, submitted without --wait: once shard 1 has finished
#     its first clip, that array task is scancel'ed mid-way (it must exit 130 and leave no
#     temporary of the clip it was on) and `scontrol requeue`d; after the array completed, a
#     local re-run over its folder skips every clip (nothing lost), the clip finished before the
#     cancel was not rewritten, no .tmp- file is left, and the outputs equal a local render's.
# Usage: slurm_test.sh MOCAP_RENDER REPO_ROOT. Exit 77 (skip) where the daemons cannot be run: not
# root, a Slurm/munge program missing, or the cluster does not start; with MOCAP_REQUIRE_SLURM=1
# (CI) those fail instead.
set -euo pipefail

[ $# -eq 2 ] || {
    echo "usage: $0 MOCAP_RENDER REPO_ROOT" >&2
    exit 2
}
bin="$(realpath -- "$1")"
repo="$(realpath -- "$2")"
cluster="$repo/tests/slurm/cluster.sh"
submit="$repo/scripts/slurm/submit"
# Everything must be done within DEADLINE_S (well inside CTest's TIMEOUT 300, so that the exit trap
# stops the cluster rather than CTest killing this script and leaving the daemons running).
readonly DEADLINE_S=240

say() { echo "slurm_test: $*"; }
fail() {
    echo "slurm_test: FAIL: $*" >&2
    exit 1
}
# The daemons cannot run here: a skip, or a failure where Slurm is required (CI).
unavailable() {
    if [ "${MOCAP_REQUIRE_SLURM:-0}" = 1 ]; then
        fail "$* (MOCAP_REQUIRE_SLURM=1: Slurm is required here)"
    fi
    echo "slurm_test: SKIP: $*"
    exit 77
}

{ [ -f "$bin" ] && [ -x "$bin" ]; } || fail "not an executable: $bin"
{ [ -x "$cluster" ] && [ -x "$submit" ]; } || fail "no $cluster or $submit"
[ "$(id -u)" -eq 0 ] || unavailable "not root (the test cluster's daemons run as root)"
PATH="$PATH:/usr/local/sbin:/usr/sbin:/sbin" # the daemons live in sbin
missing=()
for cmd in munged slurmctld slurmd sbatch scontrol scancel squeue sinfo python3; do
    command -v "$cmd" >/dev/null || missing+=("$cmd")
done
[ ${#missing[@]} -eq 0 ] ||
    unavailable "not installed: ${missing[*]} (apt-get install slurmctld slurmd slurm-client munge)"
# Run against our cluster only, whatever Slurm job or settings this runs under (cluster.sh's
# SLURM_TEST_* settings aside).
while read -r var; do
    unset "$var"
done < <(compgen -e | grep -E '^(SLURM|SBATCH|SALLOC|SRUN|SQUEUE|SINFO|SCONTROL|SCANCEL)_' |
    grep -v '^SLURM_TEST_' || true)

tmp="$(mktemp -d /tmp/slurm.XXXXXX)" # short: the cluster's unix sockets live in it
w="$tmp/w"
bg_pid="" job=""
dump_logs() {
    local f
    for f in "$w"/*.log "$w"/*/.slurm/*.out "$tmp"/log/slurmctld.log "$tmp"/log/slurmd.log; do
        [ -s "$f" ] || continue
        echo "--- $f" >&2
        tail -n 15 "$f" >&2
    done
}
# On exit, whatever happens: stop the cluster first (nothing, not even a closed stderr, may stop
# that), then show the logs of a failure, then remove the temp dir.
cleanup() {
    local rc=$?
    set +e
    trap - EXIT
    trap '' INT TERM HUP PIPE
    [ -z "$bg_pid" ] || kill "$bg_pid" 2>/dev/null
    wait 2>/dev/null
    "$cluster" stop "$tmp" || echo "slurm_test: cannot stop the cluster in $tmp" >&2
    [ "$rc" -eq 0 ] || [ "$rc" -eq 77 ] || dump_logs
    rm -rf "$tmp"
    exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM HUP

if ! start_log="$("$cluster" start "$tmp" 2>&1)"; then
    echo "$start_log" >&2
    unavailable "tests/slurm/cluster.sh start failed (output above)"
fi
eval "$("$cluster" env "$tmp")"
export MOCAP_RENDER="$bin" MOCAP_SUBMIT_POLL_S=1
say "cluster up in $tmp ($((SECONDS))s)"

# --- The clips and manifests ------------------------------------------------------------------
mkdir -p "$w/clips"
cp "$repo/data/skeleton.asf" "$repo/data/throw.amc" "$repo/data/run.amc" \
    "$repo/data/bvh/figure.bvh" "$w/clips/"
cd "$w"
asf='skeleton = "clips/skeleton.asf"'
cat >m.toml <<EOF
title = "slurm test"
[defaults.output]
width = 128
height = 72
lossless = true

[[clip]]
$asf
motion = "clips/throw.amc"
output = "throw.mkv"

[[clip]]
$asf
motion = "clips/run.amc"
output = "run.mkv"

[[clip]]
$asf
motion = "clips/throw.amc"
output = "slow/throw-half.mkv"
[clip.warp]
steps = [{ speed = 0.5 }]

[[clip]]
skeleton = "clips/figure.bvh"
output = "figure.mkv"

[[clip]]
$asf
motion = "clips/run.amc"
output = "run-rev.mkv"
[clip.warp]
steps = [{ reverse = true }]
EOF
# Slower: a few seconds per clip. Shard 1 of 2 is clips 1 and 3, shard 2 clips 2 and 4.
cat >slow.toml <<EOF
[defaults.output]
width = 320
height = 180
lossless = true
[defaults.warp]
steps = [{ speed = 0.25 }]

[[clip]]
$asf
motion = "clips/throw.amc"
output = "throw-q.mkv"

[[clip]]
$asf
motion = "clips/run.amc"
output = "run-q.mkv"

[[clip]]
$asf
motion = "clips/throw.amc"
output = "throw-qr.mkv"
[clip.warp]
steps = [{ speed = -0.25 }]

[[clip]]
$asf
motion = "clips/run.amc"
output = "run-qr.mkv"
[clip.warp]
steps = [{ speed = -0.25 }]
EOF

# --- Helpers ----------------------------------------------------------------------------------
# files DIR: its files, relative and sorted, less submit's .slurm/ and the gallery.
files() {
    (cd "$1" && find . -path ./.slurm -prune -o -type f ! -path ./index.html -print | sort)
}

# same_outputs REF DIR: the same file set, and every file but the records byte-identical.
same_outputs() {
    local f differ=()
    diff -u <(files "$1") <(files "$2") >&2 || fail "$2 holds other files than $1 (diff above)"
    while read -r f; do
        [[ "$f" == *.batch.json ]] || cmp -s "$1/$f" "$2/$f" || differ+=("$f")
    done < <(files "$1")
    [ ${#differ[@]} -eq 0 ] || fail "$2 differs from $1 in: ${differ[*]}"
}

# field JOB KEY: KEY's value in the first record of `scontrol show job -o JOB`.
field() {
    scontrol show job -o "$1" 2>/dev/null | head -n 1 | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n 1
}

# budget N: N seconds, or fewer: what is left of DEADLINE_S; fails when nothing is.
budget() {
    local left=$((DEADLINE_S - SECONDS))
    [ "$left" -gt 0 ] || fail "out of time (${DEADLINE_S}s)"
    echo $(($1 < left ? $1 : left))
}

# job_summary: the array job's tasks, one word group each.
job_summary() {
    scontrol show job -o "$job" 2>/dev/null |
        grep -oE 'ArrayTaskId=[^ ]+|JobState=[^ ]+|Reason=[^ ]+|Restarts=[^ ]+|ExitCode=[^ ]+' |
        paste -sd ' ' -
}

# wait_until SECONDS WHAT CMD...: polls CMD every 0.2 s; fails naming WHAT after SECONDS.
wait_until() {
    local limit deadline what="$2"
    limit="$(budget "$1")"
    deadline=$((SECONDS + limit))
    shift 2
    until "$@"; do
        [ "$SECONDS" -lt "$deadline" ] ||
            fail "timed out after ${limit}s waiting for $what; array $job: $(job_summary)"
        sleep 0.2
    done
}

# submitted_id KIND FILE: the id submit printed as "KIND ID".
submitted_id() {
    local id
    id="$(sed -n "s/^$1 \([0-9][0-9]*\)\$/\1/p" "$2")"
    [ -n "$id" ] || fail "submit printed no '$1 ID' line: $(cat "$2")"
    echo "$id"
}

# --- 1. The local reference and submit --wait --gallery ---------------------------------------
timeout --foreground "$(budget 60)" "$bin" batch m.toml -o local -q || fail "local batch m.toml exited $?"
n_local="$(files local | wc -l)"
[ "$n_local" -eq 20 ] || fail "the local batch wrote $n_local files, not 5 x (video, poster, sheet, record)"
say "local batch: 5 clips, $n_local files ($((SECONDS))s)"

timeout --foreground "$(budget 120)" "$submit" m.toml out --shards 5 --wait --gallery >ids1.txt \
    2>submit1.log || fail "submit m.toml out --shards 5 --wait --gallery exited $? (124: timed out)"
submitted_id array ids1.txt >/dev/null
submitted_id gallery ids1.txt >/dev/null
same_outputs local out
[ -s out/index.html ] || fail "no out/index.html"
while read -r f; do
    grep -qF "${f#./}" out/index.html || fail "out/index.html does not show ${f#./}"
done < <(files local | grep '\.poster\.png$')
say "submit --wait --gallery: 5 tasks + gallery job, outputs byte-identical, index.html ($((SECONDS))s)"

# --- 2. Chunks --------------------------------------------------------------------------------
timeout --foreground "$(budget 120)" "$submit" m.toml out2 --chunks 3 --wait >ids2.txt 2>submit2.log ||
    fail "submit m.toml out2 --chunks 3 --wait exited $? (124: timed out)"
submitted_id join ids2.txt >/dev/null
parts="$(find out2 -name '*.parts')"
[ -z "$parts" ] || fail "chunk folders left after the join: $parts"
same_outputs local out2
say "submit --chunks 3 --wait: 3 chunk tasks + join job, outputs byte-identical, no .parts ($((SECONDS))s)"

# --- 3. Cancel a running task mid-way, requeue it ---------------------------------------------
timeout --foreground "$(budget 60)" "$submit" slow.toml out3 --shards 2 >ids3.txt 2>submit3.log ||
    fail "submit slow.toml out3 --shards 2 exited $?"
job="$(submitted_id array ids3.txt)"
task="${job}_1"
first_done() {
    [ "$(field "$task" JobState)" = RUNNING ] && [ -f out3/throw-q.mkv.batch.json ]
}
wait_until 120 "task $task to finish its first clip" first_done
[ ! -e out3/throw-qr.mkv.batch.json ] || fail "task $task finished its shard before the cancel"
kept_before="$(stat -c '%i %y %s' out3/throw-q.mkv)"
scancel "$task"
cancelled() {
    [ "$(field "$task" JobState)" = CANCELLED ] && [ "$(field "$task" ExitCode)" = 130:0 ]
}
wait_until 30 "task $task to be CANCELLED with exit 130 (interrupted)" cancelled
left="$(find out3 -name '.throw-qr*.tmp-*')"
[ -z "$left" ] || fail "the cancelled task left its temporary: $left"
scontrol requeue "$task" || fail "scontrol requeue $task exited $?"
say "cancelled task $task mid-way (exit 130) and requeued it ($((SECONDS))s)"

# The local reference of the slow manifest, rendered while the requeued task waits cred_expire.
timeout --foreground "$(budget 120)" "$bin" batch slow.toml -o local3 -q &
bg_pid=$!

# all_done: both tasks COMPLETED (task 1 after its restart), none waiting.
all_done() {
    local lines
    lines="$(scontrol show job -o "$job" 2>/dev/null)" || return 1
    [ "$(grep -c 'JobState=' <<<"$lines")" -eq 2 ] || return 1
    ! grep -v 'JobState=COMPLETED' <<<"$lines" | grep -q . || return 1
    local restarts
    restarts="$(field "$task" Restarts)"
    [ "${restarts:-0}" -ge 1 ]
}
# A task that failed fails the test now rather than at the deadline.
done_or_failed() {
    all_done || job_summary | grep -qE 'JobState=(FAILED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL)'
}
wait_until 180 "array $job to complete after the requeue" done_or_failed
all_done || fail "a task failed; array $job: $(job_summary)"
for t in 1 2; do
    [ "$(field "${job}_$t" ExitCode)" = 0:0 ] || fail "task ${job}_$t exit $(field "${job}_$t" ExitCode)"
done
[ "$(field "${job}_2" Restarts)" = 0 ] || fail "task ${job}_2 was restarted too"
rc=0
wait "$bg_pid" || rc=$?
bg_pid=""
[ "$rc" -eq 0 ] || fail "local batch slow.toml exited $rc"
say "requeued task $task completed after a restart ($((SECONDS))s)"

timeout --foreground "$(budget 60)" "$bin" batch slow.toml -o out3 --json >rerun.json 2>rerun.log ||
    fail "re-run over out3 exited $?"
python3 - rerun.json <<'EOF' || fail "the re-run over out3 did not skip every clip (above)"
import json, sys
clips = json.load(open(sys.argv[1]))["clips"]
not_skipped = [f'{c["name"]}: {c["status"]}' for c in clips if c["status"] != "skipped"]
if len(clips) != 4 or not_skipped:
    sys.exit(f"{len(clips)} clips; not skipped: {not_skipped}")
EOF
[ "$(stat -c '%i %y %s' out3/throw-q.mkv)" = "$kept_before" ] ||
    fail "out3/throw-q.mkv, finished before the cancel, was rewritten by the requeued task"
tmps="$(find out3 -name '*.tmp-*')"
[ -z "$tmps" ] || fail "temporaries left in out3: $tmps"
same_outputs local3 out3
say "re-run over out3 skipped all 4 clips; no temporaries; outputs byte-identical ($((SECONDS))s)"

# --- 4. A broken clip fails its task, not the gallery ------------------------------------------
printf ':FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0\n' >clips/broken.amc
cat >broken.toml <<EOF
[defaults.output]
width = 128
height = 72
lossless = true
[[clip]]
$asf
motion = "clips/broken.amc"
output = "broken.mkv"
[[clip]]
$asf
motion = "clips/run.amc"
output = "run.mkv"
EOF
rc=0
timeout --foreground "$(budget 90)" "$submit" broken.toml out4 --shards 2 --wait --gallery \
    >ids4.txt 2>submit4.log || rc=$?
[ "$rc" -eq 1 ] || fail "submit broken.toml --wait exited $rc (expected 1: a task failed a clip)"
grep -q 'FAILED' submit4.log || fail "submit --wait did not name the failed task: $(cat submit4.log)"
[ -s out4/index.html ] || fail "no gallery after one broken clip (the final job must still run)"
grep -q 'failed: .*broken.amc:4:' out4/index.html || fail "the gallery does not show the broken clip"
cmp -s local/run.mkv out4/run.mkv || fail "out4/run.mkv differs from the local batch's"
say "a broken clip: its task failed (submit exit 1), the gallery ran and lists it ($((SECONDS))s)"
say "PASS in ${SECONDS}s"
