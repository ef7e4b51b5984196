// A hexahedron with its corners moved off the unit cube's (no two faces
// parallel), split into 3 x 3 x 3 transfinite hexahedra: every cell is a
// general trilinear hexahedron, not a parallelepiped.
n = 3;
Point(1) = {0, 0, 0};
Point(2) = {1.1, 0.1, -0.05};
Point(3) = {0.95, 1.2, 0.1};
Point(4) = {-0.1, 0.9, -0.1};
Point(5) = {0.1, -0.1, 1.0};
Point(6) = {1.0, 0.05, 1.15};
Point(7) = {1.15, 1.0, 0.9};
Point(8) = {0.05, 1.1, 1.1};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {5, 6}; Line(6) = {6, 7}; Line(7) = {7, 8}; Line(8) = {8, 5};
Line(9) = {1, 5}; Line(10) = {2, 6}; Line(11) = {3, 7}; Line(12) = {4, 8};
Curve Loop(1) = {1, 2, 3, 4};     Surface(1) = {1};
Curve Loop(2) = {5, 6, 7, 8};     Surface(2) = {2};
Curve Loop(3) = {1, 10, -5, -9};  Surface(3) = {3};
Curve Loop(4) = {2, 11, -6, -10}; Surface(4) = {4};
Curve Loop(5) = {3, 12, -7, -11}; Surface(5) = {5};
Curve Loop(6) = {4, 9, -8, -12};  Surface(6) = {6};
Surface Loop(1) = {1, 2, 3, 4, 5, 6};
Volume(1) = {1};
Transfinite Curve {1:12} = n + 1;
Transfinite Surface {1:6};
Recombine Surface {1:6};
Transfinite Volume {1};
Recombine Volume {1};
Physical Surface(0) = {1:6};
Physical Volume(1) = {1};
