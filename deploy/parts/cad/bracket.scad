// bracket: L-bracket, 50 x 30 mm base plate 5 mm thick with a 5 mm thick
// upright 40 mm tall at one end. Two 5.5 mm through holes in the base (along z)
// and one 6.5 mm through hole in the upright (along x). Units: mm.
// Exported with (from deploy/parts/cad/):
//   openscad --export-format binstl -o bracket.stl bracket.scad

L = 50; W = 30; T = 5; H = 40;
$fn = 20;

difference() {
    union() {
        cube([L, W, T]);                 // base plate
        cube([T, W, H]);                 // upright at x = 0
    }
    // two holes through the base
    for (y = [8, W - 8])
        translate([32, y, -1]) cylinder(d = 5.5, h = T + 2);
    // one hole through the upright
    translate([-1, W / 2, 28]) rotate([0, 90, 0]) cylinder(d = 6.5, h = T + 2);
}
