#!/usr/bin/env bash
# The third-party files the tests and benches read (hand models under
# models/, EMG recordings under data/), listed in scripts/shared_manifest.tsv
# with their SHA-256 and their public origin at a pinned commit.
#
#   scripts/fetch_shared.sh [DIR]           download the missing files into DIR
#                                           (default: ../shared beside the
#                                           checkout, where the tests look),
#                                           then verify all of them
#   scripts/fetch_shared.sh --verify [DIR]  only verify (no network); DIR
#                                           defaults to scripts/shared_dir.sh's
#
# DEXHAND_FETCH_BASE=URL fetches each file from URL/<path of the manifest>
# instead of its origin: a mirror of the folder, e.g. file:///srv/shared or
# http://127.0.0.1:8000 (a `python3 -m http.server` in a copy of it).
#
# A download whose SHA-256 differs from the manifest's is refused (named,
# not kept). Verification fails, naming the file, when a listed file is
# missing or its SHA-256 differs. Needs curl and sha256sum.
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
    base=${DEXHAND_FETCH_BASE:-}
    fetched=0
    refused=0
    while IFS=$'\t' read -r sum path origin; do
        [ -e "$dir/$path" ] && continue
        url=$origin
        [ -n "$base" ] && url=${base%/}/$path
        mkdir -p "$(dirname "$dir/$path")"
        echo "fetch_shared.sh: $path <- $url"
        if ! curl --fail --silent --show-error --location -o "$dir/$path.part" "$url"; then
            rm -f "$dir/$path.part"
            echo "fetch_shared.sh: downloading $url failed" >&2
            refused=$((refused + 1))
            continue
        fi
        got=$(sha256_of "$dir/$path.part")
        if [ "$got" != "$sum" ]; then
            rm -f "$dir/$path.part"
            echo "fetch_shared.sh: $url has SHA-256 $got, expected $sum: not kept" >&2
            refused=$((refused + 1))
            continue
        fi
        mv "$dir/$path.part" "$dir/$path"
        fetched=$((fetched + 1))
    done < <(grep -v '^#' "$manifest")
    echo "fetch_shared.sh: $fetched files downloaded into $dir, $refused refused"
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
    $verify_only && echo "fetch_shared.sh: \`$repo/scripts/fetch_shared.sh $dir\` downloads them" >&2
    exit 1
fi
echo "fetch_shared.sh: the $count files of the manifest in $dir match their SHA-256"
