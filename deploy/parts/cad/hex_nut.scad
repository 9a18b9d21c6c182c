// hex_nut: M20-style hex nut, 30 mm across flats, 16 mm thick, 30 deg chamfer
// on both faces (intersection with a double cone) and a plain 17.3 mm bore
// (M20 minor diameter) with 1 mm x 45 deg countersinks at both ends so it reads
// as a threaded hole. Axis along z, centred at the origin in x-y. Units: mm.
// Exported with (from deploy/parts/cad/):
//   openscad --export-format binstl -o hex_nut.stl hex_nut.scad

af = 30;                       // across flats
t  = 16;                       // thickness
rc = af / 2 / cos(30);         // corner radius (across corners / 2)
rf = 0.95 * af / 2;            // chamfer circle radius on the faces
bore = 17.3;
cs = 1;                        // countersink depth
$fn = 32;

difference() {
    intersection() {
        cylinder(r = rc, h = t, $fn = 6);
        // double cone: radius rf at each face, growing by 1/tan(30) per mm
        // towards the mid-plane, so it trims the six corners at 30 deg
        union() {
            cylinder(r1 = rf, r2 = rf + (t / 2) / tan(30), h = t / 2);
            translate([0, 0, t / 2]) cylinder(r1 = rf + (t / 2) / tan(30), r2 = rf, h = t / 2);
        }
    }
    translate([0, 0, -1]) cylinder(d = bore, h = t + 2);
    // countersinks at both ends
    // (45 deg cones with radius bore/2 + cs on the face, bore/2 at depth cs)
    translate([0, 0, -cs]) cylinder(d1 = bore + 4 * cs, d2 = bore, h = 2 * cs);
    translate([0, 0, t - cs]) cylinder(d1 = bore, d2 = bore + 4 * cs, h = 2 * cs);
}
