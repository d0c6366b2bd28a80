#!/usr/bin/env bash
# hostile_outputs.sh FROND CASE: an output flag pointed at something frond must not write or
# replace, a disk that fills mid-run, or a run stopped by SIGINT or SIGTERM (issue 22). Each
# case checks the exit code, exactly one line on stderr (naming the flag and the path, or
# saying "interrupted"), nothing on stdout (no success line), what was there before left as it
# was, and no output and no *.tmp left behind. CASE is COMMAND_FLAG_KIND (KIND: dev_full, a
# symlink to a file, a directory, a character device made with mknod), COMMAND_full_disk, or
# COMMAND_sigint / COMMAND_sigterm; see the case statement at the end.
# The full disk is a 64 KB tmpfs mounted in a mount namespace of its own (unshare -m, as root);
# where that cannot be done, a file size limit (ulimit -f, SIGXFSZ ignored) makes the write fail
# instead. HOSTILE_DISK=ulimit forces the second. Either way the error must be the write's own.
set -u
frond=$1 case=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export FROND_VALIDATION=1
kSkip=77  # ctest's SKIP_RETURN_CODE: reported as skipped, never as passed

fail() {
  echo "FAIL ($case): $*"
  for f in stdout stderr; do [ -f "$work/$f" ] && { echo "--- $f:"; cat "$work/$f"; }; done
  exit 1
}

# Tiny runs: a few frames of 64x48, a tenth of a second of trace, the plant without a clip.
render=(render --frames 2 --size 64x48)
trace=(trace --seconds 0.1)
bench=(bench --plants 1 --frames 2 --warmup 0 --repeats 1 --paths static --size 64x48)

run() {
  "$frond" "$@" >"$work/stdout" 2>"$work/stderr"
  rc=$?
}

# The exit code, one line on stderr holding every TEXT given, nothing on stdout.
expect_one_line() {
  local code=$1
  shift
  [ "$rc" -eq "$code" ] || fail "exit code $rc, expected $code"
  local lines
  lines=$(wc -l <"$work/stderr")
  [ "$lines" -eq 1 ] || fail "$lines lines on stderr, expected 1"
  for text in "$@"; do grep -qF -- "$text" "$work/stderr" || fail "stderr does not say '$text'"; done
  [ ! -s "$work/stdout" ] || fail "something on stdout"
}

no_temporaries() {
  local left
  left=$(find "$work" -name '*.tmp' 2>/dev/null | head -3)
  [ -z "$left" ] || fail "temporaries left: $left"
  left=$(find /dev -maxdepth 1 -name 'full.*.tmp' 2>/dev/null | head -3)
  [ -z "$left" ] || fail "temporaries left beside /dev/full: $left"
}

absent() { for p in "$@"; do [ ! -e "$p" ] && [ ! -L "$p" ] || fail "$p was written"; done; }

# Puts KIND at PATH (dev_full: PATH is /dev/full itself); intact KIND PATH checks it is unchanged.
place() {
  local kind=$1 path=$2
  case $kind in
    dev_full) [ "$path" = /dev/full ] && [ -c /dev/full ] || fail "no /dev/full" ;;
    symlink) echo kept >"$work/kept"; ln -s "$work/kept" "$path" ;;
    directory) mkdir -p "$path"; echo kept >"$path/marker" ;;
    char_device)
      mknod "$path" c 1 7 2>/dev/null || { echo "SKIP: mknod needs root (CAP_MKNOD)"; exit $kSkip; } ;;
  esac
}
intact() {
  local kind=$1 path=$2
  case $kind in
    dev_full | char_device)
      [ -c "$path" ] && [ ! -L "$path" ] || fail "$path is no longer a character device"
      [ "$(stat -c %t,%T "$path")" = "1,7" ] || fail "$path is another device now" ;;
    symlink)
      [ -L "$path" ] && [ "$(readlink "$path")" = "$work/kept" ] || fail "the link $path was replaced"
      [ "$(cat "$work/kept")" = kept ] || fail "the link's target was written through" ;;
    directory)
      [ -d "$path" ] && [ ! -L "$path" ] || fail "the directory $path was replaced"
      [ "$(ls -A "$path")" = marker ] && [ "$(cat "$path/marker")" = kept ] || fail "$path was written into" ;;
  esac
}
target() { [ "$1" = dev_full ] && echo /dev/full || echo "$work/victim$2"; }

