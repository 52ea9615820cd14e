#!/bin/sh
# man_test: the committed man page is the one scripts/gen-man makes now, and it renders without warnings.
#   man_test.sh up_to_date BONELAB ROOT
#   man_test.sh renders ROOT            (exit 77, skipped, without groff)
set -u
what=$1
case $what in
up_to_date)
  bonelab=$2 root=$3
  page=$root/man/man1/bonelab.1
  new=$(mktemp)
  trap 'rm -f "$new"' EXIT
  (cd "$root" && "$bonelab" scripts/gen-man) >"$new" || { echo "scripts/gen-man failed"; exit 1; }
  if ! cmp -s "$new" "$page"; then
    diff -u "$page" "$new" | head -n 40
    echo "man page out of date: run build/src/bonelab scripts/gen-man > man/man1/bonelab.1 (or cmake --build build --target man), and commit it"
    exit 1
  fi
  # it takes no arguments: --help prints the usage instead of a page, anything else is refused
  (cd "$root" && "$bonelab" scripts/gen-man --help) >"$new" 2>&1 && grep -q "^usage: bonelab scripts/gen-man" "$new" ||
    { echo "scripts/gen-man --help: $(cat "$new")"; exit 1; }
  (cd "$root" && "$bonelab" scripts/gen-man -x) >"$new" 2>&1
  [ $? -eq 2 ] && grep -q "unknown argument '-x'" "$new" || { echo "scripts/gen-man -x: $(cat "$new")"; exit 1; }
  echo "man page up to date"
  ;;
renders)
  root=$2
  if ! command -v groff >/dev/null 2>&1; then
    echo "skipped: groff is not installed"
    exit 77
  fi
  warnings=$(groff -man -Tutf8 -k -ww -z "$root/man/man1/bonelab.1" 2>&1)
  if [ -n "$warnings" ]; then
    echo "groff warns about man/man1/bonelab.1:"
    echo "$warnings"
    exit 1
  fi
  echo "man page renders without warnings"
  ;;
*)
  echo "usage: man_test.sh up_to_date BONELAB ROOT | renders ROOT" >&2
  exit 2
  ;;
esac
