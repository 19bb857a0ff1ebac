#!/usr/bin/env bash
# The third-party files the tests read (hand models under models/, EMG
# recordings under data/), listed in scripts/shared_manifest.tsv with their
# SHA-256 and their public origin at a pinned commit.
#
#   scripts/fetch_shared.sh [DIR]           download the missing files into DIR
#                                           (default: ../shared beside the
#                                           checkout), then verify all of them
#   scripts/fetch_shared.sh --verify [DIR]  only verify (no network); DIR
#                                           defaults to scripts/shared_dir.sh's
#
# Verification fails, naming the file, when a listed file is missing or its
# SHA-256 differs. Files whose origin the manifest gives as `unknown` cannot
# be downloaded: the script lists them and exits 1 unless they are already
# there (copy them from a machine that has ../shared). Downloads need curl
# and network access to raw.githubusercontent.com; the development machine
# of this project has neither, so the download half is untested there, and
# the test suite runs the verification half on ../shared
# (tests/src/lib.rs: the shared manifest test).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
manifest="$repo/scripts/shared_manifest.tsv"

verify_only=false
if [ "${1:-}" = "--verify" ]; then
    verify_only=true
    shift
fi
if [ $# -gt 0 ]; then
    dir=$1
elif $verify_only; then
    dir=$("$repo/scripts/shared_dir.sh")
else
    dir=$(dirname "$repo")/shared
fi

sha256_of() { sha256sum "$1" | cut -d' ' -f1; }

if ! $verify_only; then
    unfetchable=()
    while IFS=$'\t' read -r sum path origin; do
        [ -e "$dir/$path" ] && continue
        if [ "$origin" = "unknown" ]; then
            unfetchable+=("$path")
            continue
        fi
        mkdir -p "$(dirname "$dir/$path")"
        echo "fetch_shared.sh: $path <- $origin"
        curl --fail --silent --show-error --location -o "$dir/$path.part" "$origin"
        mv "$dir/$path.part" "$dir/$path"
    done < <(grep -v '^#' "$manifest")
    if [ ${#unfetchable[@]} -gt 0 ]; then
        echo "fetch_shared.sh: no known origin for these files; copy them into $dir:" >&2
        printf '  %s\n' "${unfetchable[@]}" >&2
        exit 1
    fi
fi

bad=0
count=0
while IFS=$'\t' read -r sum path _origin; do
    count=$((count + 1))
    if [ ! -f "$dir/$path" ]; then
        echo "fetch_shared.sh: $dir/$path is missing" >&2
        bad=$((bad + 1))
    elif [ "$(sha256_of "$dir/$path")" != "$sum" ]; then
        echo "fetch_shared.sh: $dir/$path has SHA-256 $(sha256_of "$dir/$path"), expected $sum" >&2
        bad=$((bad + 1))
    fi
done < <(grep -v '^#' "$manifest")
if [ "$bad" -gt 0 ]; then
    echo "fetch_shared.sh: $bad of $count files missing or different in $dir" >&2
    exit 1
fi
echo "fetch_shared.sh: the $count files of the manifest in $dir match their SHA-256"
