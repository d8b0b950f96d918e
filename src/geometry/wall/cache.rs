//! The state a wall carries from one query to the next (in `Data`, never in `Model`).

use crate::math::{Real, Vec3};

/// Mutable acceleration state carried between wall queries (in `Data`, never in `Model`).
///
/// Mesh walls keep here what the last exact query proved, so that consecutive queries (RK4
/// stages, consecutive steps) can skip the BVH: the closest triangle and a lower bound on the
/// distance to every other triangle (one triangle test while it holds), a short list of
/// candidate triangles valid within `margin` of `anchor` (a brute-force pass over a few
/// triangles), and the exact distance at `point` (a Lipschitz bound that proves the wall far).
/// The analytic cylinder ignores it. `WallCache::default()` is the empty cache.
#[derive(Clone, Debug, PartialEq)]
pub struct WallCache {
    /// Index of the last closest triangle, `u32::MAX` when unknown.
    pub triangle: u32,
    /// The point of the last exact query \[m\].
    pub point: Vec3,
    /// The signed distance found at `point` \[m\] (NaN when unknown).
    pub distance: Real,
    /// Lower bound, at `point`, on the distance to every triangle outside the level-2 set
    /// (the first `near` candidates) \[m\].
    pub second: Real,
    /// Lower bound, at `anchor`, on the distance to every triangle not in `candidates` \[m\].
    pub second_outside: Real,
    /// The inward normal found at `point` \[-\].
    pub normal: Vec3,
    /// The closest wall point found at `point` \[m\].
    pub closest: Vec3,
    /// Where the candidate list was built \[m\].
    pub anchor: Vec3,
    /// The candidate list holds the closest triangle of every point within this distance of
    /// `anchor` \[m\].
    pub margin: Real,
    /// Candidate triangles (empty when unknown).
    pub candidates: Vec<u32>,
    /// The first `near` candidates (nearest first at `point`) are the level-2 set; `second`
    /// bounds every other triangle.
    pub near: usize,
    /// Reused buffer (distances, triangles).
    pub scratch: Vec<(Real, u32)>,
    /// The clearance ball of the last far proof (`u32::MAX` when none; see
    /// `geometry::wall::clearance`).
    pub ball: u32,
    /// The triangle whose certified cell held the last exact query (`u32::MAX` when none; see
    /// `geometry::wall::cells`).
    pub cell: u32,
    /// Where the smooth wall's vertex list was collected \[m\] (NaN when none; see
    /// `geometry::wall::smooth`).
    pub smooth_anchor: Vec3,
    /// The smooth wall's vertex list: every vertex whose support comes within the wall's
    /// margin of `smooth_anchor`.
    pub smooth: Vec<u32>,
    /// Where the smooth wall's short list was filtered from `smooth` \[m\] (NaN when none).
    pub hot_anchor: Vec3,
    /// The short list: the vertices of `smooth` whose support comes within the wall's short
    /// radius of `hot_anchor` (every vertex that can weigh on a query there).
    pub hot: Vec<u32>,
    /// Where the last smooth sample was taken \[m\] (NaN when none) and its distance \[m\].
    pub smooth_at: Vec3,
    pub smooth_distance: Real,
    /// How many queries each level answered: far, same triangle, candidates, full BVH
    /// (diagnostics for benchmarks).
    pub levels: [u64; 4],
}

impl Default for WallCache {
    fn default() -> Self {
        let nan = Vec3::new(Real::NAN, Real::NAN, Real::NAN);
        Self {
            triangle: u32::MAX,
            point: nan,
            distance: Real::NAN,
            second: Real::NAN,
            second_outside: Real::NAN,
            normal: Vec3::z(),
            closest: nan,
            anchor: nan,
            margin: -1.0,
            candidates: Vec::new(),
            near: 0,
            scratch: Vec::new(),
            ball: u32::MAX,
            cell: u32::MAX,
            smooth_anchor: nan,
            smooth: Vec::new(),
            hot_anchor: nan,
            hot: Vec::new(),
            smooth_at: nan,
            smooth_distance: Real::NAN,
            levels: [0; 4],
        }
    }
}