# An output flag given KIND: refused before any work, with one line naming the flag and path.
refused_output() {
  local command=$1 flag=$2 kind=$3
  local path others=()
  case $command:$flag in
    render:--out)  # the directory itself: a device or a link to a file
      path=$(target "$kind" "")
      place "$kind" "$path"
      run "${render[@]}" --out "$path" --sheet "$work/sheet.png"
      expect_one_line 1 "--out $path" "is not a directory"
      others=("$work/sheet.png") ;;
    render:--frame)  # a frame's place in an --out directory that exists, taken
      mkdir "$work/out"
      path=$work/out/frame_00001.png
      place "$kind" "$path"
      run "${render[@]}" --out "$work/out" --sheet "$work/sheet.png"
      expect_one_line 1 "--out $path"
      [ "$(ls -A "$work/out")" = frame_00001.png ] || fail "frames written: $(ls -A "$work/out")"
      others=("$work/sheet.png") ;;
    render:--sheet)
      path=$(target "$kind" .png)
      place "$kind" "$path"
      run "${render[@]}" --out "$work/out" --sheet "$path"
      expect_one_line 1 "--sheet $path"
      others=("$work/out") ;;
    trace:--csv)
      path=$(target "$kind" .csv)
      place "$kind" "$path"
      run "${trace[@]}" --csv "$path" --svg "$work/trace.svg"
      expect_one_line 1 "--csv $path"
      others=("$work/trace.svg") ;;
    trace:--svg)
      path=$(target "$kind" .svg)
      place "$kind" "$path"
      run "${trace[@]}" --csv "$work/trace.csv" --svg "$path"
      expect_one_line 1 "--svg $path"
      others=("$work/trace.csv") ;;
    export:--out)
      path=$(target "$kind" .glb)
      place "$kind" "$path"
      run export --out "$path"
      # /dev/full has no .gltf or .glb extension: refused as a usage error before it is looked at.
      if [ "$kind" = dev_full ]; then expect_one_line 2 "--out $path"; else expect_one_line 1 "--out $path"; fi ;;
    bench:--json)
      path=$(target "$kind" .json)
      place "$kind" "$path"
      run "${bench[@]}" --json "$path"
      expect_one_line 1 "--json $path" ;;
    *) fail "unknown case" ;;
  esac
  intact "$kind" "$path"
  absent "${others[@]}"
  no_temporaries
  echo "ok: $(cat "$work/stderr")"
}

# Runs SETUP (shell, with $disk set), then FROND ARGS, with $disk=$work/disk a 64 KB filesystem,
# or (no mount possible) with a file size limit of LIMIT_KB; sets rc, stdout, stderr, and
# "$work/after": a copy of what is on the disk afterwards.
on_full_disk() {
  local limit_kb=$1 setup=$2
  shift 2
  disk=$work/disk
  mkdir "$disk"
  local mode=${HOSTILE_DISK:-tmpfs}
  if [ "$mode" = tmpfs ] && ! unshare -m sh -c "mount -t tmpfs -o size=64k tmpfs '$disk'" 2>/dev/null; then
    mode="ulimit"
  fi
  if [ "$mode" = tmpfs ]; then
    # The tmpfs lives only in the namespace: what is left on it is copied out there.
    unshare -m bash -c 'mount -t tmpfs -o size=64k tmpfs "$1" || exit 125
      disk=$1 work=$2 setup=$3; shift 3
      eval "$setup" || exit 125
      "$@" >"$work/stdout" 2>"$work/stderr"; echo $? >"$work/rc"
      cp -a "$disk" "$work/after"' _ "$disk" "$work" "$setup" "$frond" "$@"
    [ -f "$work/rc" ] || fail "could not mount the small filesystem"
    rc=$(cat "$work/rc")
    full="No space left on device"
  else
    eval "$setup" || fail "setup"
    bash -c 'trap "" XFSZ; ulimit -f "$1"; shift; exec "$@"' _ "$limit_kb" "$frond" "$@" \
      >"$work/stdout" 2>"$work/stderr"
    rc=$?
    cp -a "$disk" "$work/after"
    full="File too large"
  fi
  echo "full disk: $mode"
}

# What is on the disk afterwards, one path a line, sorted.
left_on_disk() { (cd "$work/after" && find . -mindepth 1 | sort); }

full_disk() {
  local kept=
  case $1 in
    render)  # 160x120 frames of about 7 KB: the tmpfs fills at frame 8 or so, the limit at frame 0
      on_full_disk 4 "" render --frames 12 --size 160x120 --out "$work/disk/out" --sheet "$work/disk/sheet.png"
      expect_one_line 1 "failed at frame" "of 12: --out $work/disk/out/frame_" "$full" "nothing written" ;;
    render_old_frames)  # as render, into an --out directory holding an earlier run's frame and sheet
      on_full_disk 4 'mkdir "$disk/out" && echo old >"$disk/out/frame_00000.png" && echo old >"$disk/sheet.png"' \
        render --frames 12 --size 160x120 --out "$work/disk/out" --sheet "$work/disk/sheet.png"
      expect_one_line 1 "failed at frame" "of 12: --out $work/disk/out/frame_" "$full" "nothing written"
      kept=$'./out\n./out/frame_00000.png\n./sheet.png'
      [ "$(cat "$work/after/out/frame_00000.png")" = old ] || fail "the earlier frame was replaced"
      [ "$(cat "$work/after/sheet.png")" = old ] || fail "the earlier sheet was replaced" ;;
    trace)  # 5 s of trace is about 110 KB of CSV
      on_full_disk 64 "" trace --seconds 5 --csv "$work/disk/trace.csv"
      expect_one_line 1 "--csv $work/disk/trace.csv" "$full" "nothing written" ;;
    export)  # the plant alone is about 520 KB
      on_full_disk 64 "" export --out "$work/disk/plant.glb"
      expect_one_line 1 "--out $work/disk/plant.glb" "$full" "nothing written" ;;
  esac
  [ "$(left_on_disk)" = "$kept" ] || fail "left on the disk: $(left_on_disk | head -5)"
  no_temporaries
  echo "ok: $(cat "$work/stderr")"
}

