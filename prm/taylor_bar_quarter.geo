// A quarter of the copper Taylor bar (radius 3.2 mm, length 32.4 mm; the
// benchmark of ../../shared/reference/README.md), axis z, impact face z = 0:
// an O-grid of hexahedra (a square core and two ring blocks) with n cells
// across the radius and cells of about R / n along the axis.
// Other n: set Geometry/Mesh script numbers = n=16 (verification/taylor_bar_3d/).
R = 3.2e-3;
L = 32.4e-3;
DefineConstant[ n = {8, Name "n"} ];  // cells across the radius (even; Geometry/Mesh script numbers)
a = 0.4 * R;        // half side of the core square
ns = n / 2;         // cells across the core (and along each quarter arc)
nr = n - ns;        // cells across the ring
nz = Round(L / (R / n));

Point(1) = {0, 0, 0};
Point(2) = {a, 0, 0};
Point(3) = {a, a, 0};
Point(4) = {0, a, 0};
Point(5) = {R, 0, 0};
Point(6) = {R / Sqrt(2), R / Sqrt(2), 0};
Point(7) = {0, R, 0};

Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Line(5) = {2, 5};
Circle(6) = {5, 1, 6};
Line(7) = {3, 6};
Circle(8) = {6, 1, 7};
Line(9) = {4, 7};

Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Curve Loop(2) = {5, 6, -7, -2};
Plane Surface(2) = {2};
Curve Loop(3) = {7, 8, -9, -3};
Plane Surface(3) = {3};

Transfinite Curve {1, 2, 3, 4, 6, 8} = ns + 1;
Transfinite Curve {5, 7, 9} = nr + 1;
Transfinite Surface {1, 2, 3};
Recombine Surface {1, 2, 3};

bar[] = Extrude {0, 0, L} { Surface{1, 2, 3}; Layers{nz}; Recombine; };
// bar[]: for each surface its top, its volume, then its four sides in curve-loop order.
Physical Volume(1) = {bar[1], bar[7], bar[13]};
Physical Surface(0) = {bar[9], bar[15]};              // hull (curves 6 and 8)
Physical Surface(1) = {1, 2, 3};                      // impact face z = 0
Physical Surface(2) = {bar[0], bar[6], bar[12]};      // top z = L
Physical Surface(3) = {bar[2], bar[8]};               // y = 0 (curves 1 and 5)
Physical Surface(4) = {bar[5], bar[16]};              // x = 0 (curves 4 and 9)
