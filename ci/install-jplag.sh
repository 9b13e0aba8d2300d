#!/usr/bin/env bash
# JPlag, the class summary's near-identical check (grader/batch/similarity.py): the jars that
# grader/batch/jplag/pom.xml pins, from Maven Central, and the small program that runs them
# (NearIdentical.java), built with Maven into .venv/share/kfgrade/jplag/, where kfgrade looks.
# Needs Java 17 and Maven (ci/setup.sh installs Debian's). Safe to run again: it rebuilds only
# when the installed one is not from these sources.
set -euo pipefail
cd "$(dirname "$0")/.."
source_dir=grader/batch/jplag
dest=.venv/share/kfgrade/jplag
sources=$(cat "$source_dir/pom.xml" "$source_dir/NearIdentical.java" | sha256sum | cut -d' ' -f1)
if [ "$(cat "$dest/.built-from" 2>/dev/null)" = "$sources" ] && [ -f "$dest/kfgrade-near-identical.jar" ]; then
  exit 0
fi
work=$(mktemp -d /var/tmp/kfgrade-jplag-build-XXXXXX)
trap 'rm -rf "$work"' EXIT
cp "$source_dir/pom.xml" "$source_dir/NearIdentical.java" "$work/"
mvn -B -q --strict-checksums -f "$work/pom.xml" package > "$work/build.log" 2>&1 || { tail -n 40 "$work/build.log" >&2; exit 1; }
rm -rf "$dest"
mkdir -p "$(dirname "$dest")"
cp -r "$work/target/jplag" "$dest"
echo "$sources" > "$dest/.built-from"
echo "JPlag is installed: $dest"
