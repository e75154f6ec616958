#!/usr/bin/env bash
# Installs tether into a temporary prefix, builds docs/examples/out_of_tree_plugin against it
# with find_package(tether), and checks that the installed CLI loads and runs the plugin.
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/docs/examples/out_of_tree_plugin" -B "$work/plugin" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/plugin" >/dev/null
test -f "$work/plugin/plugins/libimage_brightness.so"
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
echo "out-of-tree plugin built against the installed tether and ran"
