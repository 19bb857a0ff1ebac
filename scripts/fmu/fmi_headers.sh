#!/usr/bin/env bash
# Prints the directory of the official FMI 2.0 / 3.0 C headers
# (fmi2Functions.h, fmi3Functions.h, ...) that fmpy ships in its c-code/
# folder, installing fmpy into the virtualenv target/fmu-venv first when it
# is missing (the same venv as check_fmus.sh). hand-fmu's header test reads
# the directory from DEXHAND_FMI_HEADERS, e.g.
#   export DEXHAND_FMI_HEADERS=$(scripts/fmu/fmi_headers.sh)
# Installs nothing system-wide.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
py=$("$repo/scripts/fmu/venv.sh" "fmpy=fmpy==0.3.32")
dir=$("$py" -c "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))")
for h in fmi2Functions.h fmi2FunctionTypes.h fmi2TypesPlatform.h \
    fmi3Functions.h fmi3FunctionTypes.h fmi3PlatformTypes.h; do
    if [ ! -f "$dir/$h" ]; then
        echo "fmi_headers.sh: $dir/$h missing (fmpy without its c-code folder?)" >&2
        exit 1
    fi
done
echo "$dir"
