#!/usr/bin/env bash
# Chapter 6's heated-drum study at the reference's drum sizes (Table 11: circle and square 50 d,
# ellipses B = 0.5, 0.6, 0.7 with major axes 80, 72, 66 d; 4 mm beads, 4 d long and periodic),
# each run past its first revolution, then the tables in the reference's layout (Tables 8 and
# 10: k_mix; h_T and Pe; with Nu) from every run's summary.json, and Fig. 44's panel set
# (fig44.png: Poincaré section | temperature snapshot | depth-averaged map) of each half-full run.
#
#   bash scripts/chapter6.sh [OUT] [extra kiln run arguments]
#
# OUT defaults to out/chapter6. Run it again after a kill or a reboot and every unfinished run
# resumes from its last checkpoint. A finished run's results (summary.json, the heating, mixing
# and wall-contact CSVs, the run's closing lines, fig44.png) are copied to RESULTS (default
# docs/chapter6, committed): the tables read them there, and a run kept there is done, so a
# fresh clone goes on with the runs still missing. Environment:
#   SET=minimal (default) circle and square, glass and aluminium, 5 and 18 rpm at fill 0.5, and
#                the circle at fill 0.25 (10 runs); SET=table10 all five shapes (20 runs);
#                SET=table8 the circle at fills 0.5, 0.37, 0.25 and 5, 10, 15 rpm (glass)
#   READING=stated (default) k = 1 and 1000 W/(m K) as section 6 states them;
#           READING=diffusivity k = alpha rho c from the quoted diffusivities (glass 7.9e-7,
#           aluminium 7.4e-5 m2/s with rho = 1000 kg/m3, c = 385 J/(kg K)): 0.304 and 28.5
#   REVOLUTIONS=1.5 (default) revolutions after settling
#   ONLY=text   only the runs whose name contains it (e.g. ONLY=square_al_18rpm)
#   RESULTS=dir where finished runs are kept (default docs/chapter6)
#   PARK=1      run nothing: park each unfinished run's last state (gzipped, with its
#               stats.csv and wall_time.csv) in RESULTS/<run>/parked, to be committed; a later
#               run of the script, in any clone, resumes from it. A run kept as finished drops
#               its parked checkpoint.
# Glass runs carry the aluminium bed as a companion temperature field ([heat.companion]), so
# each aluminium row comes from its glass run. On lavapipe (2 cores, two runs side by side) a
# 50 d drum takes 1.4-1.9 h for 1.5 revolutions at 18 rpm and about 4 h (circle) to 5 h
# (square) for 1.1 at 5 rpm: longer than a sitting, hence PARK; on a GPU, minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/chapter6}
shift || true
set_name=${SET:-minimal}
reading=${READING:-stated}
revolutions=${REVOLUTIONS:-1.5}
results=${RESULTS:-docs/chapter6}
source scripts/kiln_binary.sh
case "$reading" in
    stated) k_glass=1.0 k_al=1000.0 ;;
    diffusivity) k_glass=0.30415 k_al=28.49 ;;
    *) echo "READING=$reading: expected stated or diffusivity" >&2; exit 2 ;;
esac

# shape:diameter_d:aspect (aspect "-" for none)
declare -A size=([circle]="circle:50:-" [square]="square:50:-" [ellipse0.5]="ellipse:80:0.5"
    [ellipse0.6]="ellipse:72:0.6" [ellipse0.7]="ellipse:66:0.7")
cases=()
case "$set_name" in
    minimal)
        for shape in circle square; do for mat in glass al; do for rpm in 5 18; do
            cases+=("$shape $mat $rpm 0.5"); done; done; done
        cases+=("circle glass 5 0.25" "circle glass 18 0.25") ;;
    table10)
        for shape in circle square ellipse0.5 ellipse0.6 ellipse0.7; do
            for mat in glass al; do for rpm in 5 18; do cases+=("$shape $mat $rpm 0.5"); done; done
        done ;;
    table8)
        for fill in 0.5 0.37 0.25; do for rpm in 5 10 15; do
            cases+=("circle glass $rpm $fill"); done; done ;;
    *) echo "SET=$set_name: expected minimal, table10 or table8" >&2; exit 2 ;;
esac

