#!/bin/bash
# kfgrade for Moodle VPL: the evaluate action (written by `kfgrade vpl-bundle`,
# assignment @ASSIGNMENT@).
#
# Grades now, while the secret execution files (kfgrade_reference.cpp,
# kfgrade_seed) are still in this folder, deletes them, and leaves vpl_execution,
# which only prints the finished result (VPL reads the grade from its output).
# The submitted code itself runs only inside kfgrade's sandbox.
. ./vpl_environment.sh

for dir in /usr/local/bin /opt/kfgrade/venv/bin; do  # where ci/install-jail-server.sh puts it
  if ! command -v kfgrade >/dev/null 2>&1 && [ -x "$dir/kfgrade" ]; then PATH="$dir:$PATH"; fi
done

# The secrets this activity has, as the bundle was written: never "whatever file of that
# name is here", which a student could submit (kfgrade refuses a submission that holds one).
args=(@KFGRADE_OPTIONS@)
@SECRET_ARGS@

# What to say when kfgrade cannot answer at all (kfgrade's catalogue, filled in by
# `kfgrade vpl-bundle`); when it answers, it writes the compile pane's line itself.
case "${VPL_LANG:-}" in
  [Jj][Aa]*) failed_words=@vpl_script_failed_ja@
       missing_words=@vpl_script_missing_ja@
       refused_words=@vpl_script_refused_ja@ ;;
  *)   failed_words=@vpl_script_failed_en@
       missing_words=@vpl_script_missing_en@
       refused_words=@vpl_script_refused_en@ ;;
esac

result=$(mktemp)
errors=$(mktemp)
pane=$(mktemp)
if command -v kfgrade >/dev/null 2>&1; then
  kfgrade vpl-evaluate "${args[@]}" --pane "$pane" > "$result" 2> "$errors"
  status=$?
  if [ $status -ne 0 ]; then  # whatever it printed before it failed is not a result
    # The error's last line, for the teacher: printable characters only, quoted, short.
    reason=$(tail -n 1 "$errors" | LC_ALL=C tr -cd '[:print:]' | cut -c1-300)
    { printf '<|--\n-'; printf "$failed_words" "$status"; printf '\n>%s\n--|>\n' "$reason"; } > "$result"
  fi
else
  { printf '<|--\n-%s\n--|>\n' "$missing_words"; } > "$result"
fi
rm -f "$errors"
rm -f kfgrade_reference.cpp kfgrade_seed
# The compile pane's line: kfgrade's own (graded, or not and why), else that it did not grade.
if [ -s "$pane" ]; then said=$(head -n 1 "$pane"); else said=$refused_words; fi
rm -f "$pane"

{
  echo '#!/bin/sh'
  echo "base64 -d <<'KFGRADE_END'"
  base64 < "$result"
  echo 'KFGRADE_END'
} > vpl_execution
chmod +x vpl_execution
rm -f "$result"
echo "$said"
