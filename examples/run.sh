#!/usr/bin/env bash
# Every example of examples/README.md, into OUT (default out/examples), with the bundled default
# profiles (profiles/*.model.json). Usage: examples/run.sh [OUT]; TACTILE=path/to/tactile to
# use another build (default target/release/tactile, made by `make build`).
set -euo pipefail
cd "$(dirname "$0")/.."
TACTILE=${TACTILE:-target/release/tactile}
OUT=${1:-out/examples}
mkdir -p "$OUT"

# 1. A multi-material print: softer material where the hand grasps (paper section 7.2).
"$TACTILE" print examples/screwdriver.obj --units mm --model grasp \
  --materials profiles/materials/tpu-petg-pla.toml -o "$OUT/print"

# 2. A papercraft statue: sturdier paper where people touch it (paper section 7.1).
"$TACTILE" papercraft examples/rabbit.obj --units mm --model touch --faces 600 \
  --height-mm 120 -o "$OUT/papercraft"

# 3. A material-suggestion report for a device people press.
"$TACTILE" report examples/alarm_clock.obj --units mm --model press \
  --materials docs/example_materials.toml -o "$OUT/alarm_clock.html"

# 4. The grasp map as a picture, and as a coloured PLY for a viewer.
"$TACTILE" render examples/screwdriver.obj --units mm --model grasp --style heat \
  -o "$OUT/screwdriver-grasp.png"
"$TACTILE" render examples/screwdriver.obj --units mm --model grasp --style heat \
  -o "$OUT/screwdriver-grasp.ply"

echo "examples written to $OUT"
