#!/usr/bin/env bash
# Bad input of every kind halfdr reads (scene, rig, URDF, orbit, dataset, command line):
# each case must end within 20 s (no hang) with exit status 1 or 2 (no crash, no internal
# error) and exactly one line on stderr holding the expected message, which names the
# file, line, field, value and what was expected. Cases that were once accepted and wrong
# are here with the message that now stops them.
#
#   hostile_input.sh HALFDR SOURCE_DIR WORK_DIR
set -uo pipefail
halfdr=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1
failures=0
cases=0

# bad NAME EXPECTED COMMAND...: the command fails as described above.
bad() {
  local name=$1 want=$2
  shift 2
  cases=$((cases + 1))
  timeout 20 "$@" >out.txt 2>err.txt
  local rc=$?
  local lines
  lines=$(wc -l <err.txt)
  if [ $rc -eq 124 ]; then
    echo "FAIL $name: still running after 20 s"
  elif [ $rc -ne 1 ] && [ $rc -ne 2 ]; then
    echo "FAIL $name: exit status $rc; expected 1 or 2"; cat err.txt
  elif [ "$lines" -ne 1 ]; then
    echo "FAIL $name: $lines lines on stderr; expected one"; cat err.txt
  elif ! grep -qF -- "$want" err.txt; then
    echo "FAIL $name: expected \"$want\""; cat err.txt
  else
    echo "ok   $name: $(cat err.txt)"
    return 0
  fi
  failures=$((failures + 1))
}

# Files made from the shipped ones, with one thing wrong each.
rig=$src/scenes/rigs/paper_rig.yaml
orbit=$src/robots/hp3j/debris_removal_orbit.yaml
sed -e "s#halfdr://scenes/rigs/paper_rig.yaml#$rig#" -e "s#halfdr://robots#$src/robots#g" -e "s#halfdr://scenes/textures/#$src/scenes/textures/#" \
  "$src/scenes/paper_debris.yaml" >scene.yaml
mkdir -p hp3j dir
ln -s "$src/robots/hp3j/meshes" hp3j/meshes
urdf=$src/robots/hp3j/hp3j.urdf
sed 's#</robot>#  <joint name="joint_loop" type="fixed">\n    <parent link="link_u"/>\n    <child link="link_s"/>\n  </joint>\n</robot>#' \
  "$urdf" >hp3j/cycle.urdf
sed '21s#base_link.stl"/>#base_link.stl" scale="nan 1 1"/>#' "$urdf" >hp3j/scale_nan.urdf
sed '0,/<origin xyz="[^"]*"/s//<origin xyz="0 inf 0"/' "$urdf" >hp3j/origin_inf.urdf
sed 's/rate_hz: 30/rate_hz: 1e9/' "$orbit" >orbit_rate.yaml
sed 's/t_s: 9.0/t_s: 1e30/' "$orbit" >orbit_t.yaml
sed 's/t_s: 9.0/t_s: 86000/' "$orbit" >orbit_long.yaml
sed '0,/q_deg: \[0, 26, -12, 0, -45, 0\]/s//q_deg: [0, 260, -12, 0, -45, 0]/' "$orbit" >orbit_beyond_limits.yaml
sed 's/rate_hz: 30/rate_hz: 30\n  rate_hz: 60/' "$orbit" >orbit_dup.yaml
sed '0,/width: 640/s//width: 1e9/' "$rig" >rig_width.yaml
sed '0,/fx: 570.3/s//fx: 570.3\n    fx: 600/' "$rig" >rig_dup.yaml
sed '0,/xyz_m: \[-0.55/s//xyz_m: [-5500/' "$rig" >rig_far.yaml
sed 's/half_size_m: 3.0/half_size_m: 1e30/' scene.yaml >floor_huge.yaml
sed 's/  seed: 21/  seed: 21\n  seed: 22/' scene.yaml >seed_dup.yaml
sed 's/  seed: 21/  seed: -3/' scene.yaml >seed_negative.yaml
scatter() { sed -e '/^    poses:/,/^  lights:/{/^  lights:/!d}' -e "s/^  lights:/    scatter: {count: $1, region_min_m: [0.2, -0.4], region_max_m: [0.6, 0.4]}\n  lights:/" scene.yaml; }
scatter 20000 >debris_20000.yaml
scatter 1000000000 >debris_1e9.yaml
scatter 2.5 >debris_fraction.yaml
printf 'params:\n  alpha: 0.5\n  alpha: 0.7\n' >params_dup.yaml
# Values that parse but no rig, lens, sensor or pile can have.
sed '0,/rpy_deg: \[0, 35, 0\]/s//rpy_deg: [0, 1e30, 0]/' "$rig" >rig_rotation.yaml
sed '0,/cx: 319.5/s//cx: 1e6/' "$rig" >rig_cx.yaml
sed '0,/distortion: \[0, 0, 0, 0, 0\]/s//distortion: [1e3, 0, 0, 0, 0]/' "$rig" >rig_distortion.yaml
sed 's/sensor: {model: perfect}/sensor: {model: perfect, max_depth_m: 1e30}/' scene.yaml >sensor_range.yaml
sed 's/- {xyz_m: \[0.36708, -0.25834, 0.05\]/- {xyz_m: [0.36708, -0.25834, -0.02]/' scene.yaml >debris_in_floor.yaml
sed 's/- {xyz_m: \[0.36708, -0.25834, 0.05\], rpy_deg: \[0, 0, 18.1214\]}/- {xyz_m: [0.33271, 0.02797, 0.05], rpy_deg: [0, 0, -24.0634]}/' \
  scene.yaml >debris_twice.yaml

