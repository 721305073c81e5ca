#!/usr/bin/env bash
# Tandem's one set-up script. On a fresh Debian 12 machine:
#   ./tandem.sh run    install what is missing, build, start the workstation on the default scene
#   ./tandem.sh test   install what is missing, build, run every test (what .ci/run calls)
# Other verbs: install, build, bench, asan (build + test under address/undefined sanitizers),
# lint (clang-format check + clang-tidy), help.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$ROOT"
JOBS="${TANDEM_JOBS:-2}"

# Debian packages the build, the tests and the browser tests need.
DEBIAN_PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev libassimp-dev liburdfdom-dev libtinyxml-dev
  libpcl-dev libopencv-dev libbullet-dev libompl-dev liboctomap-dev libdynamicedt3d-dev
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri libgles-dev
  libpng-dev libturbojpeg0-dev libsqlite3-dev sqlite3
  libcpp-httplib-dev libssl-dev zlib1g-dev libbrotli-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libpocketsphinx-dev libsphinxbase-dev pocketsphinx-en-us libsndfile1-dev libsamplerate0-dev espeak-ng
  clang-format clang-tidy
  chromium
)

log() { printf '\033[1;34m[tandem]\033[0m %s\n' "$*" >&2; }

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi
}

install_packages() {
  local missing=()
  for p in "${DEBIAN_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  # Node.js may come from elsewhere than Debian (nodesource bundles npm, and conflicts with
  # Debian's npm package): install Debian's only when the commands are missing.
  command -v node >/dev/null || missing+=(nodejs)
  command -v npm >/dev/null || missing+=(npm)
  if [ "${#missing[@]}" -gt 0 ]; then
    log "installing Debian packages: ${missing[*]}"
    as_root apt-get update -q
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
  install_npm web
  install_npm tests/browser
}

# npm packages are locked by package-lock.json; `npm ci` installs exactly those.
install_npm() {
  local dir="$1"
  [ -f "$dir/package.json" ] || return 0
  if [ ! -d "$dir/node_modules" ] || [ "$dir/package-lock.json" -nt "$dir/node_modules" ]; then
    log "installing npm packages in $dir"
    if [ -f "$dir/package-lock.json" ]; then
      (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
    else
      (cd "$dir" && npm install --no-audit --no-fund --loglevel=error)
    fi
    touch "$dir/node_modules"
  fi
}

build() {
  local preset="${1:-default}"
  log "configuring ($preset)"
  cmake --preset "$preset" >/dev/null
  log "building ($preset, -j$JOBS)"
  cmake --build --preset "$preset" -j "$JOBS"
}

bin_dir() { if [ "${1:-default}" = asan ]; then echo build-asan; else echo build; fi; }

run_tests() {
  local preset="${1:-default}"
  local dir; dir="$(bin_dir "$preset")"
  log "checking web code types"
  (cd web && npm run --silent check)
  log "running ctest ($preset)"
  ctest --test-dir "$dir" --output-on-failure -j "$JOBS" --timeout 600
}

lint() {
  log "clang-format check"
  git ls-files 'backend/*.cc' 'backend/*.h' 'tests/*.cc' 'tests/*.h' | xargs clang-format --dry-run --Werror
  log "clang-tidy"
  git ls-files 'backend/*.cc' | xargs -P "$JOBS" -n 4 clang-tidy -p build --quiet 2>/dev/null
}

case "${1:-help}" in
  install) install_packages ;;
  build) install_packages; build default ;;
  run)
    install_packages; build default
    shift || true
    exec build/backend/app/tandem serve "$@"
    ;;
  test)
    install_packages; build default
    run_tests default
    lint
    ;;
  asan)
    install_packages; build asan
    run_tests asan
    ;;
  bench)
    install_packages; build default
    # The segmentation bench compares at 2448x2050 on a native 5 MP snapshot, not an upscale.
    large=build/bench_snapshot_5mp
    [ -f "$large/color.png" ] || build/backend/app/tandem snapshot --prosilica --out "$large"
    for b in build/tests/bench/*_bench; do
      log "$b"
      if [ "$(basename "$b")" = segmentation_bench ]; then "$b" --large "$large"; else "$b"; fi
    done
    ;;
  lint) lint ;;
  help|--help|-h)
    sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
    ;;
  *) echo "tandem.sh: unknown command '$1' (try: run, test, bench, asan, lint, install, build)" >&2; exit 2 ;;
esac
