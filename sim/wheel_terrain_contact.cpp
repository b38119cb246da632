#include "sim/wheel_terrain_contact.hpp"

#include <BulletCollision/BroadphaseCollision/btDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace crossbench::sim {

WheelTerrainContact::WheelTerrainContact(const btCollisionAlgorithmConstructionInfo& info,
                                         const btCollisionObjectWrapper* a,
                                         const btCollisionObjectWrapper* b, bool swapped)
    : btActivatingCollisionAlgorithm(info, a, b), swapped_(swapped) {
  manifold_ = m_dispatcher->getNewManifold(a->getCollisionObject(), b->getCollisionObject());
}

WheelTerrainContact::~WheelTerrainContact() {
  if (manifold_ != nullptr) m_dispatcher->releaseManifold(manifold_);
}

btCollisionAlgorithm* WheelTerrainContact::CreateFunc::CreateCollisionAlgorithm(
    btCollisionAlgorithmConstructionInfo& info, const btCollisionObjectWrapper* a,
    const btCollisionObjectWrapper* b) {
  void* memory = info.m_dispatcher1->allocateCollisionAlgorithm(sizeof(WheelTerrainContact));
  return new (memory) WheelTerrainContact(info, a, b, m_swapped);
}

void WheelTerrainContact::processCollision(const btCollisionObjectWrapper* a,
                                           const btCollisionObjectWrapper* b,
                                           const btDispatcherInfo&, btManifoldResult* result) {
  const btCollisionObjectWrapper* wheel = swapped_ ? b : a;
  const btCollisionObjectWrapper* terrain = swapped_ ? a : b;
  const auto* source =
      static_cast<const TerrainContactSource*>(terrain->getCollisionObject()->getUserPointer());
  const auto* cylinder = static_cast<const btCylinderShapeZ*>(wheel->getCollisionShape());
  if (source == nullptr) return;
  const Heightfield& hf = source->heights();
  result->setPersistentManifold(manifold_);

  const btTransform& T = wheel->getWorldTransform();
  const btVector3 axis = T.getBasis().getColumn(2);
  const btVector3 centre = T.getOrigin();
  const btVector3 half = cylinder->getHalfExtentsWithMargin();
  const double radius = half.x(), half_width = half.z();
  // "Down" in the tyre's plane, and the rolling direction; a tyre lying flat has no rim
  // pointing down and leaves its contacts to the chassis.
  btVector3 down = btVector3(0, 0, -1) - axis * (-axis.z());
  if (down.length2() < 1e-6) return;
  down.normalize();
  const btVector3 ahead = axis.cross(down);
  constexpr int kSamples = 17;  // -80 .. 80 deg in 10 deg steps
  const double breaking = manifold_->getContactBreakingThreshold();

  for (double s : {-half_width, 0.0, half_width}) {
    const btVector3 slice = centre + axis * s;
    const auto rim = [&](double angle) {
      return slice + radius * (std::cos(angle) * down + std::sin(angle) * ahead);
    };
    // Depth of a rim point below the local triangle's plane, measured along its normal.
    const auto depth_at = [&](const btVector3& p, Eigen::Vector3d& n) {
      n = hf.normal(p.x(), p.y());
      return (hf.height(p.x(), p.y()) - p.z()) * n.z();
    };
    constexpr double kStep = 10.0 * std::numbers::pi / 180.0;
    double depths[kSamples];
    int best = -1;
    for (int k = 0; k < kSamples; ++k) {
      const btVector3 p = rim((k - kSamples / 2) * kStep);
      Eigen::Vector3d n;
      depths[k] = hf.contains(p.x(), p.y()) ? depth_at(p, n) : -1e30;
      if (best < 0 || depths[k] > depths[best]) best = k;
    }
    // A parabola through the deepest sample and its neighbours puts the contact where the
    // rim really is deepest, so it does not jump by whole samples as the tyre settles.
    double offset = 0.0;
    if (best > 0 && best < kSamples - 1 && depths[best - 1] > -1e29 && depths[best + 1] > -1e29) {
      const double curvature = depths[best - 1] - 2.0 * depths[best] + depths[best + 1];
      if (curvature < 0.0)
        offset = std::clamp(0.5 * (depths[best - 1] - depths[best + 1]) / curvature, -0.5, 0.5);
    }
    const btVector3 best_point = rim((best - kSamples / 2 + offset) * kStep);
    if (!hf.contains(best_point.x(), best_point.y())) continue;
    Eigen::Vector3d n;
    const double best_depth = depth_at(best_point, n);
    const btVector3 best_normal(n.x(), n.y(), n.z());
    if (best_depth < -breaking) continue;
    const btVector3 on_terrain = best_point + best_normal * best_depth;
    // Triangle identifiers in Bullet's heightfield convention (row, 2 x + k, k = 0 for the
    // cell's upper triangle), so the material callback reads it like any other contact.
    const Eigen::Vector2d g =
        (Eigen::Vector2d(best_point.x(), best_point.y()) - hf.origin()) / hf.resolution();
    const int ix = std::clamp(static_cast<int>(g.x()), 0, hf.nx() - 2),
              iy = std::clamp(static_cast<int>(g.y()), 0, hf.ny() - 2);
    const bool upper = (g.y() - iy) > (g.x() - ix);
    // Bullet's conventions: the contact is given in this algorithm's argument order (normal
    // on the second object, point on it), but the triangle identifiers in the result's own
    // body order, which a compound parent may have swapped.
    const int part = iy, index = 2 * ix + (upper ? 0 : 1);
    if (result->getBody0Internal() == terrain->getCollisionObject()) {
      result->setShapeIdentifiersA(part, index);
    } else {
      result->setShapeIdentifiersB(part, index);
    }
    if (swapped_) {
      result->addContactPoint(-best_normal, best_point, static_cast<btScalar>(-best_depth));
    } else {
      result->addContactPoint(best_normal, on_terrain, static_cast<btScalar>(-best_depth));
    }
  }
  result->refreshContactPoints();
}

}  // namespace crossbench::sim
