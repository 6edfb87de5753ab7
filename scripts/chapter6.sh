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
# resumes from its last checkpoint; finished runs are kept. Environment:
#   SET=minimal (default) circle and square, glass and aluminium, 5 and 18 rpm at fill 0.5, and
#                the circle at fill 0.25 (10 runs); SET=table10 all five shapes (20 runs);
#                SET=table8 the circle at fills 0.5, 0.37, 0.25 and 5, 10, 15 rpm (glass)
#   READING=stated (default) k = 1 and 1000 W/(m K) as section 6 states them;
#           READING=diffusivity k = alpha rho c from the quoted diffusivities (glass 7.9e-7,
#           aluminium 7.4e-5 m2/s with rho = 1000 kg/m3, c = 385 J/(kg K)): 0.304 and 28.5
#   REVOLUTIONS=1.5 (default) revolutions after settling
#   ONLY=text   only the runs whose name contains it (e.g. ONLY=square_al_18rpm)
# On lavapipe a 50 d drum turns 1.5 revolutions at 5 rpm in about 1.5 hours (18 rpm: a third of
# that): an overnight job for the minimal set; on a GPU, minutes.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/chapter6}
shift || true
set_name=${SET:-minimal}
reading=${READING:-stated}
revolutions=${REVOLUTIONS:-1.5}
kiln=${KILN:-}
if [ -z "$kiln" ]; then
    cargo build --release --quiet
    kiln=target/release/kiln
fi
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

mkdir -p "$out"
for c in "${cases[@]}"; do
    read -r shape mat rpm fill <<<"$c"
    IFS=: read -r kind diameter aspect <<<"${size[$shape]}"
    k=$k_glass; [ "$mat" = al ] && k=$k_al
    name="${shape}_${mat}_${rpm}rpm_f${fill}_${reading}"
    case "$name" in *"${ONLY:-}"*) ;; *) continue ;; esac
    dir="$out/$name"
    if [ -f "$dir/summary.json" ] && grep -q '"complete": true' "$dir/summary.json"; then
        continue
    fi
    resume=()
    if [ -f "$dir/checkpoint.json" ] || [ -f "$dir/state.json" ]; then resume=(--resume); fi
    extra=()
    [ "$aspect" != "-" ] && extra+=(--set "container.aspect=$aspect")
    echo "== $name"
    "$kiln" run scenarios/drum_heated.toml --output "$dir" "${resume[@]}" \
        --set "name=$name" --set "container.shape=$kind" --set "container.diameter_d=$diameter" \
        --set "container.rpm=$rpm" --set "fill.level=$fill" --set "material.glass.conductivity=$k" \
        --set "time.revolutions=$revolutions" \
        "${extra[@]}" "$@" | tee "$dir.log"
    # Fig. 44's panels of half-filled runs: Poincaré section | temperature | depth average.
    if [ "$fill" = 0.5 ]; then
        "$kiln" poincare --state "$dir/state.json" --out "$dir/fig44.png" || true
    fi
done

python3 - "$out" "$reading" <<'EOF'
import json, pathlib, sys
out, reading = pathlib.Path(sys.argv[1]), sys.argv[2]
rows = {}
for f in sorted(out.glob("*/summary.json")):
    s = json.loads(f.read_text())
    shape, mat, rpm, fill, rd = f.parent.name.rsplit("_", 4)
    if rd != reading:
        continue
    rows[(shape, mat, rpm.removesuffix("rpm"), fill.removeprefix("f"))] = s
def num(v, fmt):
    return format(v, fmt) if isinstance(v, (int, float)) else "-"
lines = [f"chapter 6, k read as {reading}: kiln's values (the reference's Table 10 / Table 8 beside them in docs)",
         "", "shape        material  rpm  fill   h_T [W/m2K]  R2     k_mix [1/s]  Pe      Nu      revolutions  wall [h]"]
for (shape, mat, rpm, fill), s in sorted(rows.items()):
    turned = s["revolutions"] or 0.0
    lines.append(f"{shape:<12} {mat:<9} {rpm:>3}  {fill:<5}  {num(s['h_t'], '11.1f')}  {num(s['h_t_r_squared'], '.3f')}  "
                 f"{num(s['k_mix'], '11.2e')}  {num(s['peclet'], '6.3g')}  {num(s['nusselt'], '6.3g')}  "
                 f"{turned:11.2f}  {s['wall_s'] / 3600:8.2f}{'' if s['complete'] else '  (unfinished)'}")
text = "\n".join(lines) + "\n"
(out / f"table_{reading}.txt").write_text(text)
print(text, end="")
EOF
