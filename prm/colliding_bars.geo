// Two copper bars, 20 mm x 2 mm each, 1.25 mm apart (more than the kernels'
// reach, so they are two pieces from the start), meshed into 40 x 4 squares
// each by gmsh (transfinite quadrilaterals). Boundary ids: 1 every edge.
L = 20e-3; H = 2e-3; gap = 1.25e-3;
Point(1) = {0, 0, 0};       Point(2) = {L, 0, 0};       Point(3) = {L, H, 0};       Point(4) = {0, H, 0};
Point(5) = {L + gap, 0, 0}; Point(6) = {2 * L + gap, 0, 0}; Point(7) = {2 * L + gap, H, 0}; Point(8) = {L + gap, H, 0};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {7, 8}; Line(8) = {8, 5};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Curve Loop(2) = {5, 6, 7, 8}; Plane Surface(2) = {2};
Transfinite Curve{1, 3, 5, 7} = 41; Transfinite Curve{2, 4, 6, 8} = 5;
Transfinite Surface{1, 2}; Recombine Surface{1, 2};
Physical Curve(1) = {1, 2, 3, 4, 5, 6, 7, 8};
Physical Surface(0) = {1, 2};
