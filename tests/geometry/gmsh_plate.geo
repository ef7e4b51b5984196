// A 2 x 1 plate with a circular hole of radius 0.25, meshed by gmsh into
// quadrilaterals (deal.II meshes are quadrilateral or hexahedral).
lc = 0.15;
Point(1) = {0, 0, 0, lc};
Point(2) = {2, 0, 0, lc};
Point(3) = {2, 1, 0, lc};
Point(4) = {0, 1, 0, lc};
Point(5) = {1, 0.5, 0, lc};
Point(6) = {1.25, 0.5, 0, lc};
Point(7) = {0.75, 0.5, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Circle(5) = {6, 5, 7};
Circle(6) = {7, 5, 6};
Curve Loop(1) = {1, 2, 3, 4};
Curve Loop(2) = {5, 6};
Plane Surface(1) = {1, 2};
Recombine Surface{1};
Mesh.SubdivisionAlgorithm = 1;  // split any remaining triangles into quadrilaterals
Physical Curve(1) = {4};     // left
Physical Curve(2) = {2};     // right
Physical Curve(3) = {1, 3};  // bottom and top walls
Physical Curve(4) = {5, 6};  // hole
Physical Surface(0) = {1};
