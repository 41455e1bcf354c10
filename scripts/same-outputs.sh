#!/usr/bin/env bash
# Usage: scripts/same-outputs.sh OLD_PTRI NEW_PTRI — the outputs of two ptri binaries on the five
# distributions (hull: qhull-i, OFF, JSON; points), the four Delaunay families (tri, JSON) and the three DEMs (terrain OBJ, PLY, STL, GLB, the
# reference build, the lifted step and circumcenters, the figures), compared byte for byte: a refactor must change none of them.
set -u
A=$1; B=$2; D=${PTRI_DATA:-$(cd "$(dirname "$0")/.." && pwd)/../shared/data}
ok=0; bad=0
cmpo() { if cmp -s "$1" "$2"; then ok=$((ok+1)); else bad=$((bad+1)); echo "DIFFERS: $3"; fi; }
for d in on-sphere eq-heavy pol-heavy in-ball bord-heavy; do
  for f in qhull-i off json; do
    "$A" hull --dist $d -n 20000 --format $f > /tmp/sa.txt; "$B" hull --dist $d -n 20000 --format $f > /tmp/sb.txt; cmpo /tmp/sa.txt /tmp/sb.txt "hull $d $f"
  done
  "$A" points --dist $d -n 5000 > /tmp/sa.txt; "$B" points --dist $d -n 5000 > /tmp/sb.txt; cmpo /tmp/sa.txt /tmp/sb.txt "points $d"
done
# every store (the lean one and the paper's complex on each backend): the hull and its counters
for d in on-sphere in-ball; do
  for b in lean trie rbtree btree ephemeral; do
    "$A" hull --dist $d -n 20000 --backend $b --format qhull-i > /tmp/sa.txt; "$B" hull --dist $d -n 20000 --backend $b --format qhull-i > /tmp/sb.txt; cmpo /tmp/sa.txt /tmp/sb.txt "hull $d --backend $b"
    for k in dict_ops key_comparisons plane_side_tests flops faces_visited point_moves points_discarded; do
      a=$("$A" hull --dist $d -n 20000 --backend $b --stats --format none 2>&1 | python3 -c "import json,sys; print(json.load(sys.stdin)['$k'])")
      b2=$("$B" hull --dist $d -n 20000 --backend $b --stats --format none 2>&1 | python3 -c "import json,sys; print(json.load(sys.stdin)['$k'])")
      [ "$a" = "$b2" ] && ok=$((ok+1)) || { bad=$((bad+1)); echo "DIFFERS: hull $d --backend $b stats $k: $a vs $b2"; }
    done
  done
done
for fam in uniform gaussian grid degenerate; do
  for f in tri json; do
    "$A" delaunay --dist $fam -n 20000 --format $f > /tmp/sa.txt; "$B" delaunay --dist $fam -n 20000 --format $f > /tmp/sb.txt; cmpo /tmp/sa.txt /tmp/sb.txt "delaunay $fam $f"
  done
done
for dem in jacksboro.asc bay.png fuji.png; do
  for ext in obj ply stl glb; do
    "$A" terrain --input $D/$dem --max-error 2 --out /tmp/sa.$ext 2>/dev/null; "$B" terrain --input $D/$dem --max-error 2 --out /tmp/sb.$ext 2>/dev/null; cmpo /tmp/sa.$ext /tmp/sb.$ext "terrain $dem $ext"
  done
  "$A" terrain --input $D/$dem --max-error 2 --backend reference --out /tmp/sa.obj 2>/dev/null; "$B" terrain --input $D/$dem --max-error 2 --backend reference --out /tmp/sb.obj 2>/dev/null; cmpo /tmp/sa.obj /tmp/sb.obj "terrain reference $dem"
  for rule in "--method lift" "--insert circumcenter"; do
    "$A" terrain --input $D/$dem --max-points 20000 $rule --out /tmp/sa.obj 2>/dev/null; "$B" terrain --input $D/$dem --max-points 20000 $rule --out /tmp/sb.obj 2>/dev/null; cmpo /tmp/sa.obj /tmp/sb.obj "terrain $dem $rule"
  done
  for k in points triangles max_error rmse flops key_comparisons orient_tests incircle_tests; do
    a=$("$A" terrain --input $D/$dem --max-error 2 --stats 2>&1 >/dev/null | python3 -c "import json,sys; print(json.load(sys.stdin)['$k'])")
    b=$("$B" terrain --input $D/$dem --max-error 2 --stats 2>&1 >/dev/null | python3 -c "import json,sys; print(json.load(sys.stdin)['$k'])")
    [ "$a" = "$b" ] && ok=$((ok+1)) || { bad=$((bad+1)); echo "DIFFERS: terrain $dem stats $k: $a vs $b"; }
  done
  # the paper's complex store: its counted operations, each rule (one run each, every counter)
  for rule in "--method flip" "--method lift" "--insert circumcenter"; do
    "$A" terrain --input $D/$dem --max-points 3000 --backend reference $rule --stats 2>/tmp/sa.json >/dev/null
    "$B" terrain --input $D/$dem --max-points 3000 --backend reference $rule --stats 2>/tmp/sb.json >/dev/null
    for k in dict_ops key_comparisons flops incircle_tests orient_tests flips circumcenters rmse max_error; do
      a=$(python3 -c "import json; print(json.load(open('/tmp/sa.json'))['$k'])")
      b=$(python3 -c "import json; print(json.load(open('/tmp/sb.json'))['$k'])")
      [ "$a" = "$b" ] && ok=$((ok+1)) || { bad=$((bad+1)); echo "DIFFERS: terrain reference $dem $rule $k: $a vs $b"; }
    done
  done
done
echo "same: $ok, differ: $bad"
