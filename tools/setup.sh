#!/usr/bin/env bash
# Sets Prism up on a Debian bookworm machine and runs a job:
#   tools/setup.sh            install what is missing, build (release), render the bundled default scene
#   tools/setup.sh --test     install what is missing, build, run the whole test suite (what CI runs)
#   tools/setup.sh --build    install and build only
# Options: --preset release|debug|asan (default release).
# Idempotent: packages already installed are skipped, apt-get update runs at most once, the build is incremental.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

job=run
preset=release
while [ $# -gt 0 ]; do
  case "$1" in
    --test) job=test ;;
    --build) job=build ;;
    --preset) preset="$2"; shift ;;
    --preset=*) preset="${1#--preset=}" ;;
    -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)

# --- 1. Debian packages (the one list: tools/packages.txt) -------------------------------------------------
missing=()
while read -r pkg; do
  case "$pkg" in ''|'#'*) continue ;; esac
  # Node.js may come from elsewhere on the machine: any working node + npm will do for the interop test.
  if { [ "$pkg" = nodejs ] || [ "$pkg" = npm ]; } && command -v "${pkg/nodejs/node}" >/dev/null 2>&1; then continue; fi
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'ok installed' || missing+=("$pkg")
done < tools/packages.txt
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# --- 2. npm package for the independent KTX2 check (pinned by tests/interop/package-lock.json) ---------------
if [ "$job" = test ] && [ ! -d tests/interop/node_modules/ktx-parse ]; then
  echo "setup: installing the ktx-parse npm package for the KTX2 interop test"
  (cd tests/interop && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
fi

# --- 3. Configure and build ----------------------------------------------------------------------------------
extra=()
[ "${CI:-}" = true ] && extra+=(-DPRISM_WERROR=ON)
start=$(date +%s)
cmake --preset "$preset" "${extra[@]}" >/dev/null
cmake --build --preset "$preset"
echo "setup: build ($preset) took $(( $(date +%s) - start )) s"

bin="build/$preset/bin"
case "$job" in
  build) ;;
  test)
    ctest --preset "$preset"
    ;;
  run)
    # The main job: the bundled default scene (procedural spheres, floor and studio environment; no downloads).
    scene=renderer/scene/default/default.json
    out=build/out/default.png
    mkdir -p build/out
    "$bin/prism-render" "$scene" -o "$out" --stats
    echo "setup: rendered $scene into $out"
    ;;
esac
