#!/usr/bin/env bash
# Regenerate the README "Pictures" (assets/doc/*.png) from real runs of the built tool.
#   bash scripts/doc_pictures.sh [path/to/stray]        (default: build/app/stray)
# Every picture is the output of the command printed above it; intermediate files (CSV, TIFF,
# sidecar JSON, run folders) go to a scratch folder that is removed at the end. The reflectance
# map uses the TOMS 2005 annual mean of assets/data.
set -euo pipefail
cd "$(dirname "$0")/.."
STRAY=${1:-build/app/stray}
[[ -x "$STRAY" ]] || { echo "doc_pictures: no executable at $STRAY (build first)" >&2; exit 2; }
DOC=assets/doc
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
BAFFLE=assets/baffles/starmapper_default.obj
TOMS=assets/data/toms/toms2005_annual_mean_L3.txt
run() { echo "+ stray $*" >&2; "$STRAY" --quiet "$@"; }

# 1. PST curve of the default baffle: total with 1σ bars, direct, scattered, orders 1/2/3+.
run pst --baffle "$BAFFLE" --material '*=lambertian:0.04' --angles 0:90:1 --method adjoint --rays 100000 \
  --out "$TMP/pst_exit.csv" --plot "$DOC/pst.png"
# 2. Focal-plane map of a collimated source 10° off axis (inside the exclusion angle), with the N-slit
#    outline; the colour range stops at 1e-3 so the scattered halo shows (the direct spot is clipped).
run render --pst-map --baffle "$BAFFLE" --material '*=lambertian:0.04' --theta-deg 10 --psi-deg 30 \
  --rays 2000000 --size-mm 40 --pixels 160 --range-w-m2 1e-6,1e-3 --out "$TMP/focal_map.png"
cp "$TMP/focal_map.png" "$DOC/focal_map_collimated.png"
# 3. Focal-plane map of the Earth source of the default scenario (H = 500 km, φ = 22.5°, Sun (0°, 20°)),
#    40 mm wide: the field around the slits stays dark, the light scattered by the lip and vanes lands outside.
run render --scenario assets/scenarios/starmapper.toml --rays 10000000 --pixels 160 --size-mm 40 \
  --out "$TMP/earth_map.png"
cp "$TMP/earth_map.png" "$DOC/focal_map_earth.png"
# 4. The star image crossing the N-slit (composite of four frames) and 5. its photomultiplier waveform.
run starmap slit --latitude-deg 1 --no-noise --composite "$DOC/slit_crossing.png"
run starmap slit --latitude-deg 1 --threshold 0.8 --trials 20 --plot "$DOC/waveform.png"
# 6. Reflectance map with the visible cap, terminator, entrance plane and sub-satellite point.
GRID=(--grid "$TOMS")
run albedo map "${GRID[@]}" --altitude-km 700 --elevation-deg 30 --sun-deg 60,25 --subsat-deg 20,-40 \
  --heading-deg 10 --plot "$DOC/reflectance_map.png"
# 7. Entrance and exit irradiance against elevation (one curve per altitude) and against altitude,
#    through the PST curve of step 1, with the 1e-7 W/m² exit requirement.
run albedo --uniform 0.30 --altitude-km 500:800:100 --elevation-deg 22.5:35:2.5 --pst "$TMP/pst_exit.csv" \
  --plot "$DOC/albedo_vs_elevation.png"
run albedo --uniform 0.30 --altitude-km 500:800:50 --elevation-deg 30 --pst "$TMP/pst_exit.csv" \
  --plot "$DOC/albedo_vs_altitude.png"
# 8. Orbit time series from the whole chain: the default scenario with fewer PST paths and a 0.5° Earth grid.
run run --set pst.rays=30000 --set earth.step_deg=0.5 --out "$TMP/run"
cp "$TMP/run/orbit.png" "$DOC/orbit.png"
ls -l "$DOC"/*.png >&2