echo "== files"
bad urdf_cycle "hp3j/cycle.urdf:223: joint \"joint_loop\": link \"link_s\" already has the parent joint \"joint_s\"; each link has one parent joint (a URDF robot is a tree)" \
  "$halfdr" robot check --urdf hp3j/cycle.urdf
bad urdf_cycle_scene "cycle.urdf:223: joint \"joint_loop\": link \"link_s\" already has the parent joint" \
  "$halfdr" scene check "$(sed "s#$src/robots/hp3j/hp3j.urdf#$work/hp3j/cycle.urdf#" scene.yaml >cycle_scene.yaml; echo cycle_scene.yaml)"
bad urdf_scale_nan "hp3j/scale_nan.urdf:13: not a valid URDF: Mesh scale was specified, but could not be parsed: Unable to parse component [nan]" \
  "$halfdr" robot check --urdf hp3j/scale_nan.urdf
bad urdf_origin_inf "hp3j/origin_inf.urdf:13: not a valid URDF: Unable to parse component [inf] to a double" "$halfdr" robot check --urdf hp3j/origin_inf.urdf
bad urdf_directory "dir: is a directory; expected the URDF" "$halfdr" robot check --urdf dir
bad debris_20000 "debris_20000.yaml:45: debris scatter: count (\"20000\") should be a whole number in [0, 200]" \
  "$halfdr" scene check debris_20000.yaml
bad debris_1e9 "debris_1e9.yaml:45: debris scatter: count (\"1000000000\") should be a whole number in [0, 200]" \
  "$halfdr" scene check debris_1e9.yaml
bad debris_fraction "count (\"2.5\") should be a whole number in [0, 200]" "$halfdr" scene check debris_fraction.yaml
bad orbit_rate "orbit_rate.yaml:11: orbit: rate_hz (1e+09) should be a positive number of frames per second, at most 1000" \
  "$halfdr" orbit orbit_rate.yaml
bad orbit_rate_csv "orbit_rate.yaml:11: orbit: rate_hz (1e+09)" "$halfdr" orbit orbit_rate.yaml --csv o.csv
[ ! -e o.csv ] || { echo "FAIL orbit_rate_csv: wrote o.csv"; failures=$((failures + 1)); }
bad orbit_beyond_limits "orbit_beyond_limits.yaml:16: keyframe at t_s 4.5: joint \"joint_l\" position 260 deg is outside its limits" \
  "$halfdr" orbit orbit_beyond_limits.yaml
bad orbit_t "orbit_t.yaml:11: orbit: keyframe 5 (t_s 1e+30): t_s should be a number of seconds in [-86400, 86400]" \
  "$halfdr" orbit orbit_t.yaml
bad orbit_frames "orbit_long.yaml:11: orbit: the orbit is 86000 s long at 30 Hz, 2580001 frames; an orbit has at most 1000000 frames" \
  "$halfdr" orbit orbit_long.yaml
