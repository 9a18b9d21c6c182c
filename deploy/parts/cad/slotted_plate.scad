// slotted_plate: 60 x 40 x 6 mm plate with a 24 x 8 mm round-ended through
// slot along x in the middle and two countersunk holes for M4 flat-head screws
// (4.5 mm clearance, 90 deg countersink to 9 mm on the top face). Units: mm.
// Origin at the bottom-left corner; top face at z = 6.
// Exported with (from deploy/parts/cad/):
//   openscad --export-format binstl -o slotted_plate.stl slotted_plate.scad

L = 60; W = 40; T = 6;
slot_len = 24; slot_w = 8;
hole_d = 4.5; head_d = 9;
$fn = 24;

difference() {
    cube([L, W, T]);
    // slot: hull of two cylinders, centred on the plate
    hull()
        for (dx = [-(slot_len - slot_w) / 2, (slot_len - slot_w) / 2])
            translate([L / 2 + dx, W / 2, -1]) cylinder(d = slot_w, h = T + 2);
    // countersunk holes near two opposite corners
    for (p = [[8, 8], [L - 8, W - 8]]) {
        translate([p[0], p[1], -1]) cylinder(d = hole_d, h = T + 2);
        // 90 deg cone: diameter head_d at the top face, hole_d at depth (head_d - hole_d) / 2
        translate([p[0], p[1], T - (head_d - hole_d) / 2])
            cylinder(d1 = hole_d, d2 = head_d + 2, h = (head_d - hole_d) / 2 + 1);
    }
}
