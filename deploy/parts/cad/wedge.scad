// wedge: triangular prism, 55 mm long, 30 mm wide, 25 mm high before the
// chamfer. The sloped face rises from the toe at x = 0 to the vertical back
// face at x = 55 (atan(25/55) = 24.4 deg); the edge between slope and back face
// carries one chamfer with 3 mm legs on both faces (top ends at z = 23.76).
// Not symmetric about any axis of the footprint. Units: mm.
// Exported with (from deploy/parts/cad/):
//   openscad --export-format binstl -o wedge.stl wedge.scad

Lx = 55; Hz = 25; Wy = 30;
ch = 3;   // chamfer leg, measured along the back face and along the slope

// Profile in the x-z plane: toe (0,0), heel (Lx,0), back face up to the chamfer.
profile = [
    [0, 0],
    [Lx, 0],
    [Lx, Hz - ch],
    [Lx, Hz] - ch * [Lx, Hz] / norm([Lx, Hz]), // chamfer end point, ch down the slope
];

// linear_extrude along +z, then turn so the extrusion runs along +y.
rotate([90, 0, 0]) translate([0, 0, -Wy]) linear_extrude(height = Wy) polygon(profile);
