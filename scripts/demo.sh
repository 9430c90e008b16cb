#!/usr/bin/env bash
# The README's demo: index the real PETS 2009 footage and show what vidx found.
set -euo pipefail
vidx="$1"
video="$2"
db="${DB:-vidx.db}"
camera_args=()
calibration="../shared/data/pets09-s2l1/calibration/View_001.xml"
if [ -f "$calibration" ]; then
  camera_args=(--camera "$calibration")   # world positions in metres and the 3-D model
fi
echo "== vidx index $video --db $db ${camera_args[*]}"
"$vidx" index "$video" --db "$db" --reindex "${camera_args[@]}"
echo
echo "== vidx videos"
"$vidx" videos --db "$db"
echo
echo "== vidx tracks --min-duration 5 --limit 15"
"$vidx" tracks --db "$db" --min-duration 5 --limit 15
echo
echo "== vidx count --bucket 20 --min-duration 2"
"$vidx" count --db "$db" --bucket 20 --min-duration 2
echo "== vidx plot --min-duration 3 -o tracks.png"
"$vidx" plot --db "$db" --min-duration 3 -o tracks.png --force
echo
echo "== vidx labels          # actions found along the tracks (default model: see models/README.md)"
"$vidx" labels --db "$db"
echo
echo "== vidx search walk --min-duration 2 --limit 8"
"$vidx" search walk --db "$db" --min-duration 2 --limit 8
echo
echo "== vidx review --limit 5   # what is most worth a person's look"
"$vidx" review --db "$db" --limit 5
echo
cat <<TXT
Open tracks.png to see where people walked. Try next:
  $vidx tracks --from 0:20 --to 0:40                  # who was there between 20 s and 40 s
  $vidx export segments --format vtt -o .            # vtest.vtt: the labels as subtitles
  $vidx clip SEGMENT -o seg.mp4 --crop               # the footage of one found segment
  $vidx tracks --json | head -40                     # the same, for scripts
  $vidx zones samples/pets-places.geojson            # entries, exits and dwell per zone (lines: crossings)
  $vidx report -o report.html                        # one HTML page: videos, counts, heatmap, timelines
  $vidx export tracks --format cvat -o vtest.xml     # CVAT for video XML, to correct and import back
  $vidx export tracks --format mot -o vtest.mot.txt  # MOTChallenge boxes
  $vidx export tracks --format csv | head            # every track point as CSV
  $vidx index --help                                 # all options, the tracker's too
TXT