bad orbit_dup "orbit_dup.yaml:12: duplicate key \"rate_hz\" (first at line 11); a key may appear once in a mapping" \
  "$halfdr" orbit orbit_dup.yaml
bad rig_width "rig_width.yaml:15: camera \"left\": width (\"1e9\") should be a whole number in [1, 8192]" \
  "$halfdr" rig check rig_width.yaml
bad rig_dup "rig_dup.yaml:18: duplicate key \"fx\" (first at line 17); a key may appear once in a mapping" \
  "$halfdr" rig check rig_dup.yaml
bad rig_far "rig_far.yaml:22: camera \"left\": xyz_m (-5500, 0.2, 1.05) should lie within 1000 m of the origin" \
  "$halfdr" rig check rig_far.yaml
bad rig_directory "dir: is a directory; expected the file" "$halfdr" rig check dir
bad scene_directory "dir: is a directory; expected the file" "$halfdr" scene check dir
bad orbit_directory "dir: is a directory; expected the file" "$halfdr" orbit dir
bad scene_dup "seed_dup.yaml:16: duplicate key \"seed\" (first at line 15); a key may appear once in a mapping" \
  "$halfdr" scene check seed_dup.yaml
bad seed_negative "seed_negative.yaml:15: scene: seed (\"-3\") should be a whole number in [0, 18446744073709551615]" \
  "$halfdr" scene check seed_negative.yaml
bad floor_huge "floor_huge.yaml:27: floor: half_size_m (1e+30) should be positive, at most 1000 m" \
  "$halfdr" scene check floor_huge.yaml
bad params_dup "params_dup.yaml:3: duplicate key \"alpha\" (first at line 2)" \
  "$halfdr" eval --scene scene.yaml --frames 0:1 --params params_dup.yaml --json e.json
bad params_directory "dir: is a directory; expected the file" "$halfdr" eval --scene scene.yaml --frames 0:1 --params dir --json e.json
bad rig_rotation "rig_rotation.yaml:22: camera \"left\": rpy_deg (0, 1e+30, 0) should each be a number of degrees in [-360, 360]" \
  "$halfdr" rig check rig_rotation.yaml
bad rig_cx "rig_cx.yaml:15: camera \"left\": cx (1e+06) should be a number of pixels in [-640, 1280]" "$halfdr" rig check rig_cx.yaml
bad rig_distortion "camera \"left\": distortion[0] (1000) should be a number in [-100, 100]" \
  "$halfdr" rig check rig_distortion.yaml
bad sensor_range "sensor: max_depth_m (1e+30) should be at most 1000 m" "$halfdr" scene check sensor_range.yaml
bad debris_in_floor "debris_in_floor.yaml:47: debris pose 1: its bottom is 70 mm below the floor (z = 0)" \
  "$halfdr" scene check debris_in_floor.yaml
bad debris_twice "debris_twice.yaml:47: debris pose 1: it lies inside debris_0 (the pose listed before it)" \
  "$halfdr" scene check debris_twice.yaml

echo "== datasets"
"$halfdr" render --scene scene.yaml --frames 0:3 --out ds >/dev/null 2>&1 || { echo "FAIL: render"; exit 1; }
cp -r ds ds_dir && rm ds_dir/frames.csv && mkdir ds_dir/frames.csv
bad frames_csv_directory "ds_dir/frames.csv: is a directory; expected the file" "$halfdr" run --input ds_dir --out o_dir
cp -r ds ds_header && head -1 ds/frames.csv >ds_header/frames.csv
bad frames_csv_header_only "ds_header/frames.csv: no frames; expected a line per frame after the header" \
  "$halfdr" run --input ds_header --out o_header
cp -r ds ds_twice && sed -n 2p ds/frames.csv >>ds_twice/frames.csv
bad frames_csv_twice "ds_twice/frames.csv:5: frame 0 is listed again (first at line 2); expected each frame once, in increasing order" \
  "$halfdr" run --input ds_twice --out o_twice
