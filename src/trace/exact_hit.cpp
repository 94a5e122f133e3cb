#include "trace/exact_hit.h"

#include <algorithm>
#include <cmath>

namespace shadecast {

namespace {

double ddot(DVec3 a, DVec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Embree reported the ray inside the triangle; a barycentric a rounding outside is
// put back on the edge, so interpolation stays a convex blend of the corners.
void clamp_into_triangle(double& u, double& v) {
  u = std::max(u, 0.0), v = std::max(v, 0.0);
  const double sum = u + v;
  if (sum > 1) u /= sum, v /= sum;
}

}  // namespace

RayPlanePoint ray_plane_point(Vec3 origin, Vec3 dir, Vec3 p0, Vec3 p1, Vec3 p2) {
  // Differences of floats are exact in double (for exponents within 29 of each other,
  // every triangle a scene can hold); the products and sums round at 2^-53.
  const DVec3 q0 = to_double(p0), e1 = to_double(p1) - q0, e2 = to_double(p2) - q0, s = to_double(origin) - q0;
  const DVec3 d = to_double(dir), n = cross(e2, e1);
  const double den = ddot(d, n);
  RayPlanePoint r;
  if (den == 0 || !std::isfinite(den)) return r;
  const double inv = 1 / den;
  r.u = ddot(d, cross(e2, s)) * inv;
  r.v = ddot(d, cross(s, e1)) * inv;
  r.t = -ddot(s, n) * inv;
  r.valid = std::isfinite(r.u) && std::isfinite(r.v) && std::isfinite(r.t);
  return r;
}

ExactHit exact_triangle_hit(Vec3 origin, Vec3 dir, Vec3 p0, Vec3 p1, Vec3 p2) {
  const RayPlanePoint r = ray_plane_point(origin, dir, p0, p1, p2);
  double u = r.u, v = r.v, t = r.t;
  if (r.valid) {
    clamp_into_triangle(u, v);
  } else {
    u = v = 1.0 / 3;
    const DVec3 q0 = to_double(p0), d = to_double(dir);
    const DVec3 centroid{(q0.x + p1.x + p2.x) / 3, (q0.y + p1.y + p2.y) / 3, (q0.z + p1.z + p2.z) / 3};
    t = ddot(centroid - to_double(origin), d) / ddot(d, d);
  }
  if (!(t > 0)) t = 0;  // also NaN: a degenerate triangle Embree still met
  return {float(t), float(u), float(v)};
}

ExactHit exact_sphere_hit(Vec3 origin, Vec3 dir, Vec3 center, float radius) {
  const DVec3 d = to_double(dir), oc = to_double(center) - to_double(origin);
  const double r = radius;
  const double a = ddot(d, d), b = ddot(d, oc), c = ddot(oc, oc) - r * r;
  const double root = std::sqrt(std::max(b * b - a * c, 0.0));
  // q = b + sign(b) root has no cancellation; the roots are q / a and c / q.
  const double q = b + std::copysign(root, b);
  double t_near = q / a, t_far = q != 0 ? c / q : 0;
  if (t_near > t_far) std::swap(t_near, t_far);
  double t = t_near > 0 ? t_near : t_far;
  if (!(t > 0)) t = 0;
  return {float(t), 0, 0};
}

}  // namespace shadecast
