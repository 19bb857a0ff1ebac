#!/usr/bin/env bash
# Usage: scripts/view/browser_tests.sh
# The checks of the 3D view's front end (hand-view/web): its lint (eslint)
# and its tests (node --test): unit tests of the page's modules, and browser
# tests that render the pages of the built `dexhand` (target/release, or
# $DEXHAND_BIN) in headless Chromium with software WebGL (the flags are
# documented in hand-view/web/test/harness.js). Screenshots and pages are
# kept in target/view-tests/.
#
# Installs what is missing first: Debian's chromium and Node.js
# (scripts/view/install_browser.sh, apt-get), then the pinned npm packages
# of hand-view/web/package-lock.json (`npm ci` into
# hand-view/web/node_modules).
set -euo pipefail
cd "$(dirname "$0")/../.."

./scripts/view/install_browser.sh

cd hand-view/web
npm ci --no-audit --no-fund --loglevel=error
npm run --silent lint
npm test
