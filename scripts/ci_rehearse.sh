#!/usr/bin/env bash
# Rehearses CI before a merge: clones the committed HEAD into a scratch folder with ../shared
# beside it (as CI sees the checkout), runs .ci/run there and prints how long it took.
# Uncommitted changes are not part of the rehearsal. docs/ci.md has the measured times.
#   bash scripts/ci_rehearse.sh          # with this machine's ccache (~15 min when warm)
#   bash scripts/ci_rehearse.sh --cold   # with a new, empty ccache, as on a fresh machine
#   CCACHE_DIR=DIR bash scripts/ci_rehearse.sh   # with the cache DIR (e.g. the --cold one)
# The scratch folder is removed when CI passes and kept (its path printed) when it fails; the
# log stays in /tmp/lintel-ci.*.log either way.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$(pwd)
shared=$(realpath ../shared 2>/dev/null || true)
[ -d "$shared" ] || { echo "ci_rehearse: no ../shared beside $repo" >&2; exit 2; }

scratch=$(mktemp -d /tmp/lintel-ci.XXXXXX)
git clone -q --no-hardlinks "$repo" "$scratch/main"
ln -s "$shared" "$scratch/shared"
if [ "${1:-}" = --cold ]; then
  # Kept afterwards: CCACHE_DIR=<it> bash scripts/ci_rehearse.sh is then the warm re-run.
  CCACHE_DIR=$(mktemp -d /tmp/lintel-ci-ccache.XXXXXX)
  export CCACHE_DIR
fi
echo "ci_rehearse: $(git -C "$scratch/main" log -1 --format='%h %s') in $scratch/main" \
     "(ccache: ${CCACHE_DIR:-default})" >&2
started=$(date +%s)
set +e
bash "$scratch/main/.ci/run" 2>&1 | tee "$scratch.log"
status=${PIPESTATUS[0]}
set -e
seconds=$(($(date +%s) - started))
echo "ci_rehearse: .ci/run exited $status after $((seconds / 60)) min $((seconds % 60)) s" \
     "(log: $scratch.log)" >&2
if [ "$status" -eq 0 ]; then rm -rf "$scratch"; else echo "ci_rehearse: kept $scratch" >&2; fi
exit "$status"