mkdir -p "$out" "$results"
# A run is finished when it completed and turned the revolutions now asked for.
finished() {
    [ -f "$1" ] && python3 - "$1" "$revolutions" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
sys.exit(0 if s["complete"] and (s["revolutions"] or 0) >= 0.999 * float(sys.argv[2]) else 1)
EOF
}
# The aluminium result of a glass run, from its companion field: the glass run's summary with
# the companion's heat numbers (the motion, k_mix and wall contacts are the same), its heating
# curve, and Fig. 44's panels of the companion field.
keep_companion() {
    local dir=$1 kept=$2 al=$3
    mkdir -p "$al"
    python3 - "$kept/summary.json" "$al/summary.json" "$(basename "$al")" "$(basename "$kept")" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
c = s.pop("companion")
for key in ("h_t", "h_t_r_squared", "wall_conductance", "peclet", "nusselt"):
    s[key] = c[key]
s["scene"] = sys.argv[3]
s["companion_of"] = sys.argv[4]
json.dump(s, open(sys.argv[2], "w"), indent=2)
EOF
    cp "$dir/heating_al.csv" "$al/heating.csv"
    for f in mixing.csv wall_contacts.csv; do
        if [ -f "$dir/$f" ]; then cp "$dir/$f" "$al/"; fi
    done
    if [ "$fill" = 0.5 ]; then
        "$kiln" poincare --state "$dir/state.json" --companion --out "$al/fig44.png" || true
    fi
    { echo "(aluminium: the companion field of $(basename "$kept"), every k x $k_al / $k_glass)"
      cat "$kept/run.txt"; } > "$al/run.txt"
}

for c in "${cases[@]}"; do
    read -r shape mat rpm fill <<<"$c"
    IFS=: read -r kind diameter aspect <<<"${size[$shape]}"
    k=$k_glass; [ "$mat" = al ] && k=$k_al
    name="${shape}_${mat}_${rpm}rpm_f${fill}_${reading}"
    case "$name" in *"${ONLY:-}"*) ;; *) continue ;; esac
    dir="$out/$name"
    kept="$results/$name"
    if finished "$kept/summary.json"; then
        rm -rf "$kept/parked"
        continue
    fi
    if [ "$mat" = al ] && printf '%s\n' "${cases[@]}" | grep -qx "$shape glass $rpm $fill"; then
        echo "== $name: the companion field of ${shape}_glass_${rpm}rpm_f${fill}_${reading} (kept when that run finishes)"
        continue
    fi
    parked="$kept/parked"
    if [ -n "${PARK:-}" ]; then
        # The later of the last checkpoint and the state an interrupted run wrote.
        latest="$dir/checkpoint.json"
        if [ -f "$dir/state.json" ] && { [ ! -f "$latest" ] || [ "$dir/state.json" -nt "$latest" ]; }; then
            latest="$dir/state.json"
        fi
        if [ -f "$latest" ]; then
            mkdir -p "$parked"
            gzip -9c "$latest" > "$parked/checkpoint.json.gz.new"
            mv "$parked/checkpoint.json.gz.new" "$parked/checkpoint.json.gz"
            for f in stats.csv wall_time.csv; do cp "$dir/$f" "$parked/"; done
            echo "== $name: parked at step $(tail -n 1 "$dir/wall_time.csv" | cut -d, -f1) in $parked"
        fi
        continue
    fi
    if [ ! -f "$dir/checkpoint.json" ] && [ ! -f "$dir/state.json" ] \
        && [ -f "$parked/checkpoint.json.gz" ]; then
        mkdir -p "$dir"
        gunzip -c "$parked/checkpoint.json.gz" > "$dir/checkpoint.json"
        for f in stats.csv wall_time.csv; do cp "$parked/$f" "$dir/"; done
        echo "== $name: resumes from the checkpoint parked in $parked"
    fi
    # A run OUT already holds finished (by an older kiln) is only analysed again by this one.
    resume=()
    if [ -f "$dir/checkpoint.json" ] || [ -f "$dir/state.json" ]; then resume=(--resume); fi
    extra=()
    [ "$aspect" != "-" ] && extra+=(--set "container.aspect=$aspect")
    # A glass run carries the aluminium bed's temperatures as its companion field (only k
    # differs, and heat does not move the grains): one run gives both materials.
    [ "$mat" = glass ] && extra+=(--set heat.companion.label=al
        --set "heat.companion.conductivity_factor=$(python3 -c "print($k_al / $k_glass)")")
    echo "== $name"
    "$kiln" run scenarios/drum_heated.toml --output "$dir" "${resume[@]}" \
        --set "name=$name" --set "container.shape=$kind" --set "container.diameter_d=$diameter" \
        --set "container.rpm=$rpm" --set "fill.level=$fill" --set "material.glass.conductivity=$k" \
        --set "time.revolutions=$revolutions" \
        "${extra[@]}" "$@" | tee -a "$dir.log"
    # Fig. 44's panels of half-filled runs: Poincaré section | temperature | depth average.
    if [ "$fill" = 0.5 ]; then
        "$kiln" poincare --state "$dir/state.json" --out "$dir/fig44.png" || true
    fi
    if finished "$dir/summary.json"; then
        mkdir -p "$kept"
        rm -rf "$parked"
        for f in summary.json heating.csv mixing.csv wall_contacts.csv fig44.png; do
            if [ -f "$dir/$f" ]; then cp "$dir/$f" "$kept/"; fi
        done
        # The closing lines of the last session (an analysis-only one reports 0 s of wall).
        awk '/^done:/ { last = "" } { last = last $0 "\n" } END { printf "%s", last }' \
            "$dir.log" > "$kept/run.txt"
        if [ "$mat" = glass ] && [ -f "$dir/heating_al.csv" ]; then
            keep_companion "$dir" "$kept" "$results/${shape}_al_${rpm}rpm_f${fill}_${reading}"
        fi
    fi
