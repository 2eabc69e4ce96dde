#!/usr/bin/env bash
# Remakes the README pictures in docs/gallery/ with `setback sheet`.
# Run from the repository root: bash scripts/make-gallery.sh
set -euo pipefail
cargo build --release -p setback-cli
setback=target/release/setback
out=docs/gallery
mkdir -p "$out"
fig1=(-e suitcase -e pyramid4 -e pyramid5 -e pyramid6 -e pyramid8 -e pyramid12
      -e lbracket -e arrow4 -e saddle4 -e star5 -e threebeam)
"$setback" sheet "${fig1[@]}" --columns 4 -o "$out/fig1.png"
"$setback" sheet "${fig1[@]}" --columns 4 --zebra -o "$out/fig1-zebra.png"
"$setback" sheet -e suitcase-mu13 -e suitcase-mu78 -o "$out/mu.png"
"$setback" sheet -e suitcase-full0 -e suitcase-full1 -o "$out/fullness.png"
"$setback" sheet -e concave150-one -e concave150-two -e concave90-one -e concave90-two -o "$out/concave.png"
"$setback" sheet -e straight4 -e straight4-unequal -o "$out/straight.png"
# Whole solids.
"$setback" round corner_post --radius 0.15 --view 1,1.4,0.9 -o "$out/corner_post.png" --quiet
"$setback" round menger:2 --radius 0.1 -o "$out/menger2.png" --quiet
