#!/usr/bin/env bash
# The avatar app refuses bad input with a message naming the problem, a non-zero exit status and
# no output file. Usage: cli_errors.sh PATH/TO/avatar
set -u
app="$1"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
expect_error() {  # expect_error "message fragment" args...
  local fragment="$1"; shift
  local out
  out=$("$app" "$@" 2>&1); local rc=$?
  if [[ $rc -eq 0 ]]; then echo "FAIL: '$*' exited 0"; fail=1; return; fi
  if [[ "$out" != *"$fragment"* ]]; then echo "FAIL: '$*' said '$out', expected '$fragment'"; fail=1; fi
}
expect_error "voxel-size" build --sphere 20 --voxel-size 0 -o "$dir/a.vdb"
expect_error "voxel-size" build --sphere 20 --voxel-size -1e-5 -o "$dir/a.vdb"
expect_error "density" build --sphere 20 --voxel-size 1e-5 --density 0 -o "$dir/a.vdb"
expect_error "missing --voxel-size" build --sphere 20 -o "$dir/a.vdb"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\n' > "$dir/open.obj"
expect_error "not closed" build --mesh "$dir/open.obj" --voxel-size 1e-5 -o "$dir/a.vdb"
printf 'not a vdb file at all' > "$dir/junk.vdb"
expect_error "junk.vdb" info "$dir/junk.vdb"
expect_error "unknown verb" frobnicate
if [[ -e "$dir/a.vdb" ]]; then echo "FAIL: a partial output file was left behind"; fail=1; fi
# And the good path writes a file that info reads back.
"$app" build --sphere 16 --voxel-size 2e-5 -o "$dir/s.vdb" > /dev/null || { echo "FAIL: build"; fail=1; }
"$app" info "$dir/s.vdb" | grep -q "nodes=" || { echo "FAIL: info"; fail=1; }
"$app" build --morphology "$dir/none.txt" --voxel-size 2e-5 -o "$dir/m.vdb" 2>&1 | grep -q "none.txt" || { echo "FAIL: missing morphology file not named"; fail=1; }
# LS-DEM verbs: a malformed state file is named with its line; a resumed run equals a whole one.
mkdir -p "$dir/avatars"
"$app" build --sphere 12 --voxel-size 1e-4 -o "$dir/avatars/ball.txt" > /dev/null || { echo "FAIL: build morphology"; fail=1; }
printf 'cell 0.01 0.01 0.01\nball 0.001 0.002 0.003 1 0 0\n' > "$dir/bad_state.txt"
expect_error "bad_state.txt:2" step-bench --avatars "$dir/avatars" --state "$dir/bad_state.txt" --voxel-size 1e-4
expect_error "missing --voxel-size" step-bench --avatars "$dir/avatars" --state "$dir/bad_state.txt"
printf 'rock 0.001 0.002 0.003 1 0 0 0\n' > "$dir/unknown_state.txt"
expect_error "'rock'" step-bench --avatars "$dir/avatars" --state "$dir/unknown_state.txt" --voxel-size 1e-4
expect_error "exceeds the critical estimate" deposit --grains 20 --steps 10 --dt 1 -o "$dir/dt"
expect_error "--mode must be per-pair or per-node (got nodes)" deposit --grains 20 --steps 10 --mode nodes -o "$dir/mode"
whole=$("$app" deposit --grains 40 --steps 600 --checkpoint-every 300 --output-every 300 -o "$dir/whole" 2>/dev/null | grep DEPOSIT)
"$app" deposit --grains 40 --steps 300 --checkpoint-every 300 --output-every 300 -o "$dir/part" > /dev/null 2>&1
resumed=$("$app" deposit --grains 40 --steps 600 --checkpoint-every 300 --output-every 300 --resume "$dir/part/checkpoint.bin" -o "$dir/part" 2>/dev/null | grep DEPOSIT)
if [[ -z "$whole" || "$whole" != "$resumed" ]]; then echo "FAIL: resumed deposit differs: '$whole' vs '$resumed'"; fail=1; fi
[[ -s "$dir/whole/timeseries.csv" && -s "$dir/whole/grains_00000600.vtk" && -s "$dir/whole/final_state.txt" ]] || { echo "FAIL: deposit outputs missing"; fail=1; }
# Triaxial configs: unknown key, wrong sign, a percentage for a strain, not a number.
printf 'grains = 100\ncell_presure_Pa = 1e5\n' > "$dir/t1.cfg"
expect_error "t1.cfg:2: unknown key 'cell_presure_Pa'" triaxial "$dir/t1.cfg" -o "$dir/tx"
printf 'cell_pressure_Pa = -1e5\n' > "$dir/t2.cfg"
expect_error "cell_pressure_Pa = -1e5 must be positive" triaxial "$dir/t2.cfg" -o "$dir/tx"
printf 'axial_strain = 15\n' > "$dir/t3.cfg"
expect_error "axial_strain must be below 0.5" triaxial "$dir/t3.cfg" -o "$dir/tx"
printf 'd50_m = 0.34mm\n' > "$dir/t4.cfg"
expect_error "is not a number" triaxial "$dir/t4.cfg" -o "$dir/tx"
printf 'form = flexible\n' > "$dir/t5.cfg"
expect_error "form must be rigid" triaxial "$dir/t5.cfg" -o "$dir/tx"
printf 'form = membrane\nplaten_tilts = 2\n' > "$dir/t6.cfg"
expect_error "platen_tilts" triaxial "$dir/t6.cfg" -o "$dir/tx"
printf 'target_porosity = 0.1\n' > "$dir/t8.cfg"
expect_error "target_porosity must lie between 0.25 and 0.65" triaxial "$dir/t8.cfg" -o "$dir/tx"
printf 'state_file = given.txt\n' > "$dir/t7.cfg"
expect_error "state_file and avatars_dir go together" triaxial "$dir/t7.cfg" -o "$dir/tx"
if [[ -e "$dir/tx" ]]; then echo "FAIL: a refused triaxial config left an output folder"; fail=1; fi
# A given specimen: grains placed from a state file, avatars from a folder (paths relative to
# the config); every grain is in the run.
mkdir -p "$dir/given/av"
"$app" build --sphere 12 --voxel-size 2.8e-5 -o "$dir/given/av/ball.vdb" > /dev/null
for k in 0 1 2; do for i in -1 0 1; do for j in -1 0 1; do
  echo "ball $(awk "BEGIN {print $i * 3.6e-4}") $(awk "BEGIN {print $j * 3.6e-4}") $(awk "BEGIN {print $k * 3.6e-4}") 1 0 0 0"