cp -r ds ds_nan && sed -i '3s/,[^,]*$/,nan/' ds_nan/frames.csv
bad frames_csv_nan "ds_nan/frames.csv:3: \"" "$halfdr" run --input ds_nan --out o_nan
cp -r ds ds_rate && sed -i 's/rate_hz: 30/rate_hz: 1e9/' ds_rate/dataset.yaml
bad dataset_rate "ds_rate/dataset.yaml:6: dataset: rate_hz (1e+09) should be a positive number of frames per second, at most 1000" \
  "$halfdr" run --input ds_rate --out o_rate
bad render_over_dataset "ds: already holds a dataset; choose another directory or overwrite it" \
  "$halfdr" render --scene scene.yaml --frames 0:1 --out ds
# Damaged images: halfdr's one line, not OpenCV's or libpng's warnings before it.
cp -r ds ds_cut && f=ds_cut/frames/000001/center_depth.png && head -c 300 ds/frames/000001/center_depth.png >$f
bad image_cut "ds_cut/frames/000001/center_depth.png: cannot read the image (a PNG cut off at byte 300, in its IDAT chunk); expected a PNG of the dataset" \
  "$halfdr" run --input ds_cut --use-masks --out o_cut
cp -r ds ds_gone && rm ds_gone/frames/000001/center_depth.png
bad image_gone "ds_gone/frames/000001/center_depth.png: cannot read the image (no such file)" "$halfdr" run --input ds_gone --use-masks --out o_gone

echo "== command line"
bad noise_nan "--noise-level: nan should be a number in [0, 100] (see halfdr eval --help)" \
  "$halfdr" eval --scene scene.yaml --sensor xtion --noise-level nan --frames 0:1 --json e.json
bad noise_inf "--noise-level: inf should be a number in [0, 100]" \
  "$halfdr" eval --scene scene.yaml --sensor xtion --noise-level inf --frames 0:1 --json e.json
bad out_is_a_file "scene.yaml: is a file; expected a directory for the dataset" \
  "$halfdr" render --scene scene.yaml --out scene.yaml --frames 0:1
bad run_out_is_a_file "--out scene.yaml: is a file; expected a directory" \
  "$halfdr" run --scene scene.yaml --out scene.yaml --frames 0:1
bad margin_huge "--margin-px: margin_px (1e+09): expected a whole number in [0, 200]" \
  "$halfdr" run --scene scene.yaml --out o1 --frames 0:1 --margin 1000000000
bad every_zero "--every: 0 should be a whole number >= 1 (see halfdr render --help)" \
  "$halfdr" render --scene scene.yaml --out o2 --every 0
bad skew_negative "--max-skew-ms: -5 should be a number >= 0 (see halfdr record --help)" \
  "$halfdr" record --driver oni --max-skew-ms -5 --out o3
bad pose_t_nan "--t: nan should be a finite number" "$halfdr" robot pose --orbit "$orbit" --t nan
bad pose_t_off_orbit "--t: 100 s is not on the orbit $orbit; expected a time in [0, 9] s" \
  "$halfdr" robot pose --orbit "$orbit" --t 100
bad depth_zero "--depth: 0 should be a number in [0.01, 1000]" "$halfdr" rig check "$rig" --depth 0
bad video_directory "--video dir: expected a .mp4 (H.264, which browsers play) or .avi (Motion JPEG) file to write" \
  "$halfdr" run --scene scene.yaml --frames 0:1 --out o4 --video dir
# An image that cannot be written (here a directory stands where it goes): the writing
# thread's error reaches the run, which stops with it. The dataset's own masks, so that it
# needs no OSMesa.
mkdir -p o5/000002_cover.png
bad run_image_unwritable "o5/000002_cover.png: cannot write the image" \
  "$halfdr" run --input ds --use-masks --out o5
bad texture_size "--width: 0 should be a whole number in [1, 16384]" "$halfdr" texture brick --out t.png --width 0

echo "== seeds"
mkdir -p gen
if "$halfdr" scene generate --kind debris_pile --seed 3000000000 --out gen/big_seed.yaml >out.txt 2>err.txt \
   && "$halfdr" scene check gen/big_seed.yaml >/dev/null 2>&1; then
  echo "ok   generate_big_seed: a scene with seed 3000000000 is written and loads"
else
  echo "FAIL generate_big_seed:"; cat err.txt; failures=$((failures + 1))
fi

echo "$cases cases, $failures failed"
[ $failures -eq 0 ]
