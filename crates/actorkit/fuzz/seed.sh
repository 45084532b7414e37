#!/usr/bin/env bash
# Seeds each fuzz target's corpus from ../shared/assets and the project's examples (copies into
# the ignored fuzz/corpus folder; nothing from shared/ is committed).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../../.." && pwd)
shared="$top/../shared/assets"
mkdir -p "$here/corpus"/{tds,obj,gltf,bvh,scene}
cp "$shared"/3ds/*.3ds "$shared"/3ds/*.prj "$shared"/corpus/*.3ds "$top"/examples/*.3ds "$here/corpus/tds/" 2>/dev/null || true
cp "$shared"/obj/*.obj "$shared"/corpus/*.obj "$here/corpus/obj/" 2>/dev/null || true
cp "$shared"/gltf/*.glb "$shared"/corpus/*.glb "$here/corpus/gltf/" 2>/dev/null || true
# Meshopt-compressed and quantized glb (gltfpack, from tests/js), so the decoder is fuzzed too.
pack="$top/tests/js/node_modules/gltfpack/cli.js"
if [ -f "$pack" ]; then
  node "$pack" -i "$shared/corpus/kenney_cubepet_dog.glb" -o "$here/corpus/gltf/dog-meshopt.glb" -c -noq >/dev/null 2>&1 || true
  node "$pack" -i "$shared/corpus/kenney_cubepet_parrot.glb" -o "$here/corpus/gltf/parrot-quantized.glb" -c >/dev/null 2>&1 || true
fi
cp "$shared"/motion/*.bvh "$here/corpus/bvh/" 2>/dev/null || true
cp "$top"/examples/*.json "$here/corpus/scene/" 2>/dev/null || true