done; done; done > "$dir/given/state.txt"
printf 'state_file = state.txt\navatars_dir = av\naxial_strain = 0.005\n' > "$dir/given/g.cfg"
"$app" triaxial "$dir/given/g.cfg" -o "$dir/given/out" 2>/dev/null | grep -q "TRIAXIAL form=rigid grains=27 " || { echo "FAIL: triaxial of a given specimen"; fail=1; }
# Analysis: two stations at least, files named, one label per station; a DEM state file is a
# station (the same one twice: nothing moved, so no band, but every table is written).
expect_error "at least two station files" analyze "$dir/whole/final_state.txt" -o "$dir/an"
expect_error "absent.csv" analyze "$dir/whole/final_state.txt" "$dir/absent.csv" -o "$dir/an"
expect_error "2 labels given for 3 stations" analyze "$dir/whole/final_state.txt" "$dir/whole/final_state.txt" "$dir/whole/final_state.txt" --labels 0,1 -o "$dir/an"
"$app" analyze "$dir/whole/final_state.txt" "$dir/whole/final_state.txt" -o "$dir/an2" > /dev/null 2>&1 || { echo "FAIL: analyze of two state files"; fail=1; }
[[ -s "$dir/an2/bands.csv" && -s "$dir/an2/pair_000_001/grains.csv" ]] || { echo "FAIL: analyze outputs missing"; fail=1; }
# diagnose: measured files and model names checked before any simulation.
{ echo '# porosity0=0.4'; echo 'axial_strain,volumetric_strain,q_kPa,p_kPa'
  for i in $(seq 0 20); do echo "0.00$i,0,$((i * 5)),$((100 + i * 5 / 3))"; done; } > "$dir/m1.csv"
