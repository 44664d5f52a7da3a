#!/bin/sh
# Installs the pinned onnxruntime-node from the npm registry into DIR once (the export tests' ONNX
# runtime). Never fails: without npm or the registry, DIR/install.log says why and the tests skip.
#   install_onnxruntime_node.sh DIR
set -u
dir="$1"
version=1.16.3  # the last release without a postinstall script; its CPU binaries run on Node 18 and 20
log="$dir/install.log"
mkdir -p "$dir"
if [ -f "$dir/node_modules/onnxruntime-node/package.json" ] &&
   grep -q "\"version\": \"$version\"" "$dir/node_modules/onnxruntime-node/package.json"; then
  echo "onnxruntime-node $version: cached in $dir"
  exit 0
fi
if ! command -v npm >/dev/null 2>&1; then
  echo "npm not found (tools/herd.sh installs nodejs and npm)" | tee "$log"
  exit 0
fi
# --ignore-scripts and ONNXRUNTIME_NODE_INSTALL_CUDA=skip: nothing is fetched from outside the registry
if ONNXRUNTIME_NODE_INSTALL_CUDA=skip npm install --prefix "$dir" --no-save --no-audit --no-fund --ignore-scripts \
     "onnxruntime-node@$version" >"$log" 2>&1; then
  echo "onnxruntime-node $version: installed in $dir"
else
  echo "npm install onnxruntime-node@$version failed (exit $?), see $log" | tee -a "$log"
fi
exit 0
