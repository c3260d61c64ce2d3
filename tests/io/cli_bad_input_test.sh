#!/usr/bin/env bash
# corridor on hostile input (issue 13): for every case, exit status 2, exactly one "corridor: error:"
# line naming the file or option and the problem, nothing else on stderr but corridor's own lines
# (no VTK/MetaIO/GDCM dump), within the time limit and, where /usr/bin/time exists, under 1 GB
# resident. Usage: cli_bad_input_test.sh path/to/corridor
set -u
corridor="$1"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
limit_s=${CORRIDOR_BAD_INPUT_TIMEOUT:-20}  # the issue's 5 s, with room for a loaded 2-core CI machine
max_rss_kb=$((1024 * 1024))
fail=0

# --- little-endian bytes and minimal DICOM slices (implicit VR little endian), written by hand ----
bytes16() { printf "$(printf '\\x%02x\\x%02x' $(($1 & 255)) $((($1 >> 8) & 255)))"; }
bytes32() { printf "$(printf '\\x%02x\\x%02x\\x%02x\\x%02x' $(($1 & 255)) $((($1 >> 8) & 255)) $((($1 >> 16) & 255)) $((($1 >> 24) & 255)))"; }
# element GROUP ELEMENT TEXT: a string value padded to even length (implicit VR: tag, 4-byte length).
element() {
  local value="$3"
  [ $((${#value} % 2)) -eq 1 ] && value="$value "
  bytes16 "$1"; bytes16 "$2"; bytes32 ${#value}; printf '%s' "$value"
}
element_us() { bytes16 "$1"; bytes16 "$2"; bytes32 2; bytes16 "$3"; }
# dicom_slice FILE Z [key=value ...]: an 8x6 int16 CT slice at z = Z; keys override the pixel
# module and geometry: bits, stored, rep, slope, spacing, orientation, pixel_length, pixel_bytes.
dicom_slice() {
  local file="$1" z="$2"; shift 2
  local bits=16 stored=12 rep=1 slope=1 spacing='0.7\0.7' orientation='1\0\0\0\1\0' pixel_bytes=96 pixel_length=
  for kv in "$@"; do eval "${kv%%=*}='${kv#*=}'"; done
  pixel_length=${pixel_length:-$pixel_bytes}
  local ts="1.2.840.10008.1.2"
  {
    head -c 128 /dev/zero; printf 'DICM'
    # File meta group, explicit VR little endian: (0002,0010) UI transfer syntax.
    bytes16 2; bytes16 16; printf 'UI'; bytes16 18; printf '%s\0' "$ts"
    element 8 0x16 "1.2.840.10008.5.1.4.1.1.2"
    element 8 0x60 "CT"
    element 0x20 0x0e "1.2.826.0.1.3680043.2.1125.77"
    element 0x20 0x32 "0\\0\\$z"
    element 0x20 0x37 "$orientation"
    element_us 0x28 2 1
    element 0x28 4 "MONOCHROME2"
    element_us 0x28 0x10 6
    element_us 0x28 0x11 8
    element 0x28 0x30 "$spacing"
    element_us 0x28 0x100 "$bits"
    element_us 0x28 0x101 "$stored"
    element_us 0x28 0x102 $((stored - 1))
    element_us 0x28 0x103 "$rep"
    element 0x28 0x1052 "-1024"
    element 0x28 0x1053 "$slope"
    bytes16 0x7fe0; bytes16 0x10; bytes32 "$pixel_length"; head -c "$pixel_bytes" /dev/zero
  } > "$file"
}
dicom_series() {  # DIR [key=value ...]: three slices 1 mm apart
  mkdir -p "$1"
  local d="$1"; shift
  for z in 0 1 2; do dicom_slice "$d/s$z.dcm" "$z" "$@"; done
}

# --- fixtures -----------------------------------------------------------------------------------
mha() {  # FILE HEADER-LINES...: a 4x3x2 int16 MetaImage with the given header lines and 48 bytes
  local f="$1"; shift
  { printf '%s\n' "NDims = 3" "DimSize = 4 3 2" "ElementType = MET_SHORT" "$@" "ElementDataFile = LOCAL"
    head -c 48 /dev/zero; } > "$f"
}
printf 'NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\nElementDataFile = LOCAL\nxx' > "$dir/short.mha"
printf 'NDims = 3\nDimSize = 100000 100000 100000\nElementType = MET_SHORT\nElementDataFile = LOCAL\n' > "$dir/huge.mha"
mkdir "$dir/empty" "$dir/tfdir"
printf -- '-1000 0 0 0 0\n-500 0.5 x 1 1\n' > "$dir/bad.tf"
printf '1 2 3\n4 5\n' > "$dir/bad_path.txt"
printf '10 20 30\n10 20 30\n10 20 30\n' > "$dir/same_points.txt"
printf '10 20 30\n' > "$dir/one_point.txt"
mkfifo "$dir/fifo.tf" "$dir/fifo_path.txt" "$dir/fifo.events" "$dir/fifo.raw"
printf 'NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\nElementDataFile = fifo.raw\n' > "$dir/detached.mhd"
printf '0 key_down w\n1e9 key_up w\n' > "$dir/long.events"
printf '0 key_down w\ninf key_up w\n' > "$dir/inf.events"
printf '0 key_down w\nnan key_up w\n' > "$dir/nan.events"
mha "$dir/aniso.mha" "ElementSpacing = 1e-5 1e-5 10"
mha "$dir/twice.mha" "TransformMatrix = 2 0 0 0 1 0 0 0 1"
mha "$dir/skew.mha" "TransformMatrix = 1 0 0 0.6 0.8 0 0 0 1"
mha "$dir/farorigin.mha" "Offset = 1e300 0 0"
# 10,000 comment-like lines before the fields: the header is longer than the 64 KiB read.
{ for i in $(seq 10000); do echo "Comment = padding line $i"; done
  printf 'NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\nElementDataFile = LOCAL\n'; head -c 48 /dev/zero; } \
  > "$dir/longheader.mha"
# Compressed MetaImage: 1 KiB of zlib stream claiming 4 GiB; and a corrupt stream of the right size.
{ printf 'NDims = 3\nDimSize = 1024 1024 1024\nElementType = MET_INT\nCompressedData = True\nCompressedDataSize = 1024\nElementDataFile = LOCAL\n'
  head -c 1024 /dev/zero; } > "$dir/bomb.mha"
{ printf 'NDims = 3\nDimSize = 4 3 2\nElementType = MET_SHORT\nCompressedData = True\nCompressedDataSize = 18\nElementDataFile = LOCAL\n'
  printf 'x\234this is not zlib'; } > "$dir/corrupt.mha"
# gzip NRRD claiming 1024^3 doubles with a tiny stream; one with a faked trailer (ISIZE 2^32-1).
printf 'NRRD0004\ntype: double\ndimension: 3\nsizes: 1024 1024 1024\nencoding: gzip\n\n' > "$dir/gzbomb.nrrd"
head -c 4096 /dev/zero | gzip -c >> "$dir/gzbomb.nrrd"
cp "$dir/gzbomb.nrrd" "$dir/faketrailer.nrrd"
printf '\377\377\377\377' | dd of="$dir/faketrailer.nrrd" bs=1 seek=$(($(stat -c %s "$dir/faketrailer.nrrd") - 4)) conv=notrunc 2>/dev/null
# NRRD 'byte skip: -1' whose data is shorter than the header claims (by less than the header size).
{ printf 'NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nencoding: raw\nbyte skip: -1\n\n'; head -c 40 /dev/zero; } \
  > "$dir/skip.nrrd"
# VTK XML image with NaN spacing.
{ printf '<?xml version="1.0"?>\n<VTKFile type="ImageData" version="0.1" byte_order="LittleEndian">\n'
  printf '<ImageData WholeExtent="0 3 0 2 0 1" Origin="0 0 0" Spacing="nan 1 1">\n<Piece Extent="0 3 0 2 0 1">\n'
  printf '<PointData Scalars="s"><DataArray type="Int16" Name="s" format="ascii">'
  for i in $(seq 24); do printf '0 '; done
  printf '</DataArray></PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n'; } > "$dir/nan.vti"
# A VTK XML file cut off in its data: VTK's reader errors are summarised in the line, not dumped.
printf '<?xml version="1.0"?>\n<VTKFile type="ImageData" version="0.1">\n<ImageData WholeExtent="0 3 0 2 0 1" Origin="0 0 0" Spacing="1 1 1">\n<Piece Extent="0 3 0 2 0 1">\n<PointData Scalars="s"><DataArray type="Int16" Name="s" format="ascii">1 2 3' \
  > "$dir/cut.vti"
dicom_series "$dir/dcm_ok"
dicom_series "$dir/dcm_bits1" bits=1 stored=1 pixel_bytes=6
dicom_series "$dir/dcm_bits12" bits=12 stored=12 pixel_bytes=72
dicom_series "$dir/dcm_stored24" stored=24
dicom_series "$dir/dcm_rep7" rep=7
dicom_series "$dir/dcm_slope0" slope=0
dicom_series "$dir/dcm_slope1e300" slope=1e300
dicom_series "$dir/dcm_spacing" 'spacing=1e300\1e300'
dicom_series "$dir/dcm_orient" 'orientation=2\0\0\0\2\0'
dicom_series "$dir/dcm_pastend" pixel_length=2100000000

phantom=(--phantom colon --dims 48x32x40)
view=(--camera 0,0,0 --look 1,0,0)
# check NAME-OR-OPTION REASON ARGS...: the one error line contains both.
check() {
  local name="$1" reason="$2"; shift 2
  local start=$SECONDS status
  if [ -x /usr/bin/time ]; then
    timeout "$limit_s" /usr/bin/time -f '%M' -o "$dir/rss" "$corridor" "$@" > "$dir/out" 2> "$dir/err" < /dev/null
  else
    timeout "$limit_s" "$corridor" "$@" > "$dir/out" 2> "$dir/err" < /dev/null
  fi
  status=$?
  local rss=0
  [ -s "$dir/rss" ] && rss=$(tail -1 "$dir/rss")
  rm -f "$dir/rss"
  local errors others
  errors=$(grep -c '^corridor: error:' "$dir/err")
  others=$(grep -vc '^corridor: ' "$dir/err")
  if [ "$status" -ne 2 ] || [ "$errors" -ne 1 ] || [ "$others" -ne 0 ] || ! grep -q -- "$name" "$dir/err" ||
     ! grep -qi -- "$reason" "$dir/err" || [ "$rss" -gt "$max_rss_kb" ]; then
    echo "FAIL: corridor $* -> status $status ($((SECONDS - start)) s, ${rss} KB), want '$name' and '$reason'; stderr:"
    head -c 2000 "$dir/err"; fail=1
  else
    echo "ok ($((SECONDS - start)) s, $((rss / 1024)) MB): $(grep '^corridor: error:' "$dir/err")"
  fi
}

# Earlier cases: truncated, absurd, empty, missing, malformed text files.
check short.mha "truncated" render "$dir/short.mha" "${view[@]}" -o "$dir/x.png"
check huge.mha "absurd" render "$dir/huge.mha" "${view[@]}" -o "$dir/x.png"
check empty "empty directory" render "$dir/empty" "${view[@]}" -o "$dir/x.png"
check missing.nii "no such file" centerline "$dir/missing.nii" -o "$dir/p.txt"
check bad.tf "line 2" render "${phantom[@]}" --tf "$dir/bad.tf" "${view[@]}" -o "$dir/x.png"
check bad_path.txt "line 2" bench "${phantom[@]}" --path "$dir/bad_path.txt" --frames 1

# 1. Non-finite and out-of-range numbers never reach the kernels.
check --fov "not a finite number" render "${phantom[@]}" --fov nan -o "$dir/x.png"
check --fov "not a finite number" render "${phantom[@]}" --fov inf -o "$dir/x.png"
check --camera "not a finite number" render "${phantom[@]}" --camera 1e308,50,100 --look -1e308,50,100 -o "$dir/x.png"
check --look "not a finite number" render "${phantom[@]}" --camera 0,0,0 --look 1,nan,0 -o "$dir/x.png"
check --up "not a finite number" render "${phantom[@]}" "${view[@]}" --up 0,0,inf -o "$dir/x.png"
check --advance "not a finite number" bench "${phantom[@]}" "${view[@]}" --advance nan --frames 2
check --step "not a finite number" render "${phantom[@]}" "${view[@]}" --step nan -o "$dir/x.png"
check --parallel "not a finite number" render "${phantom[@]}" "${view[@]}" --parallel nan -o "$dir/x.png"
check --cutoff "not a finite number" render "${phantom[@]}" "${view[@]}" --cutoff nan -o "$dir/x.png"
check --guard "not a finite number" render "${phantom[@]}" "${view[@]}" --guard nan -o "$dir/x.png"
check --threads "thread count" render "${phantom[@]}" "${view[@]}" --threads 100000 -o "$dir/x.png"
check --threads "thread count" bench "${phantom[@]}" --threads -1 --frames 1
check same_points.txt "distinct waypoints" bench "${phantom[@]}" --path "$dir/same_points.txt" --frames 2
check --smooth "not a finite number" centerline "$dir/missing.mha" --smooth nan -o "$dir/p.txt"
check --spacing "not a finite number" centerline "$dir/missing.mha" --spacing inf -o "$dir/p.txt"
check --seed "not a finite number" centerline "$dir/missing.mha" --seed nan,0,0 -o "$dir/p.txt"
check --enlargements "not a finite number" report "${phantom[@]}" --enlargements 1,nan
check --dims "voxels" render --phantom colon --dims 1024x1024x1024 "${view[@]}" -o "$dir/x.png"
# Sizes and spacings name their flag (issue 26): NaN, zero, too few or too many fields, trailing 'x'.
check "--size: value 'nanx3'" "is not WxH" render "${phantom[@]}" "${view[@]}" --size nanx3 -o "$dir/x.png"
check "--size: value '0x3'" "is not WxH" render "${phantom[@]}" "${view[@]}" --size 0x3 -o "$dir/x.png"
check "--size: value '16x16x16'" "is not WxH" render "${phantom[@]}" "${view[@]}" --size 16x16x16 -o "$dir/x.png"
check "--size: value '10x'" "is not WxH" coverage "${phantom[@]}" --size 10x
check "--window: value 'nanx3'" "is not WxH" screenshot "${phantom[@]}" --window nanx3 --grab "$dir/x.png"
check "--dims: value '48x32'" "is not WxHxD" render --phantom colon --dims 48x32 "${view[@]}" -o "$dir/x.png"
check "--dims: value 'nanx3x3'" "is not WxHxD" phantom colon --dims nanx3x3 -o "$dir/p.mha"
check "--spacing: value 'nanx1x1'" "is not SXxSYxSZ" phantom colon --spacing nanx1x1 -o "$dir/p.mha"
check "--spacing: value '1x1x0'" "is not SXxSYxSZ" phantom colon --spacing 1x1x0 -o "$dir/p.mha"

# 2. DICOM pixel module checked before GDCM sees a slice.
check s0.dcm "BitsAllocated 1 " render "$dir/dcm_bits1" "${view[@]}" -o "$dir/x.png"
check s0.dcm "BitsAllocated 12" render "$dir/dcm_bits12" "${view[@]}" -o "$dir/x.png"
check s0.dcm "BitsStored 24" render "$dir/dcm_stored24" "${view[@]}" -o "$dir/x.png"
check s0.dcm "PixelRepresentation 7" render "$dir/dcm_rep7" "${view[@]}" -o "$dir/x.png"
check s0.dcm "RescaleSlope 0 is zero" render "$dir/dcm_slope0" "${view[@]}" -o "$dir/x.png"

# 3. Special files: refused by name, never blocking.
check fifo.tf "not a regular file" render "${phantom[@]}" --tf "$dir/fifo.tf" "${view[@]}" -o "$dir/x.png"
check fifo_path.txt "not a regular file" bench "${phantom[@]}" --path "$dir/fifo_path.txt" --frames 1
check detached.mhd "fifo.raw is not a regular file" render "$dir/detached.mhd" "${view[@]}" -o "$dir/x.png"
check tfdir "is a directory" render "${phantom[@]}" --tf "$dir/tfdir" "${view[@]}" -o "$dir/x.png"

# 4. Bounded work.
check aniso.mha "spacing" render "$dir/aniso.mha" "${view[@]}" -o "$dir/x.png"

# 5. Header-driven allocations refused before allocating.
check gzbomb.nrrd "deflate expands at most" render "$dir/gzbomb.nrrd" "${view[@]}" -o "$dir/x.png"
check faketrailer.nrrd "deflate expands at most" render "$dir/faketrailer.nrrd" "${view[@]}" -o "$dir/x.png"
check bomb.mha "deflate expands at most" render "$dir/bomb.mha" "${view[@]}" -o "$dir/x.png"
check s0.dcm "runs past the end of the file" render "$dir/dcm_pastend" "${view[@]}" -o "$dir/x.png"

# 6. Silently wrong volumes.
check corrupt.mha "corrupt compressed data" render "$dir/corrupt.mha" "${view[@]}" -o "$dir/x.png"
check twice.mha "unit vectors" render "$dir/twice.mha" "${view[@]}" -o "$dir/x.png"
check skew.mha "not orthogonal" render "$dir/skew.mha" "${view[@]}" -o "$dir/x.png"
check farorigin.mha "origin" render "$dir/farorigin.mha" "${view[@]}" -o "$dir/x.png"
check dcm_orient "unit vectors" render "$dir/dcm_orient" "${view[@]}" -o "$dir/x.png"
check s0.dcm "RescaleSlope 1e300 is absurd" render "$dir/dcm_slope1e300" "${view[@]}" -o "$dir/x.png"
check s0.dcm "PixelSpacing" render "$dir/dcm_spacing" "${view[@]}" -o "$dir/x.png"
check skip.nrrd "truncated" render "$dir/skip.nrrd" "${view[@]}" -o "$dir/x.png"
check nan.vti "Spacing value 'nan'" render "$dir/nan.vti" "${view[@]}" -o "$dir/x.png"

# 8. Messages: CLI11's own errors in one line; misleading reasons fixed.
check --size "required" render "${phantom[@]}" --size
check --mode "not in" render "${phantom[@]}" --mode fast -o "$dir/x.png"
check "--nonsense" 'not an option of `corridor render`' render "${phantom[@]}" --nonsense -o "$dir/x.png"
check "subcommand" "required" 
check cut.vti "cannot read header" render "$dir/cut.vti" "${view[@]}" -o "$dir/x.png"
check longheader.mha "longer than 64 KiB" render "$dir/longheader.mha" "${view[@]}" -o "$dir/x.png"
check one_point.txt "distinct waypoints" bench "${phantom[@]}" --path "$dir/one_point.txt" --frames 1

# 4. A step far below the voxel size is coarsened to the work bound, with a note, and the frame renders.
if "$corridor" render --phantom colon --step 1e-9 --size 16x16 --mode basic "${view[@]}" -o "$dir/step.png" \
    > "$dir/out" 2> "$dir/err" && grep -q '^corridor: note: ray step .* coarsened to' "$dir/err"; then
  echo "ok: $(cat "$dir/err")"
else
  echo "FAIL: --step 1e-9 was not coarsened with a note:"; cat "$dir/err"; fail=1
fi

# The hand-written DICOM series itself loads (so the refusals above are about the one bad field).
if ! "$corridor" render "$dir/dcm_ok" --camera 2,2,-5 --look 2,2,1 --size 8x8 -o "$dir/ok.png" > "$dir/out" 2> "$dir/err"; then
  echo "FAIL: the valid hand-written DICOM series does not load:"; cat "$dir/err"; fail=1
else
  echo "ok: valid DICOM series loads"
fi

# 4 and 7: the viewer commands (built with the viewer only).
if "$corridor" --help 2> /dev/null | grep -q "^  screenshot"; then
  check fifo.events "not a regular file" screenshot "${phantom[@]}" --script "$dir/fifo.events" --grab "$dir/g.png"
  check long.events "time" screenshot "${phantom[@]}" --script "$dir/long.events" --grab "$dir/g.png"
  check inf.events "time" screenshot "${phantom[@]}" --script "$dir/inf.events" --grab "$dir/g.png"
  check nan.events "time" screenshot "${phantom[@]}" --script "$dir/nan.events" --grab "$dir/g.png"
  check --seconds "not a finite number" screenshot "${phantom[@]}" --seconds 1e9 --grab "$dir/g.png"
  check nosuch.mha "no such file" screenshot "$dir/nosuch.mha" --seconds 1 --grab "$dir/g.png"
  if command -v xvfb-run > /dev/null; then
    # The status of corridor itself (xvfb-run's own can be non-zero when its cleanup races).
    xvfb-run -a sh -c '"$0" view "$1" --seconds 3; echo $? > "$2"' "$corridor" "$dir/nosuch.mha" "$dir/status" \
      > "$dir/out" 2> "$dir/err" < /dev/null
    status=$(cat "$dir/status" 2> /dev/null || echo none)
    if [ "$status" != 2 ] || ! grep -q '^corridor: error: .*nosuch.mha' "$dir/err"; then
      echo "FAIL: corridor view nosuch.mha --seconds 3 -> status $status:"; cat "$dir/err"; fail=1
    else
      echo "ok: view of a missing scan exits 2: $(grep '^corridor: error:' "$dir/err")"
    fi
  fi
fi
exit $fail
