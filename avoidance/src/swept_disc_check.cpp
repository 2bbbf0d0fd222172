#include "avoidance/swept_disc_check.hpp"

#include <ccd/ccd.h>

#include <cmath>

// The same bits on the host and the Cortex-M4F: libccd is built in single
// precision for both (toolchain/libccd.cmake).
static_assert(sizeof(ccd_real_t) == sizeof(float), "libccd must be the single-precision build");

namespace radavoid::avoidance {
namespace {

// Shapes are extruded to z in [-0.5, 0.5] so libccd's 3-D support functions
// describe them; the 2-D answer is the same.
constexpr ccd_real_t kHalfHeight = static_cast<ccd_real_t>(0.5);

struct SweptShape {
  ccd_real_t ax, ay, bx, by, r;
};
struct DiscShape {
  ccd_real_t cx, cy, r;
};

// Support of a segment swept by a disc (a stadium) in direction d.
void swept_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* s = static_cast<const SweptShape*>(obj);
  const ccd_real_t dx = ccdVec3X(dir);
  const ccd_real_t dy = ccdVec3Y(dir);
  const ccd_real_t along_a = s->ax * dx + s->ay * dy;
  const ccd_real_t along_b = s->bx * dx + s->by * dy;
  const bool use_a = along_a >= along_b;
  const ccd_real_t px = use_a ? s->ax : s->bx;
  const ccd_real_t py = use_a ? s->ay : s->by;
  const ccd_real_t norm = CCD_SQRT(dx * dx + dy * dy);
  const ccd_real_t ox = norm > CCD_EPS ? s->r * dx / norm : static_cast<ccd_real_t>(0);
  const ccd_real_t oy = norm > CCD_EPS ? s->r * dy / norm : static_cast<ccd_real_t>(0);
  ccdVec3Set(out, px + ox, py + oy, ccdVec3Z(dir) >= 0 ? kHalfHeight : -kHalfHeight);
}

void disc_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* c = static_cast<const DiscShape*>(obj);
  const ccd_real_t dx = ccdVec3X(dir);
  const ccd_real_t dy = ccdVec3Y(dir);
  const ccd_real_t norm = CCD_SQRT(dx * dx + dy * dy);
  const ccd_real_t ox = norm > CCD_EPS ? c->r * dx / norm : static_cast<ccd_real_t>(0);
  const ccd_real_t oy = norm > CCD_EPS ? c->r * dy / norm : static_cast<ccd_real_t>(0);
  ccdVec3Set(out, c->cx + ox, c->cy + oy, ccdVec3Z(dir) >= 0 ? kHalfHeight : -kHalfHeight);
}

void swept_center(const void* obj, ccd_vec3_t* out) {
  const auto* s = static_cast<const SweptShape*>(obj);
  ccdVec3Set(out, (s->ax + s->bx) / 2, (s->ay + s->by) / 2, 0);
}

void disc_center(const void* obj, ccd_vec3_t* out) {
  const auto* c = static_cast<const DiscShape*>(obj);
  ccdVec3Set(out, c->cx, c->cy, 0);
}

struct EllipseShape {
  ccd_real_t cx, cy, r, k, sxx, sxy, syy;
};

// Support of disc (+) k-sigma ellipse: the disc's plus k Sigma d / sqrt(d^T Sigma d).
void ellipse_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* e = static_cast<const EllipseShape*>(obj);
  const ccd_real_t dx = ccdVec3X(dir);
  const ccd_real_t dy = ccdVec3Y(dir);
  const ccd_real_t norm = CCD_SQRT(dx * dx + dy * dy);
  ccd_real_t ox = 0;
  ccd_real_t oy = 0;
  if (norm > CCD_EPS) {
    ox = e->r * dx / norm;
    oy = e->r * dy / norm;
    const ccd_real_t sdx = e->sxx * dx + e->sxy * dy;
    const ccd_real_t sdy = e->sxy * dx + e->syy * dy;
    const ccd_real_t q = dx * sdx + dy * sdy;
    if (q > CCD_EPS * norm * norm) {
      const ccd_real_t s = e->k / CCD_SQRT(q);
      ox += s * sdx;
      oy += s * sdy;
    }
  }
  ccdVec3Set(out, e->cx + ox, e->cy + oy, ccdVec3Z(dir) >= 0 ? kHalfHeight : -kHalfHeight);
}

