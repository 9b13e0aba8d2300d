#!/bin/bash
# kfgrade for Moodle VPL: the evaluate action (written by `kfgrade vpl-bundle`,
# assignment @ASSIGNMENT@).
#
# Grades now, while the secret execution files (kfgrade_reference.cpp,
# kfgrade_seed) are still in this folder, deletes them, and leaves vpl_execution,
# which only prints the finished result (VPL reads the grade from its output).
# The submitted code itself runs only inside kfgrade's sandbox.
. ./vpl_environment.sh

for dir in /opt/kfgrade/.venv/bin /usr/local/bin; do
  if ! command -v kfgrade >/dev/null 2>&1 && [ -x "$dir/kfgrade" ]; then PATH="$dir:$PATH"; fi
done

# The secrets this activity has, as the bundle was written: never "whatever file of that
# name is here", which a student could submit (kfgrade refuses a submission that holds one).
args=(@KFGRADE_OPTIONS@)
@SECRET_ARGS@

result=$(mktemp)
if command -v kfgrade >/dev/null 2>&1; then
  kfgrade vpl-evaluate "${args[@]}" > "$result" 2> /dev/null
  status=$?
  if [ $status -ne 0 ] && [ ! -s "$result" ]; then
    printf '<|--\n-kfgrade failed (exit status %s); please tell your teacher.\n--|>\n' "$status" > "$result"
  fi
else
  printf '<|--\n-kfgrade is not installed on this VPL jail server; please tell your teacher.\n--|>\n' > "$result"
fi
rm -f kfgrade_reference.cpp kfgrade_seed

{
  echo '#!/bin/sh'
  echo "base64 -d <<'KFGRADE_END'"
  base64 < "$result"
  echo 'KFGRADE_END'
} > vpl_execution
chmod +x vpl_execution
rm -f "$result"
echo "kfgrade has graded your file; the result follows."