cp "$dir/m1.csv" "$dir/m2.csv"
expect_error "at least two measured tests" diagnose --measured "$dir/m1.csv" -o "$dir/dg"
expect_error "unknown model 'breakage'" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --candidates breakage -o "$dir/dg"
expect_error "porosity-tolerance must be 0 (off)" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --porosity-tolerance -0.01 -o "$dir/dg"
expect_error "pressure-group must be 0 (off)" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --pressure-group -0.1 -o "$dir/dg"
printf 'eps1 epsv eps3 epsq e q p eta\n[%%] [%%] [%%] [%%] [-] [MPa] [kPa] [-]\n\n' > "$dir/T1.dat"
expect_error "column q is in [MPa]" diagnose --measured "$dir/T1.dat" "$dir/m2.csv" -o "$dir/dg"
expect_error "T9" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --calibrate T9 --grains 8 -o "$dir/dg"
printf 'height_m,radius_m\n0,0.035\n0.05,0.036\n0.1,0.035\n' > "$dir/p1.csv"
expect_error "names test T7, which is not among" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --radius-profile T7="$dir/p1.csv" -o "$dir/dg"
expect_error "takes TEST=FILE" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --radius-profile "$dir/p1.csv" -o "$dir/dg"
printf 'height_m,radius_m\n0,0.035\n' > "$dir/p2.csv"
printf 'rotx_rad,roty_rad,rotz_rad\n0,0,0.1\n' > "$dir/k1.csv"
expect_error "k1.csv: grain rotations of at least 5" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --kinematics m2="$dir/k1.csv" -o "$dir/dg"
expect_error "p2.csv: a radius profile needs at least 3" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --radius-profile m1="$dir/p2.csv" -o "$dir/dg"
# Grain information: the sand's shape statistics or its own avatars, each checked before a run.
expect_error "give the grains once" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --sand-atlas "$dir/atlas.csv" --avatars "$dir" -o "$dir/dg"
expect_error "leave out --d50" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --avatars "$dir" --d50 3e-4 -o "$dir/dg"
expect_error "--shape makes generic grains" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --avatars "$dir" --shape sphere -o "$dir/dg"
expect_error "$dir/none: no such avatar folder" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --avatars "$dir/none" -o "$dir/dg"
expect_error "atlas.csv: cannot open the Sand Atlas table" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --sand-atlas "$dir/atlas.csv" -o "$dir/dg"
expect_error "--contact-mode must be per-pair or per-node" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --contact-mode nodes -o "$dir/dg"
expect_error "--profiled-parameters takes a count of parameters" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --profiled-parameters 1.5 -o "$dir/dg"
[[ -e "$dir/dg" ]] && { echo "FAIL: diagnose left output (or a checkpoint) after an error"; fail=1; }
# A checkpoint written with other simulator options is refused, not replayed.
mkdir -p "$dir/dg2" && printf '# avatar diagnosis checkpoint 1\noptions grains 7\n' > "$dir/dg2/checkpoint.txt"
expect_error "written by a diagnosis of other inputs" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" -o "$dir/dg2"
# A triaxial run resumed from its checkpoint ends exactly where an uninterrupted one does.
for form in rigid membrane; do
  for strain in 0.006 0.003; do
    printf "form = $form\ngrains = 120\ngrains_across = 5\nshape = sphere\naxial_strain = $strain\noutput_every_strain = 0.003\n" > "$dir/r$strain.cfg"
  done
  "$app" triaxial "$dir/r0.006.cfg" -o "$dir/whole_$form" > /dev/null 2>&1
  "$app" triaxial "$dir/r0.003.cfg" -o "$dir/part_$form" > /dev/null 2>&1
  "$app" triaxial "$dir/r0.006.cfg" -o "$dir/part_$form" --resume > /dev/null 2>&1 || { echo "FAIL: triaxial --resume ($form)"; fail=1; }
  if ! cmp -s <(tail -1 "$dir/whole_$form/curves.csv") <(tail -1 "$dir/part_$form/curves.csv"); then echo "FAIL: resumed triaxial differs ($form)"; fail=1; fi
  # Every row and column, the ones read back from before the resume included.
  cmp -s "$dir/whole_$form/curves.csv" "$dir/part_$form/curves.csv" || { echo "FAIL: resumed triaxial curves.csv differs ($form)"; fail=1; }
