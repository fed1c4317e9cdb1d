#!/usr/bin/env bash
# Renders the public Hydra scene corpus (Ray-Tracing-Systems/HydraAPI-tests, 3dsMaxTests/: scenes
# exported by the Hydra 3ds Max plugin, with HydraCore2's images in Reference/) in every
# integrator and compares each render with its reference image.
#
#   scripts/run_hydra_corpus.sh DIR [--full | --div N] [--spp N] [--integrators "spectral spec32 fourier"]
#                               [--only "004 328 ..."] [--out out/corpus] [--reuse] [--bin PATH]
#
# DIR: a checkout of HydraAPI-tests, or its 3dsMaxTests folder (nothing of it is copied).
#   --full          render at the reference's size (default: half of it in each direction)
#   --div N         render at the reference's size / N (a quick look: --div 4 --spp 16)
#   --spp N         samples per pixel (default 256)
#   --integrators   which integrators (default "spectral spec32 fourier")
#   --only          scene name prefixes to run (default: every scene)
#   --out           output folder (default out/corpus): <scene>/<integrator>.exr, logs, JSON, the
#                   contact sheets sheets/<scene>.png (reference | spec32 render) and report.md
#   --reuse         keep renders that exist already (assemble a report from pieces)
#   --report-only   render nothing: write the table from what <out> holds (an interrupted run)
#   --bin           the hydra-fourier executable (default build/tools/hydra-fourier)
# Environment: HF_LOCK, when set, prefixes the work of each scene (validation, renders, comparisons:
# one command per scene), for example a wrapper that serialises jobs on a machine others use too.
#
# Comparison (hydra-fourier compare, docs/corpus.md): the reference PNG is decoded with the
# scene's <tmGamma> (HydraCore2 writes its 8-bit images with that power curve; sRGB when absent)
# and box-filtered to the render's size; both images clamped to [0, 1] per pixel, averaged over
# 8 x 8 pixel blocks, mean CIE76 dE of the blocks; the per-channel ratio of the image means
# (ours / reference). fourier is also compared with spec32 the same way. Furnace scenes (names
# containing "Furnance"): the worst 16 x 16 tile's luminance relative to the corner background, of
# ours and of the reference.
# The table goes to stdout and <out>/report.md, with a sentence per scene outside the bound from
# scripts/hydra_corpus_notes.tsv (scene prefix <TAB> sentence) where one is written.
set -euo pipefail
# shellcheck source=scripts/corpus_common.sh
source "$(dirname "$0")/corpus_common.sh"

# One scene: validation, the renders, the comparisons (run under $LOCK as one command).
run_scene() {
  local scene=$1 xml=$2 ref=$3 sd=$4 w=$5 h=$6
  local gamma gammaopt=() integ exr sheet furnace
  gamma=$(grep -o '<tmGamma>[^<]*' "$xml" | head -1 | sed 's/<tmGamma>//' || true)
  [ -n "$gamma" ] && gammaopt=(--gamma-a "$gamma")
  if ! "$BIN" validate "$xml" >"$sd/validate.out" 2>"$sd/validate.err"; then
    echo "   does not load: $(tail -1 "$sd/validate.err")" >&2
    return 0
  fi
  for integ in $INTEGRATORS; do
    exr="$sd/$integ.exr"
    if [ "$REUSE" = 0 ] || [ ! -f "$exr" ]; then
      if ! "$BIN" -in "$xml" -out "$exr" -width "$w" -height "$h" -spp "$SPP" -integrator "$integ" \
          >"$sd/$integ.log" 2>&1; then
        echo "   $integ failed: $(tail -1 "$sd/$integ.log")" >&2
        rm -f "$exr"
        continue
      fi
    fi
    sheet=()
    [ "$integ" = spec32 ] && sheet=(--side-by-side "$OUT/sheets/$scene.png")
    furnace=()
    case "$scene" in *Furnance*) furnace=(--furnace 16) ;; esac
    "$BIN" compare "$ref" "$exr" --fit --block 8 "${gammaopt[@]}" "${furnace[@]}" "${sheet[@]}" --json \
      >"$sd/$integ.json" 2>"$sd/$integ.compare.err" || echo "   compare $integ failed: $(cat "$sd/$integ.compare.err")" >&2
  done
  if [ -f "$sd/fourier.exr" ] && [ -f "$sd/spec32.exr" ]; then
    "$BIN" compare "$sd/spec32.exr" "$sd/fourier.exr" --block 8 --json >"$sd/fourier_vs_spec32.json" 2>/dev/null || true
  fi
}

