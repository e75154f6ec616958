#!/usr/bin/env bash
# Installs tether into a temporary prefix, checks the installed files' RUNPATHs, builds
# docs/examples/out_of_tree_plugin against it with find_package(tether), and checks that the
# installed CLI loads and runs the plugin, records its own message type and shows it in the
# live view; a plugin with an undefined symbol must not link.
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# runpath FILE: its DT_RUNPATH, empty when it has none.
runpath() { readelf -d "$1" | sed -n 's/.*(RUNPATH).*\[\(.*\)\]$/\1/p'; }
# not_found FILE...: the libraries ldd cannot find, with the file each is missing for.
not_found() { for f in "$@"; do env -u LD_LIBRARY_PATH ldd "$f" | sed -n "s|^|$f: |; /not found/p"; done; }

cmake --install "$build" --prefix "$work/prefix" >/dev/null

# Installed plugins find libtether (in <prefix>/lib) by their own RUNPATH, the CLI by its own.
plugins=("$work"/prefix/lib/tether/*.so)
[ -f "${plugins[0]}" ] || fail "no plugins installed in $work/prefix/lib/tether"
missing=$(not_found "${plugins[@]}" "$work/prefix/bin/tether")
[ -z "$missing" ] || fail "libraries not found: $missing"
for f in "${plugins[@]}"; do
  [ "$(runpath "$f")" = '$ORIGIN/..' ] || fail "$f has RUNPATH '$(runpath "$f")', not \$ORIGIN/.."
done
[ "$(runpath "$work/prefix/bin/tether")" = '$ORIGIN/../lib' ] || fail "tether's RUNPATH"

cmake -S "$src/docs/examples/out_of_tree_plugin" -B "$work/plugin" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DTETHER_PLUGIN_INSTALL_DIR=lib/my_plugins >/dev/null
cmake --build "$work/plugin" >/dev/null
test -f "$work/plugin/plugins/libimage_brightness.so"

# Installed elsewhere, an out-of-tree plugin finds the installed libtether by its RUNPATH.
cmake --install "$work/plugin" --prefix "$work/plugin-prefix" >/dev/null
oot="$work/plugin-prefix/lib/my_plugins/libimage_brightness.so"
[ "$(runpath "$oot")" = "$work/prefix/lib" ] || fail "$oot has RUNPATH '$(runpath "$oot")'"
missing=$(not_found "$oot")
[ -z "$missing" ] || fail "libraries not found: $missing"

# tether_add_plugin links with --no-undefined: a symbol nothing defines fails the build.
mkdir -p "$work/undefined"
cat > "$work/undefined/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.18)
project(undefined_symbol CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(tether REQUIRED)
tether_add_plugin(undefined_symbol SOURCES undefined_symbol.cpp)
CMAKE
cat > "$work/undefined/undefined_symbol.cpp" <<'CPP'
#include <tether/plugin.hpp>
int missing_on_purpose(int);
class CallsIt : public tether::Node {
 public:
  void declare(tether::Spec&) override {}
  void process(tether::Context&) override { missing_on_purpose(1); }
};
TETHER_PLUGIN(CallsIt, "calls_it")
CPP
cmake -S "$work/undefined" -B "$work/undefined/build" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
if cmake --build "$work/undefined/build" > "$work/undefined/log" 2>&1; then
  fail "a plugin with an undefined symbol linked"
fi
grep -q "undefined reference to .missing_on_purpose(int)" "$work/undefined/log" \
  || fail "the link failed, but not on the undefined symbol: $(cat "$work/undefined/log")"
export TETHER_PLUGIN_PATH="$work/plugin/plugins"
"$work/prefix/bin/tether" inspect image_brightness | grep -q "min_level"
cat > "$work/graph.yaml" <<'YAML'
nodes:
  frames: {plugin: synthetic_person, params: {frames: 5, realtime: false}}
  bright: {plugin: image_brightness, params: {min_level: 10}}
  sink: {plugin: null_sink}
  truth: {plugin: null_sink}
edges:
  - frames.image -> bright.image
  - bright.image -> sink.in
  - frames.truth -> truth.in
YAML
"$work/prefix/bin/tether" run "$work/graph.yaml" --deterministic 2>&1 | tee "$work/log" | tail -n 3
grep -q "sink: 5 messages" "$work/log"

# The package's own message type (BrightnessLevel, registered with TETHER_MESSAGE_CODECS) is
# recorded by the installed mcap_recorder and read back by `tether log info --check`, with
# nothing in tether told about it.
cat > "$work/record.yaml" <<YAML
nodes:
  frames: {plugin: synthetic_person, params: {frames: 5, realtime: false}}
  bright: {plugin: image_brightness, params: {min_level: 10}}
  sink: {plugin: null_sink}
  truth: {plugin: null_sink}
  rec: {plugin: mcap_recorder, params: {path: $work/levels.mcap}}
edges:
  - frames.image -> bright.image
  - bright.image -> sink.in
  - frames.truth -> truth.in
  - bright.level -> rec.in0
YAML
"$work/prefix/bin/tether" run "$work/record.yaml" --deterministic > "$work/record.log" 2>&1 \
  || fail "recording the plugin's type: $(cat "$work/record.log")"
"$work/prefix/bin/tether" log info "$work/levels.mcap" --check --json > "$work/levels.json" \
  || fail "tether log info --check on the plugin's type: $(cat "$work/levels.json")"
node -e '
const info = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
const c = info.channels.find((c) => c.topic === "/in0");
const want = {tether_type: "BrightnessLevel", schema: "acme.BrightnessLevel",
              message_encoding: "json", messages: 5, decoded: 5, decode_errors: 0};
for (const [k, v] of Object.entries(want))
  if (!c || c[k] !== v) { console.error("FAIL: /in0 " + k + " is " + (c && c[k]) + ", not " + v +
                                        ": " + JSON.stringify(info)); process.exit(1); }
' "$work/levels.json"

# The live view serves it too: its graph lists a channel for bright.level.
cat > "$work/live.yaml" <<'YAML'
nodes:
  frames: {plugin: synthetic_person, params: {frames: 300, fps: 30}}
  bright: {plugin: image_brightness}
  sink: {plugin: null_sink}
  levels: {plugin: null_sink}
  truth: {plugin: null_sink}
edges:
  - frames.image -> bright.image
  - bright.image -> sink.in
  - bright.level -> levels.in
  - frames.truth -> truth.in
YAML
"$work/prefix/bin/tether" run "$work/live.yaml" --live 0 > "$work/live.log" 2>&1 &
live_pid=$!
url=""
for _ in $(seq 100); do
  url=$(sed -n 's|.*live view: \(http://[0-9.:]*/\).*|\1|p' "$work/live.log" | head -n 1)
  [ -n "$url" ] && break
  sleep 0.1
