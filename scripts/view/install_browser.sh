#!/usr/bin/env bash
# Usage: scripts/view/install_browser.sh
# Installs what the 3D view's browser tests need when it is missing:
# Debian's chromium (playwright-core drives /usr/bin/chromium, or
# $CHROMIUM, and never downloads a browser) and Node.js with npm, by
# apt-get. Installs nothing when both are on the PATH.
set -euo pipefail

missing=()
command -v "${CHROMIUM:-chromium}" >/dev/null || missing+=(chromium)
command -v npm >/dev/null || missing+=(nodejs npm)
if ((${#missing[@]})); then
    echo "installing ${missing[*]} (apt-get)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi
