#!/usr/bin/env bash
# The README's demo: index the real PETS 2009 footage and show what vidx found.
set -euo pipefail
vidx="$1"
video="$2"
db="${DB:-vidx.db}"
echo "== vidx index $video --db $db"
"$vidx" index "$video" --db "$db" --reindex
echo
echo "== vidx videos"
"$vidx" videos --db "$db"
echo
echo "== vidx tracks --min-duration 3 --limit 20"
"$vidx" tracks --db "$db" --min-duration 3 --limit 20
echo
cat <<TXT
Try next:
  $vidx tracks --from 0:20 --to 0:40              # who was there between 20 s and 40 s
  $vidx tracks --json | head -40                 # the same for scripts
  $vidx export tracks --format mot -o vtest.mot.txt   # MOTChallenge boxes
  $vidx export tracks --format csv | head        # every track point as CSV
  $vidx index --help                             # all options, including the tracker's
TXT
