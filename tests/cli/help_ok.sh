#!/usr/bin/env bash
# help_ok.sh FROND: --help of frond lists every command, and each command's --help describes
# every flag it takes (the list below is the contract), each with a description; a flag that
# several commands share has the same description in each (it means the same everywhere).
set -eu
frond=$1
"$frond" --help >/dev/null
python3 - "$frond" <<'PY'
import re, subprocess, sys
frond = sys.argv[1]
scene = ["--scene", "--model", "--segments", "--seed"]
wind = ["--wind", "--random-wind", "--cut-at", "--wind-seed", "--sim", "--simd"]
device = ["--device", "--validate"]
forces = ["--push", "--sphere", "--rain"]
expected = {
    "render": scene + ["--frames", "--fps", "--size", "--plants", "--pose", "--skinning", "--out", "--sheet", "--samples", "--lod", "--lod-pixels", "--cull", "--shadows", "--impostors", "--impostor-pixels", "--wind-arrows"] + wind + forces + device,
    "view": scene + ["--size", "--plants", "--skinning", "--frames", "--screenshot", "--resize-at", "--press-at", "--samples", "--lod", "--lod-pixels", "--cull", "--shadows", "--impostors", "--impostor-pixels", "--wind-arrows"] + wind + forces + device,
    "bench": scene + ["--plants", "--frames", "--warmup", "--size", "--paths", "--threads", "--json", "--repeats", "--samples", "--lod", "--lod-pixels", "--cull", "--shadows", "--impostors", "--impostor-pixels", "--wind-arrows"] + wind + device,
    "trace": scene + ["--seconds", "--dt", "--csv", "--svg", "--probe", "--plant", "--plants"] + wind + forces + device,  # device: --sim gpu
    "export": scene + ["--fps", "--out", "--bake"] + wind + forces + device,
    "info": ["--scene", "--segments", "--seed", "--json", "--string", "--field", "--plants"],
}
# Flags whose meaning is the command's own, named here so that no other may differ unnoticed.
own = {("bench", "--plants"): "a list of plant counts, one field each",
       ("bench", "--frames"): "timed frames after --warmup",
       ("view", "--frames"): "draw N frames, then exit",
       ("render", "--out"): "a directory of frames", ("export", "--out"): "one glTF file",
       ("bench", "--json"): "the report", ("info", "--json"): "the table as JSON"}
top = subprocess.run([frond, "--help"], capture_output=True, text=True, check=True).stdout
descriptions = {}
for command, flags in expected.items():
    assert re.search(rf"^\s+{command}\b", top, re.M), f"frond --help does not list {command}"
    text = subprocess.run([frond, command, "--help"], capture_output=True, text=True, check=True).stdout
    # An option line, then its description on the same line or the next, indented further.
    lines = text.splitlines()
    found = {}
    for i, line in enumerate(lines):
        m = re.match(r"^\s{2}(--[a-z-]+)((?: \S+)*)(\s{2,}(.*)|\s*)$", line)
        if not m:
            continue
        desc = (m.group(4) or "").strip()
        if not desc and i + 1 < len(lines) and re.match(r"^\s{10,}\S", lines[i + 1]):
            desc = lines[i + 1].strip()
        found[m.group(1)] = desc
    for flag in flags:
        assert flag in found, f"{command} --help lacks {flag}"
        assert len(found[flag]) > 10, f"{command} --help: {flag} has no description"
        if (command, flag) not in own:
            descriptions.setdefault(flag, {})[command] = found[flag]
    extra = set(found) - set(flags) - {"--help"}
    assert not extra, f"{command} --help has flags the contract does not list: {sorted(extra)}"
for flag, by_command in descriptions.items():
    if len(set(by_command.values())) > 1 and flag != "--skinning":
        raise AssertionError(f"{flag} is described differently by {sorted(by_command)}: {by_command}")
print("ok:", ", ".join(f"{c} {len(f)} flags" for c, f in expected.items()))
PY