void ellipse_center(const void* obj, ccd_vec3_t* out) {
  const auto* e = static_cast<const EllipseShape*>(obj);
  ccdVec3Set(out, e->cx, e->cy, 0);
}

bool finite(const Point2& p) noexcept {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m);
}

}  // namespace

ContactStatus swept_disc_contact(const SweptDisc& vehicle, const Disc& obstacle) noexcept {
  if (!finite(vehicle.start) || !finite(vehicle.end) || !finite(obstacle.centre) || !(vehicle.radius_m > 0.0F) ||
      !(obstacle.radius_m > 0.0F) || !std::isfinite(vehicle.radius_m) || !std::isfinite(obstacle.radius_m)) {
    return ContactStatus::kInvalidInput;
  }
  // ccd_real_t is float in the target builds (libccd compiled with
  // CCD_SINGLE) and double with the host's Debian libccd.
  const auto r = [](float v) { return static_cast<ccd_real_t>(v); };
  const SweptShape a{r(vehicle.start.x_m), r(vehicle.start.y_m), r(vehicle.end.x_m), r(vehicle.end.y_m),
                     r(vehicle.radius_m)};
  const DiscShape b{r(obstacle.centre.x_m), r(obstacle.centre.y_m), r(obstacle.radius_m)};

  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = swept_support;
  ccd.support2 = disc_support;
  ccd.center1 = swept_center;
  ccd.center2 = disc_center;
  ccd.max_iterations = kCcdMaxIterations;
  ccd.mpr_tolerance = static_cast<ccd_real_t>(1e-4);
  // ccdMPRIntersect allocates nothing (unlike the EPA penetration calls).
  return ccdMPRIntersect(&a, &b, &ccd) != 0 ? ContactStatus::kContact : ContactStatus::kClear;
}

ContactStatus swept_disc_ellipse_contact(const SweptDisc& vehicle, const InflatedEllipse& obstacle) noexcept {
  const float sxx = obstacle.cov_m2[0][0];
  const float sxy = obstacle.cov_m2[0][1];
  const float syx = obstacle.cov_m2[1][0];
  const float syy = obstacle.cov_m2[1][1];
  const bool cov_finite = std::isfinite(sxx) && std::isfinite(sxy) && std::isfinite(syx) && std::isfinite(syy);
  if (!finite(vehicle.start) || !finite(vehicle.end) || !finite(obstacle.centre) || !std::isfinite(vehicle.radius_m) ||
      !(vehicle.radius_m > 0.0F) || !std::isfinite(obstacle.radius_m) || !(obstacle.radius_m >= 0.0F) ||
      !std::isfinite(obstacle.k_sigma) || !(obstacle.k_sigma >= 0.0F) || !cov_finite || sxx < 0.0F || syy < 0.0F ||
      std::fabs(sxy - syx) > 1e-6F + 1e-4F * (sxx + syy) ||
      sxx * syy - sxy * syx < -1e-6F * (sxx + syy) * (sxx + syy)) {
    return ContactStatus::kInvalidInput;
  }
  const auto r = [](float v) { return static_cast<ccd_real_t>(v); };
  const SweptShape a{r(vehicle.start.x_m), r(vehicle.start.y_m), r(vehicle.end.x_m), r(vehicle.end.y_m),
                     r(vehicle.radius_m)};
  const EllipseShape b{r(obstacle.centre.x_m),
                       r(obstacle.centre.y_m),
                       r(obstacle.radius_m),
                       r(obstacle.k_sigma),
                       r(sxx),
                       r(0.5F * (sxy + syx)),
                       r(syy)};
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = swept_support;
  ccd.support2 = ellipse_support;
  ccd.center1 = swept_center;
  ccd.center2 = ellipse_center;
  ccd.max_iterations = kCcdMaxIterations;
  ccd.mpr_tolerance = static_cast<ccd_real_t>(1e-4);
  return ccdMPRIntersect(&a, &b, &ccd) != 0 ? ContactStatus::kContact : ContactStatus::kClear;
}

}  // namespace radavoid::avoidance