done

[ -n "${PARK:-}" ] && exit 0

python3 - "$results" "$reading" <<'EOF'
import json, pathlib, sys
results, reading = pathlib.Path(sys.argv[1]), sys.argv[2]
# The reference's values: Table 10 (h_T [W/m2K], Pe; fill 0.5), Table 11 (k_mix [1/s], fill
# 0.5, 5 and 18 rpm) and Table 8 (k_mix of the glass circle over fills and 5-15 rpm; its
# fill-0.5 row, 1.1e-3 at 5 rpm, disagrees with Table 11's 2.7e-4 for the same drum).
TABLE10 = {
    "circle": {("glass", 5): (116, 3), ("glass", 18): (135, 16), ("al", 5): (230, 0.037), ("al", 18): (295, 0.17)},
    "square": {("glass", 5): (118, 6), ("glass", 18): (142, 23), ("al", 5): (238, 0.068), ("al", 18): (297, 0.24)},
    "ellipse0.5": {("glass", 5): (110, 10), ("glass", 18): (123, 18), ("al", 5): (239, 0.103), ("al", 18): (253, 0.20)},
    "ellipse0.6": {("glass", 5): (112, 9), ("glass", 18): (130, 17), ("al", 5): (225, 0.095), ("al", 18): (264, 0.18)},
    "ellipse0.7": {("glass", 5): (113, 6), ("glass", 18): (133, 24), ("al", 5): (240, 0.068), ("al", 18): (302, 0.26)},
}
TABLE11 = {"circle": {5: 2.7e-4, 18: 1.2e-3}, "square": {5: 4.0e-4, 18: 1.4e-3},
           "ellipse0.5": {5: 6.0e-4, 18: 1.2e-3}, "ellipse0.6": {5: 5.7e-4, 18: 1.1e-3},
           "ellipse0.7": {5: 4.1e-4, 18: 1.7e-3}}
TABLE8 = {"0.37": {5: 0.029, 10: 0.050, 15: 0.060}, "0.25": {5: 0.073, 10: 0.15, 15: 0.18}}
rows = {}
for f in sorted(results.glob("*/summary.json")):
    shape, mat, rpm, fill, rd = f.parent.name.rsplit("_", 4)
    if rd != reading:
        continue
    rows[(shape, mat, int(rpm.removesuffix("rpm")), fill.removeprefix("f"))] = json.loads(f.read_text())
def wall(s):
    # A companion field's row took no run of its own: its glass run's time covers both.
    if s.get("companion_of"):
        return "(in " + s["companion_of"].split("_")[0] + " glass)"
    return f"{(s.get('run_wall_s') or s['wall_s']) / 3600:.2f}{'' if s['complete'] else ' (unfinished)'}"
def num(v, fmt):
    return format(v, fmt) if isinstance(v, (int, float)) else "-"
lines = [f"Chapter 6, k read as {reading}: kiln beside the reference (ref.: Table 10 for h_T and Pe, "
         "Table 11 for k_mix at fill 0.5, Table 8 at other fills; - where it gives none).", "",
         "| shape | material | rpm | fill | h_T [W/m2K] | ref. | R2 | wall cond. [W/m2K] | k_mix [1/s] "
         "| ref. | Pe | ref. | Nu | wall contact [ms] | revolutions | wall [h] |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
for (shape, mat, rpm, fill), s in sorted(rows.items()):
    contact = s["wall_contact_mean_s"]
    h_ref, pe_ref = TABLE10.get(shape, {}).get((mat, rpm), (None, None)) if fill == "0.5" else (None, None)
    if fill == "0.5":
        k_ref = TABLE11.get(shape, {}).get(rpm)
    else:
        k_ref = TABLE8.get(fill, {}).get(rpm) if shape == "circle" and mat == "glass" else None
    lines.append(f"| {shape} | {mat} | {rpm} | {fill} | {num(s['h_t'], '.1f')} | {num(h_ref, 'g')} | "
                 f"{num(s['h_t_r_squared'], '.3f')} | {num(s.get('wall_conductance'), '.3g')} | "
                 f"{num(s['k_mix'], '.2e')} | {num(k_ref, '.1e')} | "
                 f"{num(s['peclet'], '.3g')} | {num(pe_ref, 'g')} | {num(s['nusselt'], '.3g')} | "
                 f"{num(contact * 1e3 if contact else None, '.2f')} | {(s['revolutions'] or 0.0):.2f} | "
                 f"{wall(s)} |")
text = "\n".join(lines) + "\n"
(results / f"table_{reading}.md").write_text(text)
print(text, end="")
EOF
