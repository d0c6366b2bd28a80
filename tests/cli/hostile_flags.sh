#!/usr/bin/env bash
# hostile_flags.sh FROND CASE: flags given what a hostile user would give them (issue 22).
#   empty_values   every option of every command that takes a value (read from `frond --help`
#                  and `frond CMD --help`, so that a new one is covered without a change here),
#                  and each value of one that takes several (--resize-at FRAME WxH), given '':
#                  exit 2 and one line "frond CMD: FLAG: empty value ...", nothing written
#   plants_100000_COMMAND   --plants 100000, in the documented range, for each command that
#                  takes --plants, under a 4 GB address-space limit (ulimit -v, which
#                  engine/base/memory.h reads): exit 1 and one line saying what it needs of
#                  memory, never an abort or a signal, and nothing written
#   plants_20000_render     20,000 plants at 64x48 (under 6 GB): exit 0 with the frame, or 1
#                  with one line about memory (host, device, or one storage buffer's range:
#                  lavapipe binds 128 MiB, 2.8 million segments) and no output directory left
set -u
frond=$1 case=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/run"
fail() { echo "FAIL ($case): $*"; [ -f "$work/stderr" ] && { echo "--- stderr:"; head -c 2000 "$work/stderr"; }; exit 1; }

# run LIMIT_KB SECONDS ARGS...: frond ARGS in $work/run, with no display (view must fail on its
# flags before it needs one), under `ulimit -v LIMIT_KB` (0: none) and `timeout SECONDS`.
run() {
  local limit=$1 seconds=$2
  shift 2
  (cd "$work/run" && { [ "$limit" -eq 0 ] || ulimit -v "$limit"; } &&
     exec env -u DISPLAY -u WAYLAND_DISPLAY timeout "$seconds" "$frond" "$@") >"$work/stdout" 2>"$work/stderr"
  rc=$?
  [ "$rc" -ne 124 ] || fail "still running after $seconds s: frond $*"
  [ "$rc" -lt 128 ] || fail "killed by signal $((rc - 128)) (exit $rc): frond $*"
}
one_line() {
  [ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "$(wc -l <"$work/stderr") lines on stderr, expected 1: frond $*"
}

# The commands, from the Subcommands list of `frond --help`.
commands() { "$frond" --help | sed -n '/^Subcommands:/,$p' | sed -n 's/^  \([a-z]\+\) .*/\1/p'; }
# `frond CMD --help` as "NAME VALUE..." lines, one per option or positional that takes values:
# an entry is two spaces, the name, its value names each after one space, then two spaces and
# the description (or the end of the line, the description below it).
options() {
  "$frond" "$1" --help | sed -n '/^\(Options\|Positionals\):/,/^$/p' | grep '^  [^ ]' |
    sed -e 's/^  //' -e 's/  .*//' -e 's/ *$//' | grep ' ' | sed 's/^[^ ]*,//'
}

case $case in
  empty_values)
    count=0 seen=""
    for cmd in $(commands); do
      while read -r name values; do
        read -ra vals <<<"$values"
        for ((j = 0; j < ${#vals[@]}; ++j)); do
          args=()
          [ "${name#--}" != "$name" ] && args=("$name")  # a positional is given bare
          for ((i = 0; i < ${#vals[@]}; ++i)); do if [ "$i" -eq "$j" ]; then args+=(""); else args+=(1); fi; done
          run 0 20 "$cmd" "${args[@]}"
          [ "$rc" -eq 2 ] || fail "exit code $rc, expected 2: frond $cmd $name with ${vals[$j]} empty"
          one_line "$cmd" "$name"
          grep -qF -- "frond $cmd: $name: empty value" "$work/stderr" ||
            fail "stderr does not say 'frond $cmd: $name: empty value' (${vals[$j]} empty)"
          [ -z "$(ls -A "$work/run")" ] || fail "frond $cmd $name '' wrote $(ls -A "$work/run")"
          count=$((count + 1)) seen="$seen $cmd$name"
        done
      done < <(options "$cmd")
    done
    # The help's layout is what the list is read from: these must have been found, or the
    # reading above went wrong and checked less than it says.
    for want in render--size render--out render--sheet view--resize-at view--press-at trace--csv trace--probe \
                bench--plants bench--paths export--out export--bake info--scene infofile; do
      [[ " $seen " == *" $want "* ]] || fail "no $want among the options read from --help"
    done
    [[ "$seen" == *"view--resize-at view--resize-at"* ]] || fail "--resize-at's second value not checked"
    echo "ok: $count empty values refused, each naming its flag"
    ;;
  plants_100000_*)
    cmd=${case#plants_100000_}
    options "$cmd" | grep -q '^--plants ' || fail "frond $cmd --help lists no --plants"
    case $cmd in
      render) args=(render --plants 100000 --frames 1 --size 64x48 --out "$work/run/frames") ;;
      bench) args=(bench --plants 100000 --frames 1 --warmup 0 --repeats 1 --json "$work/run/b.json") ;;
      view) args=(view --plants 100000 --frames 1 --size 64x48 --screenshot "$work/run/v.png") ;;
      *) fail "no arguments known for $cmd" ;;
    esac
    if [ "$cmd" = view ]; then
      # The viewer is given a display: the field's memory, not the window, is the question.
      command -v xvfb-run >/dev/null || fail "xvfb-run not installed (tools/setup installs xvfb)"
      (cd "$work/run" && exec xvfb-run -a -f "$work/Xauthority" -s "-screen 0 640x480x24" bash -c \
         'ulimit -v 4194304 && exec timeout 60 "$@"' - "$frond" "${args[@]}") >"$work/stdout" 2>"$work/stderr"
      rc=$?
      if [ "$rc" -eq 124 ] || [ "$rc" -ge 128 ]; then fail "exit $rc: a timeout or a signal"; fi
    else
      run 4194304 60 "${args[@]}"
    fi
    [ "$rc" -eq 1 ] || fail "exit code $rc, expected 1 (the field does not fit in 4 GB)"
    one_line "${args[@]}"
    grep -qE "^frond $cmd: 100000 plants of [0-9]+ segments .*needs about [0-9.]+ [GM]B of memory; [0-9.]+ [GMK]B available$" \
      "$work/stderr" || fail "stderr does not say what the field needs of memory"
    [ -z "$(ls -A "$work/run")" ] || fail "written: $(ls -A "$work/run")"
    echo "ok: $(cat "$work/stderr")"
    ;;
  plants_20000_render)
    run 6291456 120 render --plants 20000 --frames 1 --size 64x48 --out "$work/run/frames"
    case $rc in
      0) [ -s "$work/run/frames/frame_00000.png" ] || fail "exit 0 without frame_00000.png"
         echo "ok (rendered): $(cat "$work/stdout")" ;;
      1) one_line render
         grep -qE "(needs about|take) [0-9.]+ [GMK]B of (device )?memory" "$work/stderr" || fail "stderr does not name memory"
         [ ! -e "$work/run/frames" ] || fail "a failed render left $work/run/frames: $(ls -A "$work/run/frames" | head -3)"
         [ -z "$(ls -A "$work/run")" ] || fail "written: $(ls -A "$work/run")"
         echo "ok (refused): $(cat "$work/stderr")" ;;
      *) fail "exit code $rc, expected 0 or 1" ;;
    esac
    ;;
  *) fail "unknown case" ;;
esac