# Re-entry for one scene (behind HF_LOCK, when set).
if [ "${HF_CORPUS_SCENE_WORKER:-}" = 1 ]; then
  run_scene "$@"
  exit 0
fi


usage() { sed -n '2,31p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
[ $# -ge 1 ] || usage
DIR=""
FULL=0
DIV=2
SPP=256
INTEGRATORS="spectral spec32 fourier"
ONLY=""
OUT=out/corpus
REUSE=0
REPORT_ONLY=0
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN="$ROOT/build/tools/hydra-fourier"
while [ $# -gt 0 ]; do
  case "$1" in
    --full) FULL=1; DIV=1 ;;
    --div) DIV=$2; shift; [ "$DIV" -ge 1 ] 2>/dev/null || { echo "run_hydra_corpus.sh: --div needs a positive integer" >&2; exit 2; }
           [ "$DIV" = 1 ] && FULL=1 ;;
    --spp) SPP=$2; shift ;;
    --integrators) INTEGRATORS=$2; shift ;;
    --only) ONLY=$2; shift ;;
    --out) OUT=$2; shift ;;
    --reuse) REUSE=1 ;;
    --report-only) REPORT_ONLY=1 ;;
    --bin) BIN=$2; shift ;;
    -h|--help) usage ;;
    -*) echo "run_hydra_corpus.sh: unknown option $1" >&2; exit 2 ;;
    *) [ -z "$DIR" ] || { echo "run_hydra_corpus.sh: more than one DIR" >&2; exit 2; }; DIR=$1 ;;
  esac
  shift
done
[ -n "$DIR" ] || usage
DIR=$(corpus_dir run_hydra_corpus.sh "$DIR" "$BIN")
mkdir -p "$OUT/sheets"
OUT=$(cd "$OUT" && pwd)
LOCK=${HF_LOCK:-}


mapfile -t scenes < <(corpus_scenes "$DIR" "$ONLY")
for scene in "${scenes[@]}"; do
  [ "$REPORT_ONLY" = 1 ] && break
  scenedir="$DIR/$scene/"
  xml="$scenedir/statex_00001.xml"
  ref="$DIR/Reference/$scene.png"
  sd="$OUT/$scene"
  mkdir -p "$sd"
  read -r rw rh < <(png_size "$ref")
  # the reference must be an integer multiple of the render (compare --fit box-filters it down)
  d=$DIV
  while [ $((rw % d)) != 0 ] || [ $((rh % d)) != 0 ]; do d=$((d - 1)); done
  w=$((rw / d)); h=$((rh / d))
  echo "== $scene (${w}x${h}, $SPP spp)" >&2
  # Files the scene names (loc="...") that this copy of the corpus lacks: the scene is reported as
  # incomplete, naming them, and left out of the counts (it is still rendered when it loads).
  : >"$sd/missing.txt"
  grep -o 'loc="[^"]*"' "$xml" | sed 's/^loc="//; s/"$//' | { grep -v '\.c$' || true; } | sort -u | while read -r f; do
    [ -e "$scenedir/$f" ] || echo "$f" >>"$sd/missing.txt"
  done
  if [ -n "$LOCK" ]; then
    HF_CORPUS_SCENE_WORKER=1 BIN="$BIN" OUT="$OUT" SPP="$SPP" INTEGRATORS="$INTEGRATORS" REUSE="$REUSE" \
      $LOCK bash "$0" "$scene" "$xml" "$ref" "$sd" "$w" "$h"
  else
    run_scene "$scene" "$xml" "$ref" "$sd" "$w" "$h"
  fi
done

