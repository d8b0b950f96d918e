//! `SegmentRef`: a centerline segment as the obstacle world remembers it, and the test that
//! the bounded lumen check ([`crate::obstacles::ObstacleWall::check`]) answers exactly as the
//! full scan.
//!
//! (This module held a uniform grid listing candidate segments per cell; the chunk bounds of
//! [`crate::geometry::centerline::AxialChunks`] replaced it: a few segment tests per query
//! instead of a cell's list, no build over a volume.)

/// One centerline segment: branch and index of its first point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct SegmentRef {
    /// Branch index.
    pub branch: u32,
    /// Segment index in the branch (points `seg`, `seg + 1`).
    pub seg: u32,
}

#[cfg(test)]
mod tests {
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use crate::geometry::centerline::{Branch, CenterlineGraph};
    use crate::math::Vec3;
    use crate::obstacles::{LumenCheck, ObstacleWall};

    /// A Y (10 mm parent, two 10 mm daughters at ±30°, radius 1 mm tapering to 0.8 mm).
    fn y() -> CenterlineGraph {
        let j = Vec3::new(0.01, 0.0, 0.0);
        let pts: Vec<Vec3> = (0..=20)
            .map(|i| Vec3::new(5e-4 * i as f64, 0.0, 0.0))
            .collect();
        let mut parent = Branch::new(pts, vec![1e-3; 21]);
        parent.children = vec![1, 2];
        let mut branches = vec![parent];
        for s in [1.0, -1.0] {
            let d = Vec3::new(30f64.to_radians().cos(), s * 30f64.to_radians().sin(), 0.0);
            let pts: Vec<Vec3> = (0..=20).map(|i| j + d * (5e-4 * i as f64)).collect();
            let r = (0..=20).map(|i| 1e-3 - 1e-5 * i as f64).collect();
            let mut b = Branch::new(pts, r);
            b.parent = Some(0);
            branches.push(b);
        }
        CenterlineGraph { branches }
    }

    #[test]
    fn the_bounded_check_answers_exactly_as_the_full_scan() {
        // The bounds only prune segments and branches that cannot decide the answer (module
        // docs of `AxialChunks`, `ObstacleWall::check_segment`): for every point, inside or
        // not, `check_segment` must equal the full scan bit for bit (the nearest segment
        // included), on a Y and on the shipped bifurcation's centerline, for a point and a
        // body's bounding radius; and `project` must equal `CenterlineGraph::project`.
        let file = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/meshes/bifurcation.centerline.json"
        );
        let bif =
            crate::geometry::centerline::read_centerline_json(std::path::Path::new(file)).unwrap();
        let cases = [
            (
                y(),
                Vec3::new(-2e-3, -8e-3, -1.2e-3),
                Vec3::new(0.022, 8e-3, 1.2e-3),
            ),
            (
                bif,
                Vec3::new(-2e-3, -9e-3, -1e-3),
                Vec3::new(0.024, 9e-3, 4e-3),
            ),
        ];
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for (g, lo, hi) in cases {
            let wall = ObstacleWall::tube(g, 16);
            let full = |p: &Vec3, a: f64| {
                wall.check_full_segment(p, a, |b| {
                    crate::obstacles::wall::branch_distance(&wall.centerline.branches[b], p)
                })
            };
            let mut inside = 0;
            for k in 0..20_000 {
                let f = Vec3::new(rng.random(), rng.random(), rng.random());
                let p = lo + (hi - lo).component_mul(&f);
                let a = if k % 2 == 0 { 0.0 } else { 3.9e-6 };
                assert_eq!(wall.project(&p), wall.centerline.project(&p), "at {p:?}");
                let got = wall.check_segment(&p, a);
                assert_eq!(got, full(&p, a), "at {p:?}");
                assert_eq!(got.0, wall.check_full(&p, a));
                // The projection back uses the scan of the branch's segments.
                if let LumenCheck::Outside {
                    branch, axis_point, ..
                } = got.0
                {
                    let br = &wall.centerline.branches[branch];
                    let scan = crate::obstacles::wall::nearest_on_branch(br, &p);
                    assert_eq!(axis_point, scan.0, "at {p:?}");
                }
                inside += matches!(got.0, LumenCheck::Inside(_)) as usize;
            }
            // Both classes are exercised.
            assert!(inside > 1000 && inside < 19_000, "{inside}");
        }
    }
}
