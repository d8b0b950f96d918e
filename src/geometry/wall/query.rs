//! The one wall interface: signed queries, exits, containment.

use crate::geometry::wall::cache::WallCache;
use crate::geometry::wall::sample::WallSample;
use crate::math::{Real, Vec3};

/// A vessel wall: the analytic [`Cylinder`](crate::geometry::Cylinder), a mesh wall
/// ([`VesselMesh`](crate::geometry::wall::VesselMesh)) and the compiled
/// [`Anatomy`](crate::geometry::Anatomy) answer the same queries.
///
/// Every implementation is exact unless it flags a sample [`WallSample::far`]; the `cache` is
/// the caller's ([`WallCache::default`] is the empty one), ignored by walls that need none.
pub trait Wall {
    /// Exact nearest wall point, signed distance and inward normal at `p` \[m\].
    fn query(&self, p: &Vec3, cache: &mut WallCache) -> WallSample;

    /// Like [`query`](Self::query), but when the wall is provably farther than `reach` \[m\]
    /// a mesh may answer from the cache or a clearance ball, flagged [`WallSample::far`] (no
    /// contact possible; distance and normal estimated for the electrostatic far field, see
    /// `docs/meshes.md`). Pass e.g. twice the robot radius. Exact walls answer
    /// [`query`](Self::query).
    #[inline]
    fn query_within(&self, p: &Vec3, reach: Real, cache: &mut WallCache) -> WallSample {
        let _ = reach;
        self.query(p, cache)
    }

    /// Whether the point has left the domain through an inlet or outlet.
    fn exited(&self, p: &Vec3) -> bool;

    /// Whether a sphere of radius `r` \[m\] centred at `p` fits inside the lumen: not beyond
    /// an opening, and at least `r` from the wall on its inner side (used to check start
    /// points and targets).
    fn contains(&self, p: &Vec3, r: Real) -> bool {
        let mut cache = WallCache::default();
        !self.exited(p) && self.query(p, &mut cache).distance >= r
    }
}