done
expect_error "checkpoint.txt" triaxial "$dir/r0.006.cfg" -o "$dir/nothing_here" --resume
# The membrane run's final radius profile is what diagnose reads as a measured one (read before
# the run is refused for its calibration set).
[[ $(wc -l < "$dir/whole_membrane/radius_profile.csv") -gt 4 ]] || { echo "FAIL: membrane radius_profile.csv"; fail=1; }
expect_error "T9" diagnose --measured "$dir/m1.csv" "$dir/m2.csv" --radius-profile m1="$dir/whole_membrane/radius_profile.csv" --calibrate T9 --grains 8 -o "$dir/dg"
printf 'form = membrane\ngrains = 60\ngrains_across = 3\nshape = sphere\n' > "$dir/thin.cfg"
expect_error "grains_across must be at least 5" triaxial "$dir/thin.cfg" -o "$dir/thin"
# Imaging verbs: bad scans are named with the fix and leave no output folder; a specimen is
# scanned, imaged (same grain count) and tracked against a second scan of it (no motion).
mkdir -p "$dir/spec/avatars"
"$app" build --sphere 16 --voxel-size 1e-5 -o "$dir/spec/avatars/ball.vdb" > /dev/null || { echo "FAIL: build ball"; fail=1; }
printf 'ball 0.0001 0.0001 0.0001 1 0 0 0\nball 0.00026 0.0001 0.0001 1 0 0 0\nball 0.00043 0.00011 0.0001 1 0 0 0\n' > "$dir/spec/final_state.txt"
"$app" scan "$dir/spec" --voxel-size 1e-5 --seed 1 -o "$dir/scans/a.tif" > /dev/null 2>&1 || { echo "FAIL: scan"; fail=1; }
"$app" scan "$dir/spec" --voxel-size 1e-5 --seed 2 -o "$dir/scans/b.hdr" > /dev/null 2>&1 || { echo "FAIL: scan raw"; fail=1; }
"$app" image "$dir/scans/a.tif" -o "$dir/img" 2>/dev/null | grep -q "grains=3 " || { echo "FAIL: image found other than 3 grains"; fail=1; }
[[ -f "$dir/img/final_state.txt" && -f "$dir/img/grains.csv" && -f "$dir/img/scene.vdb" ]] || { echo "FAIL: image outputs"; fail=1; }
# The grain table ends with each grain's own intensity: one mineral, the same to 2 %.
awk -F, 'NR == 1 { ok = ($16 == "intensity"); lo = 1e30; hi = 0 } NR > 1 { lo = ($16 < lo) ? $16 : lo; hi = ($16 > hi) ? $16 : hi }
         END { exit !(ok && lo > 0 && hi < 1.02 * lo) }' "$dir/img/grains.csv" || { echo "FAIL: grains.csv intensity column"; fail=1; }
"$app" image "$dir/scans/a.tif" --evolution region --image-grain-intensity -o "$dir/img_region" 2>/dev/null | grep -q "grains=3 " || { echo "FAIL: image --evolution region"; fail=1; }
"$app" track "$dir/scans/a.tif" "$dir/scans/b.hdr" -o "$dir/trk" 2>/dev/null | grep -q "tracked=3 " || { echo "FAIL: track"; fail=1; }
# A still specimen: every tracked translation below 0.1 voxel.
awk -F, 'NR > 1 { t = sqrt($3*$3 + $4*$4 + $5*$5); if (t > 0.1) bad = 1 } END { exit bad }' "$dir/trk/kinematics.csv" || { echo "FAIL: still grains moved"; fail=1; }
head -c 3000 "$dir/scans/a.tif" > "$dir/scans/cut.tif"
expect_error "cut.tif" image "$dir/scans/cut.tif" -o "$dir/bad1"
printf 'dims = 10 10 10\ntype = uint16\ndata = novox.raw\n' > "$dir/scans/novox.hdr"
head -c 2000 /dev/urandom > "$dir/scans/novox.raw"
expect_error "--voxel-size" image "$dir/scans/novox.hdr" -o "$dir/bad2"
printf 'dims = 8 8 8\ntype = uint8\nvoxel_size_m = 1e-5\ndata = flat.raw\n' > "$dir/scans/flat.hdr"
head -c 512 /dev/zero > "$dir/scans/flat.raw"
expect_error "constant" image "$dir/scans/flat.hdr" -o "$dir/bad3"
expect_error "no such" scan "$dir/nothing" --voxel-size 1e-5 -o "$dir/bad4.tif"
expect_error "give region" image "$dir/scans/a.tif" --evolution snake -o "$dir/bad5"
for d in bad1 bad2 bad3 bad4.tif bad5; do [[ -e "$dir/$d" ]] && { echo "FAIL: $d left behind"; fail=1; }; done
[[ $fail -eq 0 ]] && echo "cli_errors: all checks passed"
exit $fail
