// minkowski_box: the 40 x 30 x 15 mm box rounded by minkowski() with a 2 mm
// sphere ($fn = 12), minus a 10 mm vertical through hole ($fn = 24). This is
// the exact source from the issue report; do not change it.
// Units: mm. The faceted sphere reaches only 2*cos(15 deg) = 1.932 mm, so the
// bounding box is (-1.932, -1.932, -1.932) .. (41.932, 31.932, 16.932).
// Exported with (from deploy/parts/cad/):
//   openscad --export-format binstl -o minkowski_box.stl minkowski_box.scad

difference(){ minkowski(){ cube([40,30,15]); sphere(r=2,$fn=12); } translate([20,15,-5]) cylinder(r=5,h=30,$fn=24); }
