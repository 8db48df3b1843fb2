# Sourced by start_check_full.sh and cluster_full_s20.sh: the full-scale core's work folder.
# prepare_full_core LABEL SPEC_RANKS: the specimen in $out/spec (made once, reused if there),
# and in $out/run the specimen, the core box STL, with $out/common linked to ../common.
# Reads out, diameter, length, d_mean, liggghts, py, repo and here from the caller.
prepare_full_core() {
  local label=$1 spec_ranks=$2
  mkdir -p "$out/run"
  if [ ! -f "$out/spec/specimen.data" ]; then
    echo "$label: preparing the D $diameter x L $length m core (seed 1, $spec_ranks ranks)"
    $py "$repo/input-scripts/specimen/prepare_specimen.py" cylinder3d --diameter "$diameter" \
      --length "$length" --d-mean "$d_mean" --seed 1 --np "$spec_ranks" --workdir "$out/spec" \
      --liggghts "$liggghts" > "$out/spec.log" 2>&1
  fi
  ln -sfn "$repo/input-scripts/common" "$out/common"
  cp "$out/spec/specimen.data" "$out/run/specimen.data"
  $py "$here/make_core_box_stl.py" --core-diameter "$diameter" --core-length "$length" \
    --outdir "$out/run" > /dev/null
}
