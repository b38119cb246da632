#pragma once
// Internal to sim/ (Bullet types): the contact of a cylindrical tyre with the terrain
// heightfield, found by sampling the tyre's rim instead of running GJK against every
// triangle under it. Each of three slices across the tread (both edges and the middle)
// gives its deepest rim point, so a tyre on a side slope bears on its lower edge, and the
// samples reach 80 degrees up the front and back of the rim, so rocks and steps are met
// there. On a plane it is exact to within r (1 - cos 5 deg), 0.6 mm for a 0.17 m tyre.
#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionCreateFunc.h>

#include "sim/heightfield.hpp"

namespace crossbench::sim {

// Reached through the terrain body's user pointer: the heights the contact samples.
struct TerrainContactSource {
  virtual ~TerrainContactSource() = default;
  virtual const Heightfield& heights() const = 0;
};

class WheelTerrainContact : public btActivatingCollisionAlgorithm {
 public:
  WheelTerrainContact(const btCollisionAlgorithmConstructionInfo& info,
                      const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b,
                      bool swapped);
  ~WheelTerrainContact() override;

  void processCollision(const btCollisionObjectWrapper* a, const btCollisionObjectWrapper* b,
                        const btDispatcherInfo& info, btManifoldResult* result) override;
  btScalar calculateTimeOfImpact(btCollisionObject*, btCollisionObject*, const btDispatcherInfo&,
                                 btManifoldResult*) override {
    return 1.0;
  }
  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (manifold_ != nullptr) manifolds.push_back(manifold_);
  }

  // `swapped`: the terrain is the first object of the pair.
  struct CreateFunc : public btCollisionAlgorithmCreateFunc {
    explicit CreateFunc(bool swapped_order) { m_swapped = swapped_order; }
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& info,
                                                   const btCollisionObjectWrapper* a,
                                                   const btCollisionObjectWrapper* b) override;
  };

 private:
  btPersistentManifold* manifold_ = nullptr;
  bool swapped_;
};

}  // namespace crossbench::sim
