#!/usr/bin/env bash
# Prints the folder of third-party data (hand models, EMG recordings, the FMU
# checker): $DEXHAND_SHARED when set, else the first `shared/` beside an
# ancestor of the repository (../shared/ of a checkout). The one locator of
# the scripts; tests use dexhand_tests::shared_path (same rule), the browser
# tests hand-view/web/test/harness.js (same rule). Exits 1 naming both places
# when neither holds the folder.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ -n "${DEXHAND_SHARED:-}" ]; then
    [ -d "$DEXHAND_SHARED" ] || { echo "shared_dir.sh: DEXHAND_SHARED=$DEXHAND_SHARED is not a folder" >&2; exit 1; }
    (cd "$DEXHAND_SHARED" && pwd)
    exit 0
fi
dir=$repo
while [ "$dir" != "/" ]; do
    if [ -d "$dir/shared/models" ]; then
        echo "$dir/shared"
        exit 0
    fi
    dir=$(dirname "$dir")
done
echo "shared_dir.sh: no shared/ beside $repo or its ancestors; set DEXHAND_SHARED" >&2
exit 1