done
[ -n "$url" ] || { kill "$live_pid"; fail "the live view gave no address: $(cat "$work/live.log")"; }
curl -sf "${url}api/graph" > "$work/live_graph.json" || { kill "$live_pid"; fail "GET ${url}api/graph"; }
kill -INT "$live_pid"; wait "$live_pid" || true
node -e '
const g = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
const out = g.nodes.find((n) => n.name === "bright").outputs.find((o) => o.name === "level");
if (out.type !== "BrightnessLevel" || out.topic !== "/bright/level") {
  console.error("FAIL: the live view has no channel for bright.level: " + JSON.stringify(out));
  process.exit(1);
}
' "$work/live_graph.json"
# The package's subcommand, from its own shared object: `tether` loads it before parsing, lists
# it in --help and runs it.
test -f "$work/plugin/plugins/libhello_brightness.so"
"$work/prefix/bin/tether" --help > "$work/help"
grep -q "hello-brightness" "$work/help" || { echo "FAIL: --help lacks hello-brightness"; exit 1; }
"$work/prefix/bin/tether" hello-brightness --min-level 50 > "$work/hello"
grep -q "^hello from image_brightness (.*libimage_brightness.so): .* at least 50$" "$work/hello" \
  || { echo "FAIL: hello-brightness printed: $(cat "$work/hello")"; exit 1; }
set +e; "$work/prefix/bin/tether" hello-brightness --min-level 300 > /dev/null 2>&1; rc=$?; set -e
[ $rc -eq 2 ] || { echo "FAIL: hello-brightness --min-level 300 exited $rc, not 2"; exit 1; }
# The package's own test of its plugin (GoogleTest with tether/testing.hpp), against the install.
ctest --test-dir "$work/plugin" --output-on-failure > "$work/ctest" 2>&1 \
  || { echo "FAIL: the example plugin's test failed:"; cat "$work/ctest"; exit 1; }
grep -q "100% tests passed, 0 tests failed out of 1" "$work/ctest" \
  || { echo "FAIL: the example plugin's test did not run:"; cat "$work/ctest"; exit 1; }
echo "out-of-tree plugin, its test and its subcommand built against the installed tether and ran"