# Waits until PID has used half a second of CPU (so it is past its start and at work), or
# until WATCH (a glob) names a file; fails if it ends first.
wait_working() {
  local pid=$1 watch=${2:-} ticks
  ticks=$(($(getconf CLK_TCK) / 2))
  for _ in $(seq 400); do
    kill -0 "$pid" 2>/dev/null || fail "it ended before the signal was sent"
    if [ -n "$watch" ]; then
      compgen -G "$watch" >/dev/null && return
    else
      [ "$(awk '{print $14}' "/proc/$pid/stat" 2>/dev/null || echo 0)" -ge "$ticks" ] && return
    fi
    sleep 0.05
  done
  fail "not at work after 20 s"
}

# A run of many seconds, signalled once at work: exit 128 + the signal's number, one line
# "interrupted (SIG...) ...; nothing written", no outputs, no temporaries. (bash's wait gives
# 130 for a process the signal killed too; the line is what only frond's own exit prints.)
interrupted() {
  local command=$1 signal=$2 code=$3 watch="" outputs=()
  case $command in
    render)  # 20000 frames take 10 s or more; frames are written (as temporaries) from the first
      args=(render --frames 20000 --size 64x48 --out "$work/out" --sheet "$work/sheet.png")
      watch="$work/out/*.tmp" outputs=("$work/out" "$work/sheet.png") ;;
    render_old_frames)  # as render, into an --out directory holding an earlier run's frame and sheet
      mkdir "$work/out" && echo old >"$work/out/frame_00000.png" && echo old >"$work/sheet.png"
      args=(render --frames 20000 --size 64x48 --out "$work/out" --sheet "$work/sheet.png")
      watch="$work/out/*.tmp" ;;
    trace)  # an hour of simulated time: 20 s or more
      args=(trace --seconds 3600 --csv "$work/trace.csv" --svg "$work/trace.svg")
      outputs=("$work/trace.csv" "$work/trace.svg") ;;
    export)  # an hour baked at 1 fps: 20 s or more of stepping
      args=(export --out "$work/plant.glb" --bake 3600 --fps 1)
      outputs=("$work/plant.glb") ;;
  esac
  "$frond" "${args[@]}" >"$work/stdout" 2>"$work/stderr" &
  local pid=$!
  wait_working "$pid" "$watch"
  kill "-$signal" "$pid"
  for _ in $(seq 600); do kill -0 "$pid" 2>/dev/null && sleep 0.05; done
  kill -0 "$pid" 2>/dev/null && { kill -KILL "$pid"; wait "$pid"; fail "still running 30 s after SIG$signal"; }
  wait "$pid"
  rc=$?
  expect_one_line "$code" "interrupted (SIG$signal)" "nothing written"
  absent "${outputs[@]}"
  if [ "$command" = render_old_frames ]; then
    [ "$(ls -A "$work/out")" = frame_00000.png ] || fail "--out holds $(ls -A "$work/out" | head -3)"
    [ "$(cat "$work/out/frame_00000.png")" = old ] && [ "$(cat "$work/sheet.png")" = old ] ||
      fail "the earlier frame or sheet was replaced"
  fi
  no_temporaries
  echo "ok: $(cat "$work/stderr")"
}

case $case in
  render_out_dev_full | render_out_symlink) refused_output render --out "${case#render_out_}" ;;
  render_frame_*) refused_output render --frame "${case#render_frame_}" ;;
  render_sheet_*) refused_output render --sheet "${case#render_sheet_}" ;;
  trace_csv_*) refused_output trace --csv "${case#trace_csv_}" ;;
  trace_svg_*) refused_output trace --svg "${case#trace_svg_}" ;;
  export_out_*) refused_output export --out "${case#export_out_}" ;;
  bench_json_*) refused_output bench --json "${case#bench_json_}" ;;
  *_full_disk) full_disk "${case%_full_disk}" ;;
  *_sigint) interrupted "${case%_sigint}" INT 130 ;;
  *_sigterm) interrupted "${case%_sigterm}" TERM 143 ;;
  *) fail "unknown case" ;;
esac
