//! The result of a wall query, shared by the analytic cylinder and every mesh.

use crate::math::{Real, Vec3};

/// The nearest vessel wall seen from a point (the robot's centre).
///
/// The robot's gap is `delta = distance - r` (paper eq. 17: h = r + δ): negative δ is an
/// indentation into the wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallSample {
    /// Distance from the point to the nearest wall point \[m\]; positive inside the lumen,
    /// negative when the point itself is outside the wall surface.
    pub distance: Real,
    /// Unit normal of the wall at the nearest point, pointing into the lumen \[-\].
    pub normal: Vec3,
    /// The nearest wall point \[m\].
    pub closest: Vec3,
    /// `true` when the wall is provably farther than the reach the caller asked for
    /// ([`Wall::query_within`](crate::geometry::wall::Wall::query_within) of a mesh wall): then
    /// there is no contact, and `distance` and `normal` are estimates for the electrostatic
    /// far field (from a clearance ball, or first order from the last exact query; error
    /// bounds in `docs/meshes.md`). Always `false` for exact queries.
    pub far: bool,
}

impl Default for WallSample {
    /// [`WallSample::far`].
    fn default() -> Self {
        Self::far()
    }
}

impl WallSample {
    /// A sample for a point with no wall in reach (`distance = +inf`, normal +z).
    pub fn far() -> Self {
        Self {
            distance: Real::INFINITY,
            normal: Vec3::z(),
            closest: Vec3::zeros(),
            far: true,
        }
    }

    /// The gap δ between a sphere of radius `r` \[m\] centred at the query point and the wall \[m\].
    #[inline]
    pub fn gap(&self, r: Real) -> Real {
        self.distance - r
    }
}
