#!/bin/sh
# readme_excerpt_test: the README's excerpt of Tables 1 and 2 is what the program prints (issue 15). Runs the
# main example, scripts/paper1/chicken.lua, into a results folder of the build tree named by the hashes of
# the program and of the scripts, so that a changed program or script recomputes the grid (about a minute on
# two idle cores) and an unchanged one reads its cells back (seconds); then compares what
# scripts/paper1/excerpt.lua prints from that run's tables with the block of README.md between the lines
# "<!-- excerpt: ... -->" and "<!-- end of excerpt -->".
#   usage: readme_excerpt_test.sh BONELAB SOURCE_DIR WORK_DIR
set -u
BONELAB=$1 SRC=$2 WORK=$3
key=$(cat "$BONELAB" "$SRC/scripts/paper1/chicken.lua" "$SRC/scripts/paper1/args.lua" | sha256sum | cut -c1-16)
base=$WORK/readme-results
# the folders of older programs are of no more use
if [ -d "$base" ]; then
  for d in "$base"/*; do [ "$d" = "$base/$key" ] || rm -rf "$d"; done
fi
mkdir -p "$base/$key" || exit 1
if ! "$BONELAB" "$SRC/scripts/paper1/chicken.lua" "$base/$key" >"$base/$key/chicken.out" 2>"$base/$key/chicken.err"; then
  echo "FAIL: scripts/paper1/chicken.lua failed:"
  tail -n 20 "$base/$key/chicken.err"
  exit 1
fi
"$BONELAB" "$SRC/scripts/paper1/excerpt.lua" "$base/$key" >"$base/$key/excerpt" || exit 1
sed -n '/^<!-- excerpt: /,/^<!-- end of excerpt -->/p' "$SRC/README.md" | sed '1d;$d' >"$base/$key/readme"
if [ ! -s "$base/$key/readme" ]; then
  echo "FAIL: README.md has no block between '<!-- excerpt: ... -->' and '<!-- end of excerpt -->'"
  exit 1
fi
if ! diff -u "$base/$key/readme" "$base/$key/excerpt"; then
  echo "FAIL: README.md's excerpt (-) differs from what the program prints (+): paste the output of"
  echo "  build/src/bonelab scripts/paper1/chicken.lua && build/src/bonelab scripts/paper1/excerpt.lua"
  exit 1
fi
echo "README.md's excerpt is what scripts/paper1/chicken.lua and excerpt.lua print"
