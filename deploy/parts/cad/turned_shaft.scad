// turned_shaft: stepped turned shaft, 60 mm long along z, up to 30 mm diameter.
// From the bottom: 20 mm journal with end chamfer and a circlip groove, a
// filleted shoulder to 25 mm, a 30 mm flange with chamfers and a V-groove,
// a 22 mm section with one round-bottomed groove, a rounded step to 16 mm,
// two shallow thread-relief grooves, an end chamfer and a centre-drill
// hole in the top face. One rotate_extrude() of a 2D profile ($fn = 96).
// Units: mm. Axis along z, bottom face at z = 0.
// Exported with (from deploy/parts/cad/):
//   openscad --export-format binstl -o turned_shaft.stl turned_shaft.scad

$fn = 96;
seg = 3;   // straight segments per fillet / groove arc

// Points of an arc centred at c, radius r, from angle a0 to a1 (degrees), n segments.
function arc(c, r, a0, a1, n = seg) =
    [for (i = [0:n]) c + r * [cos(a0 + (a1 - a0) * i / n), sin(a0 + (a1 - a0) * i / n)]];

// Profile as [radius, z], starting on the axis at the bottom; no repeated points
// (each arc supplies its own end points).
profile = concat(
    [[0, 0], [9, 0], [10, 1]],                       // bottom face, 1 mm chamfer
    [[10, 6], [9.2, 6], [9.2, 7.5], [10, 7.5]],      // circlip groove
    arc([12, 12], 2, 180, 90),                       // (10,12)..(12,14): 2 mm fillet into the shoulder
    [[12.5, 14], [12.5, 19.5], [13, 20]],            // 25 mm section, small chamfer
    [[14.2, 20], [15, 20.8]],                        // flange lower chamfer
    [[15, 23], [13.5, 24], [15, 25]],                // V-groove in the flange
    [[15, 27.2], [14.2, 28]],                        // flange upper chamfer
    [[11, 28]],
    arc([11, 37.5], 1.5, 270, 90, 4),                // (11,36)..(11,39): round groove, 1.5 mm deep
    arc([9, 46], 2, 0, 90),                          // (11,46)..(9,48): 2 mm round on the step edge
    [[8, 48]],
    [[8, 50], [7.4, 50.5], [8, 51]],                 // thread-relief grooves
    [[8, 53.5], [7.4, 54], [8, 54.5]],
    [[8, 59], [7, 60]],                              // end chamfer
    [[2.5, 60], [2.5, 56], [0, 54.5]]                // centre-drill hole, 118 deg-ish point
);

rotate_extrude() polygon(profile);