python3 - "$DIR" "$OUT" "$SPP" "$DIV" "$INTEGRATORS" "$ROOT/scripts/hydra_corpus_notes.tsv" "$ONLY" <<'EOF'
import json, os, re, sys
DIR, OUT, SPP, DIV, INTEG, NOTES, ONLY = sys.argv[1:8]
sys.path.insert(0, os.path.dirname(NOTES))
from render_summary import preparation_seconds, time_phases
integs = INTEG.split()
notes = {}
if os.path.exists(NOTES):
    for line in open(NOTES, encoding="utf-8"):
        if line.strip() and not line.startswith("#") and "\t" in line:
            k, v = line.rstrip("\n").split("\t", 1)
            notes[k] = v
def note_for(scene):
    for k, v in notes.items():
        if scene.startswith(k):
            return v
    return ""
def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except Exception:
        return None
scenes = sorted(d for d in os.listdir(DIR) if os.path.isfile(os.path.join(DIR, d, "statex_00001.xml"))
                and os.path.isfile(os.path.join(DIR, "Reference", d + ".png")))
if ONLY:
    scenes = [s for s in scenes if any(s.startswith(p) for p in ONLY.split())]
rows, missing, complete = [], [], []
stats = {"loads": 0, "within": 0, "fourier_ok": 0, "furnace_ok": 0, "furnace": 0}
for s in scenes:
    sd = os.path.join(OUT, s)
    err = open(os.path.join(sd, "validate.err")).read() if os.path.exists(os.path.join(sd, "validate.err")) else ""
    out = open(os.path.join(sd, "validate.out")).read() if os.path.exists(os.path.join(sd, "validate.out")) else ""
    loads = "OK" in out.split()
    warn_lines = [l for l in err.splitlines() if ": warning: " in l]
    nwarn = 0
    m = re.search(r"warnings:\s+(\d+)", out)
    if m: nwarn = int(m.group(1))
    row = {"scene": s, "loads": loads, "warnings": nwarn, "worst": ""}
    if not loads:
        last = err.strip().splitlines()[-1] if err.strip() else "not run"
        mf = re.search(r"'([^']+)' not found", last)
        if mf and not os.path.exists(os.path.join(DIR, mf.group(1))) and not os.path.exists(mf.group(1)):
            missing.append((s, os.path.relpath(mf.group(1), os.path.join(DIR, s))))
            row["worst"] = "missing file " + missing[-1][1] + " (stored copy incomplete)"
            row["missing"] = True
        else:
            row["worst"] = last.split(": ", 1)[-1][:120]
    else:
        # the warning kind with the most occurrences (summary lines "... (and N more like it ...)")
        best, bestn = "", -1
        for l in warn_lines:
            mm = re.search(r"\(and (\d+) more like it", l)
            n = 1 + (int(mm.group(1)) if mm else 0)
            msg = l.split(": warning: ", 1)[1]
            msg = re.sub(r" \(and \d+ more like it.*$", "", msg)
            if n > bestn: best, bestn = msg, n
        row["worst"] = best[:120]
    mpath = os.path.join(sd, "missing.txt")
    # procedural textures' .c files are matched by name and never read: not needed
    absent = [f for f in (open(mpath).read().split() if os.path.exists(mpath) else []) if not f.endswith(".c")]
    if absent and not row.get("missing"):
        missing.append((s, ", ".join(absent)))
        row["missing"] = True
        row["worst"] = "missing file " + ", ".join(absent) + " (stored copy incomplete; loads: unused)"
    if not row.get("missing"): complete.append(s)
    if loads and not row.get("missing"): stats["loads"] += 1
    for i in integs:
        j = load(os.path.join(sd, i + ".json"))
        log = os.path.join(sd, i + ".log")
        t = None
        if os.path.exists(log):
            mt = time_phases(open(log).read())
            if mt: t = mt["render"] + preparation_seconds(mt)
        row["t_" + i] = t
        row["de_" + i] = j["block_delta_e"] if j else None
        if j and j.get("mean_a") and j.get("mean_b"):
            row["ratio_" + i] = [b / a if a > 0 else float("nan") for a, b in zip(j["mean_a"], j["mean_b"])]
        if j and "furnace_a" in j:
            row["furnace_ref"], row["furnace_" + i] = j["furnace_a"], j["furnace_b"]
    fv = load(os.path.join(sd, "fourier_vs_spec32.json"))
    row["f_vs_s"] = fv["block_delta_e"] if fv else None
    de = row.get("de_spec32")
    ok = not row.get("missing")
    if ok and de is not None and de <= 6: stats["within"] += 1
    if ok and row["f_vs_s"] is not None and row["f_vs_s"] <= 1.0: stats["fourier_ok"] += 1
    if ok and "furnace_spec32" in row:
        stats["furnace"] += 1
        if abs(row["furnace_spec32"]) <= 0.02: stats["furnace_ok"] += 1
    rows.append(row)

