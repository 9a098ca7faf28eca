#pragma once
// Volume common to two spheres (the lens of a sphere-sphere intersection),
// exact: what the local porosity of a measurement sphere is made of.

namespace cemdem::analysis {

// Volume of the intersection of spheres of radii r1, r2 whose centres are d
// apart [m^3]: 0 when apart, the smaller sphere when one contains the other.
double sphere_intersection_volume(double r1, double r2, double d);

} // namespace cemdem::analysis
