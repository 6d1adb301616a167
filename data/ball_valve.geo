// eikomesh — the ball-valve pipe of Wang & Murgie (IMR 2006), Section 2 and Fig. 1-2.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Units: inches. Pipe along z from z = -4 to z = 4 (total length 8 in, diameter 1 in), flow in +z
// as in the paper's Section 5. Ball of diameter D = 1.6 in at the origin, stem axis = y (across
// the pipe); its through-bore (diameter 1 in) is turned 45 deg about y: the valve is half open.
// Fluid domain = (pipe - ball) U (ball n bore). The ball is wider than the pipe, so the two pipe
// halves are connected only through the bore.
//
// Run through make_ball_valve.sh (which also welds, orients and names the patches).
SetFactory("OpenCASCADE");
DefineConstant[ h = {0.22, Name "mesh size (in)"} ];
DefineConstant[ D = {1.6, Name "ball diameter (in)"} ];
DefineConstant[ angle = {45, Name "bore angle about the stem (deg)"} ];

L = 8.0;  d = 1.0;
a = angle * Pi / 180;
Cylinder(1) = {0, 0, -L/2, 0, 0, L, d/2};                // pipe
Sphere(2)   = {0, 0, 0, D/2};                            // ball
Cylinder(3) = {-D*Sin(a), 0, -D*Cos(a), 2*D*Sin(a), 0, 2*D*Cos(a), d/2}; // bore, longer than the ball

halves[] = BooleanDifference{ Volume{1}; Delete; }{ Volume{2}; };     // two pipe halves
bore[]   = BooleanIntersection{ Volume{2}; Delete; }{ Volume{3}; Delete; };
fluid[]  = BooleanUnion{ Volume{halves[]}; Delete; }{ Volume{bore[]}; Delete; };
If (#halves[] != 2)
  Error("ball_valve.geo: the ball (D = %g in) must be wider than the pipe (d = %g in) to split it", D, d);
EndIf
If (#fluid[] != 1)
  Error("ball_valve.geo: the fluid domain has %g volumes, expected 1 (is the bore too narrow?)", #fluid[]);
EndIf

eps = 1e-6;
inl[] = Surface In BoundingBox{-1, -1, -L/2 - eps, 1, 1, -L/2 + eps};
outl[] = Surface In BoundingBox{-1, -1, L/2 - eps, 1, 1, L/2 + eps};
all[] = Boundary{ Volume{:}; };
wall[] = all[];
wall[] -= inl[];
wall[] -= outl[];
Physical Surface("inlet", 1) = inl[];
Physical Surface("outlet", 2) = outl[];
Physical Surface("wall", 3) = wall[];
Physical Volume("fluid", 4) = Volume{:};

Mesh.MeshSizeMax = h;
Mesh.MeshSizeMin = h / 4;
Mesh.MeshSizeFromCurvature = 12;   // elements per 2*pi of curvature: resolves bore rim and ball
Mesh.MeshSizeExtendFromBoundary = 1;
Mesh.Algorithm = 6;                // Frontal-Delaunay surfaces
Mesh.Optimize = 1;
