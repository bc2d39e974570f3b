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
