// filleted_block: 40 x 30 x 20 mm block. The four vertical edges are filleted
// (r = 5 mm), the bottom edges carry a 2 mm x 45 deg chamfer and the top edges
// are rounded (r = 3 mm ball). Built as hull() of, per corner, a cone, a cylinder and a
// rotate_extrude()d quarter-round.
// Units: mm. Origin at the bottom-left corner of the footprint.
// Exported with (from deploy/parts/cad/):
//   openscad --export-format binstl -o filleted_block.stl filleted_block.scad

L = 40; W = 30; H = 20;
rv = 5;     // vertical edge fillet radius
c  = 2;     // bottom chamfer
rt = 3;     // top edge round (ball radius), rt <= rv
$fn = 16;

module corner() {
    // bottom chamfer: cone from r = rv - c at z = 0 to r = rv at z = c
    cylinder(r1 = rv - c, r2 = rv, h = c);
    // straight vertical part up to where the top round starts
    translate([0, 0, c]) cylinder(r = rv, h = H - c - rt);
    // top round: a ball of radius rt, inset so its outside meets the fillet
    // (profile: quarter circle of radius rt centred at x = rv - rt, plus the
    // rectangle out to the axis, clipped to x >= 0 and z >= 0)
    translate([0, 0, H - rt]) rotate_extrude()
        intersection() {
            square([rv, rt]);
            union() {
                translate([rv - rt, 0]) circle(r = rt);
                square([rv - rt, rt]);
            }
        }
}

hull() {
    for (x = [rv, L - rv], y = [rv, W - rv])
        translate([x, y, 0]) corner();
}