def f(v, fmt="%.2f"):
    return "–" if v is None else fmt % v
res = "reference size" if DIV == "1" else "reference size / " + DIV
lines = []
lines.append("# Hydra scene corpus (HydraAPI-tests 3dsMaxTests) against HydraCore2's reference images")
lines.append("")
lines.append("Rendered by `scripts/run_hydra_corpus.sh` at %s, %s spp; dE = mean CIE76 dE of 8x8-pixel block "
             "averages (linear sRGB clamped to [0, 1]) against the reference PNG; ratio = mean(ours) / "
             "mean(reference) per channel (spec32); fourier-spec32 = the same block dE between those two renders; "
             "furnace = worst 16x16 tile luminance / corner background − 1 (ours spec32; reference); time = "
             "render + prepare seconds." % (res, SPP))
lines.append("")
hdr = ["scene", "loads", "warnings"] + ["t " + i for i in integs] + ["dE " + i for i in integs] + \
      ["fourier-spec32", "ratio spec32 (R G B)", "furnace (ours; ref)", "worst feature missing"]
lines.append("| " + " | ".join(hdr) + " |")
lines.append("|" + "---|" * len(hdr))
for r in rows:
    ratio = r.get("ratio_spec32")
    cells = [r["scene"], "yes" if r["loads"] else ("missing file" if r.get("missing") else "no"), str(r["warnings"])]
    cells += [f(r.get("t_" + i), "%.1f") for i in integs]
    cells += [f(r.get("de_" + i)) for i in integs]
    cells += [f(r.get("f_vs_s"))]
    cells += [" ".join("%.3f" % v for v in ratio) if ratio else "–"]
    cells += ["%+.3f; %+.3f" % (r["furnace_spec32"], r["furnace_ref"]) if "furnace_spec32" in r else ""]
    cells += [r["worst"].replace("|", "/")]
    lines.append("| " + " | ".join(cells) + " |")
lines.append("")
n = len(complete)
lines.append("Complete scenes: %d (%d with a missing file in this copy: %s)." % (
    n, len(missing), ", ".join("%s (%s)" % (s, p) for s, p in missing) or "none"))
loads_complete = sum(1 for r in rows if r["loads"] and not r.get("missing"))
lines.append("")
lines.append("- load without --strict: %d of %d" % (loads_complete, n))
lines.append("- spec32 within block dE 6 of the reference: %d of %d" % (stats["within"], n))
lines.append("- fourier within block dE 1.0 of spec32: %d of %d" % (stats["fourier_ok"], n))
lines.append("- furnace scenes within 2%% of the background (spec32): %d of %d" % (stats["furnace_ok"], stats["furnace"]))
ref_bad = [(r["scene"], r["furnace_ref"]) for r in rows if "furnace_ref" in r and abs(r["furnace_ref"]) > 0.02]
if ref_bad:
    lines.append("- furnace scenes where HydraCore2's own reference is not within 2%%: %s" %
                 ", ".join("%s (%+.3f)" % x for x in ref_bad))
outside = [r for r in rows if not r.get("missing") and (r.get("de_spec32") is None or r["de_spec32"] > 6 or
           (r.get("f_vs_s") is not None and r["f_vs_s"] > 1.0) or
           ("furnace_spec32" in r and abs(r["furnace_spec32"]) > 0.02))]
if outside:
    lines.append("")
    lines.append("## Scenes outside the bounds")
    lines.append("")
    for r in outside:
        lines.append("- **%s** (spec32 dE %s, fourier-spec32 %s): %s" % (
            r["scene"], f(r.get("de_spec32")), f(r.get("f_vs_s")), note_for(r["scene"]) or "(no note written yet)"))
text = "\n".join(lines) + "\n"
open(os.path.join(OUT, "report.md"), "w").write(text)
sys.stdout.write(text)
EOF
