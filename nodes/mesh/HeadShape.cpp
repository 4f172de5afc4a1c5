#include "HeadShape.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "SurfaceNets.h"

namespace skg {
namespace {

using glm::dvec3;

// Distance bound to an axis-aligned ellipsoid (Quilez's k0 (k0 - 1) / k1):
// exact on the surface, a close estimate near it.
double ellipsoid(const dvec3& p, const dvec3& c, const dvec3& r) {
  const dvec3 q = p - c;
  const double k0 = glm::length(q / r), k1 = glm::length(q / (r * r));
  return k1 > 1e-12 ? k0 * (k0 - 1.0) / k1 : -std::min(r.x, std::min(r.y, r.z));
}

double sphere(const dvec3& p, const dvec3& c, double r) { return glm::length(p - c) - r; }

// A cone between two spheres (a at radius ra, b at rb), rounded at both ends.
double roundCone(const dvec3& p, const dvec3& a, const dvec3& b, double ra, double rb) {
  const dvec3 ba = b - a, pa = p - a;
  const double len = glm::length(ba);
  const double t = std::clamp(glm::dot(pa, ba) / (len * len), 0.0, 1.0);
  // Radius interpolated along the axis: a close bound for the small taper used here.
  return glm::length(pa - ba * t) - (ra + (rb - ra) * t);
}

// Polynomial smooth minimum of blend width k (Quilez), and the carving dual.
double smoothUnion(double a, double b, double k) {
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}
double smoothSubtract(double from, double cut, double k) { return -smoothUnion(-from, cut, k); }

// The ear in its own frame: x across its thickness (outward), y up, z along
// it (forward). Centre at the origin.
double earLocal(const dvec3& q) {
  double d = ellipsoid(q, dvec3(0, 0, 0), dvec3(0.0055, 0.031, 0.0175));
  d = smoothUnion(d, sphere(q, dvec3(-0.0005, -0.0255, 0.0035), 0.0075), 0.006);  // lobe
  // The scapha: a shallow trough inside the helix rim, then the concha, the
  // deep bowl in front of the ear canal; the rim left standing is the helix.
  d = smoothSubtract(d, ellipsoid(q, dvec3(0.0062, 0.004, -0.0015), dvec3(0.0032, 0.0225, 0.0125)), 0.002);
  d = smoothSubtract(d, ellipsoid(q, dvec3(0.0068, -0.006, 0.003), dvec3(0.0058, 0.0105, 0.0078)), 0.0025);
  return d;
}

// The right ear (x > 0); the left is its mirror image.
double ear(dvec3 p) {
  const dvec3 centre(0.0775, -0.002, -0.015);
  // Turned 22 degrees about y so its back edge stands off the head, and
  // leaning 12 degrees back about x.
  const double ty = 22.0 * 3.14159265358979 / 180.0, tx = -12.0 * 3.14159265358979 / 180.0;
  dvec3 q = p - centre;
  // Inverse rotation: first about y (world to ear), then about x.
  q = dvec3(std::cos(ty) * q.x - std::sin(ty) * q.z, q.y, std::sin(ty) * q.x + std::cos(ty) * q.z);
  q = dvec3(q.x, std::cos(tx) * q.y - std::sin(tx) * q.z, std::sin(tx) * q.y + std::cos(tx) * q.z);
  return earLocal(q);
}

double cranialAndFace(const dvec3& p) {
  const dvec3 m(std::abs(p.x), p.y, p.z);  // bilateral features use the mirrored point
  double d = ellipsoid(p, dvec3(0, 0.025, -0.012), dvec3(0.073, 0.088, 0.097));            // cranium
  d = smoothUnion(d, ellipsoid(p, dvec3(0, -0.012, 0.016), dvec3(0.064, 0.060, 0.078)), 0.02);  // midface
  d = smoothUnion(d, ellipsoid(p, dvec3(0, -0.052, 0.018), dvec3(0.056, 0.048, 0.070)), 0.02);  // jaw
  // The mandible's angles and its body toward the chin.
  d = smoothUnion(d, roundCone(m, dvec3(0.049, -0.058, -0.012), dvec3(0.018, -0.088, 0.066), 0.012, 0.009), 0.016);
  d = smoothUnion(d, ellipsoid(p, dvec3(0, -0.086, 0.074), dvec3(0.021, 0.015, 0.017)), 0.014);  // chin
  d = smoothUnion(d, ellipsoid(m, dvec3(0.044, -0.003, 0.058), dvec3(0.022, 0.013, 0.024)), 0.026);  // cheekbones
  d = smoothUnion(d, ellipsoid(p, dvec3(0, 0.030, 0.076), dvec3(0.048, 0.014, 0.012)), 0.024);  // brow ridge
  // Eye sockets, then the eyeballs under closed lids, and the lid line.
  d = smoothSubtract(d, ellipsoid(m, dvec3(0.032, 0.012, 0.094), dvec3(0.018, 0.0115, 0.017)), 0.010);
  d = smoothUnion(d, ellipsoid(m, dvec3(0.032, 0.0105, 0.0725), dvec3(0.0135, 0.0105, 0.0122)), 0.008);
  d = smoothSubtract(d, ellipsoid(m, dvec3(0.032, 0.0085, 0.0875), dvec3(0.0125, 0.0016, 0.0035)), 0.0012);
  // Nose: the ridge from the bridge to the tip, the tip, the alae, and the
  // nostrils opening downward either side of the columella.
  d = smoothUnion(d, roundCone(p, dvec3(0, 0.013, 0.088), dvec3(0, -0.022, 0.1135), 0.0062, 0.0085), 0.010);
  // Its body back to the face (a nose is a wedge on the face, not a tube in front of it).
  d = smoothUnion(d, roundCone(p, dvec3(0, 0.010, 0.080), dvec3(0, -0.026, 0.098), 0.0064, 0.0090), 0.010);
  d = smoothUnion(d, sphere(p, dvec3(0, -0.0245, 0.1125), 0.0098), 0.006);
  d = smoothUnion(d, sphere(m, dvec3(0.0135, -0.0265, 0.1005), 0.0082), 0.010);
  // The nose's base filled down to the upper lip: the crease beneath the
  // alae is shallow in a real face, and a narrow one would pinch when meshed.
  d = smoothUnion(d, ellipsoid(m, dvec3(0.0105, -0.0345, 0.0965), dvec3(0.0085, 0.0045, 0.0080)), 0.006);
  d = smoothSubtract(d, ellipsoid(m, dvec3(0.0064, -0.0362, 0.1075), dvec3(0.0036, 0.0030, 0.0052)), 0.002);
  // Lips: the upper (with the philtrum's fullness), the lower, and the line
  // where they meet; the mouth's corners tuck in.
  d = smoothUnion(d, ellipsoid(p, dvec3(0, -0.0455, 0.0935), dvec3(0.023, 0.0085, 0.012)), 0.012);
  d = smoothUnion(d, ellipsoid(p, dvec3(0, -0.0585, 0.0905), dvec3(0.0195, 0.0075, 0.0115)), 0.008);
  d = smoothSubtract(d, ellipsoid(p, dvec3(0, -0.0522, 0.1015), dvec3(0.0225, 0.0021, 0.0045)), 0.0015);
  d = smoothSubtract(d, ellipsoid(m, dvec3(0.026, -0.053, 0.086), dvec3(0.005, 0.006, 0.006)), 0.010);
  return d;
}

double neckAndShoulders(const dvec3& p) {
  // An elliptic neck column leaning slightly forward, widening into the shoulders.
  const double t = std::clamp((p.y + 0.20) / 0.16, 0.0, 1.0);
  const dvec3 axis(0, p.y, -0.016 + 0.006 * t);
  const dvec3 q = p - axis;
  const double rx = 0.050, rz = 0.053;
  double column = (std::sqrt((q.x / rx) * (q.x / rx) + (q.z / rz) * (q.z / rz)) - 1.0) * std::min(rx, rz);
  column = smoothSubtract(column, -(p.y + 0.03), 0.02);  // ends inside the head, rounded (an edge would crease the blend)
  // Their widest at the cut, so the cut's rim is a clean right-angled edge.
  const double shoulders = ellipsoid(p, dvec3(0, kHeadCutY, -0.018), dvec3(0.125, 0.036, 0.074));
  return smoothUnion(column, shoulders, 0.035);
}

}  // namespace

HeadSample headField(const dvec3& p) {
  const double head = cranialAndFace(p);
  const double earRight = ear(p), earLeft = ear(dvec3(-p.x, p.y, p.z));
  const double neck = neckAndShoulders(p);
  double d = smoothUnion(head, earRight, 0.006);
  d = smoothUnion(d, earLeft, 0.006);
  d = smoothUnion(d, neck, 0.03);
  HeadSample s;
  // The part is the group nearest the point, so the boundaries between parts
  // run along the blends: round each ear's root, and where the neck meets the
  // jaw (under the chin) and the skull (the nape).
  double best = head;
  if (earRight < best) best = earRight, s.part = HeadPart::EarRight;
  if (earLeft < best) best = earLeft, s.part = HeadPart::EarLeft;
  if (neck < best) best = neck, s.part = HeadPart::Neck;
  // The cut through the shoulders, its rim rounded (a sharp rim would mesh as a staircase).
  const double cut = kHeadCutY - p.y;
  if (cut > d) s.part = HeadPart::Cap;
  s.distance = smoothSubtract(d, -cut, 0.012);
  return s;
}

glm::dvec3 headGradient(const dvec3& p, double h) { return fieldGradient(headDistance, p, h); }

void headBounds(dvec3& lo, dvec3& hi) {
  lo = dvec3(-0.145, kHeadCutY - 0.006, -0.125);
  hi = dvec3(0.145, 0.122, 0.135);
}

glm::dvec3 headLandmark(const char* name, double side) {
  // Each landmark is where a ray from inside the head leaves the surface,
  // at the angles (azimuth, elevation in degrees, from a centre behind the face).
  struct Ray {
    const char* name;
    double azimuth, elevation;
  };
  static const Ray rays[] = {{"forehead", 16, 32}, {"nose", 0, 2}, {"cheek", 36, -8}, {"chin", 14, -42}};
  for (const Ray& r : rays) {
    if (std::strcmp(r.name, name) != 0) continue;
    const double a = r.azimuth * 3.14159265358979 / 180.0 * (side < 0 ? -1.0 : 1.0), e = r.elevation * 3.14159265358979 / 180.0;
    const dvec3 origin(0, 0, -0.01), dir(std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a));
    // March out to the last crossing (outside beyond it), then bisect.
    double t0 = 0.0, t1 = 0.0;
    for (double t = 0.0; t < 0.2; t += 5e-4)
      if (headDistance(origin + dir * t) < 0) t0 = t, t1 = t + 5e-4;
    for (int i = 0; i < 40; ++i) {
      const double m = 0.5 * (t0 + t1);
      (headDistance(origin + dir * m) < 0 ? t0 : t1) = m;
    }
    return origin + dir * (0.5 * (t0 + t1));
  }
  throw std::invalid_argument(std::string("no head landmark named '") + name + "'");
}

}  // namespace skg
