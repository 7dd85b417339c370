#!/usr/bin/env bash
# Installs the build into a temporary prefix and checks the installed tree works on its own:
# the commands find the robot description in the prefix, take the map from a flag or
# APM_DATA_DIR, fail at once (with the build command) when there is none, and never touch the
# working folder's cache/, and the installed server serves the installed browser UI.
#   install_tree_test.sh CMAKE BUILD_DIR MAP_FILE
# Without MAP_FILE (a fresh checkout has none) the installed builder makes a small map first
# (20,000 samples per arm, about 2 s): the test is about finding files, not reaching well.
set -euo pipefail
cmake=$1
build_dir=$2
map=$3
tmp=$(mktemp -d "${TMPDIR:-/tmp}/apm_install_XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
fail() { echo "install_tree: FAILED: $*" >&2; exit 1; }
expect_in() {  # expect_in FILE TEXT
  grep -qF -- "$2" "$1" || { cat "$1" >&2; fail "'$2' not in $(basename "$1")"; }
}

now_ms() { echo $(( $(date +%s%N) / 1000000 )); }
start=$(now_ms)
"$cmake" --install "$build_dir" --prefix "$prefix" >"$tmp/install.log"
echo "install_tree: cmake --install took $(( $(now_ms) - start )) ms," \
     "installed tree $(du -sk "$prefix" | cut -f1) KiB"
for f in bin/actpermoma bin/actpermoma-server bin/actpermoma-sweep bin/apm_reachability_build \
         share/actpermoma/robot/tiago_dual.urdf share/actpermoma/web/index.html \
         share/actpermoma/web/app.js share/actpermoma/web/app.css bin/actpermoma-vgn-eval \
         share/actpermoma/models/vgn/actpermoma_vgn.vgnw; do
  [ -e "$prefix/$f" ] || fail "$f not installed"
done
if find "$prefix" -name '*.bin' | grep -q .; then fail "the reachability map was installed"; fi
if [ ! -f "$map" ]; then
  map=$tmp/small_map/reachability_tiago_dual.bin
  mkdir -p "$(dirname "$map")"
  "$prefix/bin/apm_reachability_build" --out "$map" --samples 20000 --ik-fill-s 0 --threads 1 \
    >"$tmp/map.log" 2>&1 || { cat "$tmp/map.log" >&2; fail "could not build a small map"; }
  echo "install_tree: no map in the source tree; built a small one with the installed builder"
fi

# An unrelated working folder, a home without a cache, no variables from the caller.
mkdir -p "$tmp/elsewhere" "$tmp/home"
cd "$tmp/elsewhere"
run() { env -u APM_DATA_DIR -u APM_CACHE_DIR -u XDG_CACHE_HOME -u APM_REACHABILITY HOME="$tmp/home" "$@"; }
episode=(episode --policy naive --scene simple --seed 1)

start=$(now_ms)
run "$prefix/bin/actpermoma" "${episode[@]}" --reachability "$map" --out "$tmp/out1" \
  >"$tmp/run1.out" 2>"$tmp/run1.err" || { cat "$tmp/run1.err" >&2; fail "episode with --reachability"; }
echo "install_tree: installed episode with --reachability took $(( $(now_ms) - start )) ms"
expect_in "$tmp/run1.err" "robot $prefix/share/actpermoma/robot (install prefix)"
expect_in "$tmp/run1.err" "map $map (flag)"
expect_in "$tmp/run1.out" "outcome"
[ -f "$tmp/out1/episode.json" ] || fail "no episode.json"

# APM_DATA_DIR holding only the map: the robot still comes from the prefix.
mkdir -p "$tmp/data"
ln -s "$map" "$tmp/data/reachability_tiago_dual.bin"
run env APM_DATA_DIR="$tmp/data" "$prefix/bin/actpermoma" "${episode[@]}" --out "$tmp/out2" \
  >"$tmp/run2.out" 2>"$tmp/run2.err" || { cat "$tmp/run2.err" >&2; fail "episode with APM_DATA_DIR"; }
expect_in "$tmp/run2.err" "map $tmp/data/reachability_tiago_dual.bin (APM_DATA_DIR)"
cmp -s <(grep outcome "$tmp/run1.out") <(grep outcome "$tmp/run2.out") || fail "the two runs differ"

# The learnt detector with the installed weights.
run "$prefix/bin/actpermoma" "${episode[@]}" --detector vgn --reachability "$map" --out "$tmp/out4" \
  >"$tmp/run4.out" 2>"$tmp/run4.err" || { cat "$tmp/run4.err" >&2; fail "episode with --detector vgn"; }
expect_in "$tmp/run4.err" "models $prefix/share/actpermoma/models (install prefix)"
expect_in "$tmp/run4.out" "vgn detector"
grep -qF "$prefix/share/actpermoma/models/vgn/actpermoma_vgn.vgnw" "$tmp/out4/episode.json" ||
  fail "episode.json does not name the installed weights"

# No map anywhere and a cache that cannot be created: fails at once, saying how to fix it.
touch "$tmp/not_a_folder"
if env -u APM_DATA_DIR -u APM_CACHE_DIR -u XDG_CACHE_HOME HOME="$tmp/not_a_folder" \
     "$prefix/bin/actpermoma" "${episode[@]}" >"$tmp/run3.out" 2>"$tmp/run3.err"; then
  fail "ran without a map"
fi
if grep -qF "building it now" "$tmp/run3.err"; then fail "started a build it could not save"; fi
expect_in "$tmp/run3.err" "$prefix/bin/apm_reachability_build --out $tmp/not_a_folder/.cache/actpermoma/reachability_tiago_dual.bin"
[ ! -e "$tmp/elsewhere/cache" ] || fail "wrote cache/ into the working folder"
# The installed server serves the installed browser UI (plain bash: no HTTP client needed).
http_get() {  # http_get PORT PATH: the whole answer, headers included
  exec 3<>"/dev/tcp/127.0.0.1/$1"
  printf 'GET %s HTTP/1.0\r\nHost: 127.0.0.1:%s\r\n\r\n' "$2" "$1" >&3  # the server answers its own Host only
  cat <&3
  exec 3<&-
}
# Started through env, not run(): a backgrounded function would be a subshell, and killing it
# would leave the server running.
env -u APM_DATA_DIR -u APM_CACHE_DIR -u XDG_CACHE_HOME -u APM_REACHABILITY HOME="$tmp/home" \
  "$prefix/bin/actpermoma-server" --port 0 --db "$tmp/server.sqlite" --reachability "$map" \
  >"$tmp/server.out" 2>"$tmp/server.err" &
server_pid=$!
port=""
for _ in $(seq 100); do
  port=$(sed -n 's|.*open http://127.0.0.1:\([0-9]*\).*|\1|p' "$tmp/server.out" | head -n1)
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || { kill "$server_pid"; cat "$tmp/server.err" >&2; fail "the installed server did not start"; }
expect_in "$tmp/server.err" "web $prefix/share/actpermoma/web (install prefix)"
http_get "$port" / >"$tmp/index.http"
http_get "$port" /app.js >"$tmp/app.http"
kill "$server_pid"
wait "$server_pid" || true
expect_in "$tmp/index.http" "200 OK"
expect_in "$tmp/index.http" 'src="app.js"'
expect_in "$tmp/app.http" "200 OK"
echo "install_tree: the installed server serves the browser UI from the prefix"
echo "install_tree: passed"
