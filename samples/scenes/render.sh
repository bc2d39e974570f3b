#!/usr/bin/env bash
# Regenerates the sample images the README shows (from the repository root):
#   bash samples/scenes/render.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
shadergen=${SHADERGEN:-"python3 -m shadergen"}
$shadergen render lpp --scene samples/scenes/room.toml -o samples/scenes/room.png --size 512x384 -q
$shadergen render lpp --scene samples/scenes/room.toml -o samples/scenes/room_light.png --size 256x192 --aov light -q
$shadergen render forward --scene samples/scenes/room.toml -o samples/scenes/room_forward.png --size 256x192 -q
$shadergen render lpp --scene samples/scenes/tiny.toml -o samples/scenes/tiny.png --size 256x192 -q
$shadergen render lpp --scene samples/scenes/contact.toml -o samples/scenes/contact.png --size 512x288 -q
$shadergen render lpp --scene samples/scenes/contact.toml -o samples/scenes/contact_ao.png --size 256x144 --aov ao -q
$shadergen render lpp --scene samples/scenes/contact.toml -o samples/scenes/contact_exact.png --size 256x144 --aov ao --ao exact -q
$shadergen render lpp --scene samples/scenes/contact.toml -o samples/scenes/contact_fast.png --size 256x144 --aov ao --ao gtao-fast -q
$shadergen truth ao --scene samples/scenes/contact.toml --size 256x144 -o samples/scenes/contact_truth.png
$shadergen render lpp --scene samples/scenes/room.toml -o samples/scenes/room_ao.png --size 256x192 --aov ao --ao gtao -q
$shadergen render lpp --scene samples/scenes/displaced.toml -o samples/scenes/displaced.png --size 256x192 -q
$shadergen render lpp --scene samples/scenes/room.toml -o samples/scenes/room_gi.png --size 512x384 --gi vct --voxels 64 -q
$shadergen render lpp --scene samples/scenes/room.toml -o samples/scenes/room_indirect.png --size 256x192 --gi vct --voxels 64 --aov indirect -q
$shadergen render lpp --scene samples/scenes/bleed.toml -o samples/scenes/bleed.png --size 256x192 -q
$shadergen render lpp --scene samples/scenes/bleed.toml -o samples/scenes/bleed_gi.png --size 256x192 --gi vct --voxels 64 -q
$shadergen render lpp --scene samples/scenes/bleed.toml -o samples/scenes/bleed_indirect.png --size 256x192 --gi vct --voxels 64 --aov indirect -q
$shadergen render lpp --scene samples/scenes/bleed.toml -o samples/scenes/bleed_voxels.png --size 512x96 --gi vct --voxels 64 --aov voxels -q
