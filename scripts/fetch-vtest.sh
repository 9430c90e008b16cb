#!/usr/bin/env bash
# Obtains the real PETS 2009 S2.L1 footage (vtest.avi) that Debian's
# opencv-doc package ships, without installing the package: download the
# .deb from the Debian archive and extract the one file.
# Usage: scripts/fetch-vtest.sh DEST_FILE
set -euo pipefail
dest="${1:-data/vtest.avi}"
if [ -s "$dest" ]; then exit 0; fi
mkdir -p "$(dirname "$dest")"
member=./usr/share/doc/opencv-doc/examples/data/vtest.avi
if [ -s /usr/share/doc/opencv-doc/examples/data/vtest.avi ]; then
  cp /usr/share/doc/opencv-doc/examples/data/vtest.avi "$dest"
  exit 0
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
chmod 777 "$work"   # apt's _apt user downloads into it
echo "Downloading Debian's opencv-doc package for its sample footage (vtest.avi)..."
(cd "$work" && apt-get download -qq opencv-doc 2>/dev/null) || {
  apt-get update -qq && (cd "$work" && apt-get download -qq opencv-doc)
}
deb="$(ls "$work"/opencv-doc_*.deb)"
dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$work" "$member"
mv "$work/$member" "$dest.partial"
mv "$dest.partial" "$dest"
echo "Got $dest ($(stat -c %s "$dest") bytes)"
