//! A bend: straight lead-in along +x, a circular arc turning towards +y, straight lead-out.

use crate::error::SpecError;
use crate::geometry::centerline::{Branch, CenterlineGraph};
use crate::geometry::generate::straight::check_resolution;
use crate::geometry::generate::tube::{Ring, ring_sagitta, rings_for_budget, sweep};
use crate::geometry::generate::{GeneratedVessel, IdealSurface};
use crate::math::{Real, Vec3};

/// A constant-radius tube bent in the horizontal plane z = `axis_z`, starting at
/// (0, 0, `axis_z`) along +x.
///
/// The centerline is a straight segment of length `lead_in`, an arc of radius `bend_radius`
/// through `angle`, and a straight segment of length `lead_out`. Since the radius is constant
/// and `bend_radius` > `radius`, the wall is exactly the set of points at distance `radius` from
/// that curve, so the signed distance is exact: R − dist(p, curve).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Curved {
    /// Lumen radius \[m\] (default 1.5 mm, the paper's D = 3 mm).
    pub radius: Real,
    /// Radius of curvature of the centerline \[m\] (default 15 mm, a tight arterial bend).
    pub bend_radius: Real,
    /// Bend angle \[rad\] (default π/2).
    pub angle: Real,
    /// Straight length before the bend \[m\] (default 10 mm).
    pub lead_in: Real,
    /// Straight length after the bend \[m\] (default 10 mm).
    pub lead_out: Real,
    /// z of the centerline plane \[m\] (default 1.5 mm: the floor of the lead-in is z = 0).
    pub axis_z: Real,
    /// Vertices per ring (default 64).
    pub segments: usize,
    /// Triangle budget (default 38,400: binary STL under 2 MB).
    pub max_triangles: usize,
}

impl Default for Curved {
    fn default() -> Self {
        Self {
            radius: 1.5e-3,
            bend_radius: 15e-3,
            angle: std::f64::consts::FRAC_PI_2,
            lead_in: 10e-3,
            lead_out: 10e-3,
            axis_z: 1.5e-3,
            segments: 64,
            max_triangles: 38_400,
        }
    }
}

impl Curved {
    /// Checks the shape is a valid tube (no self-overlap at the bend).
    pub fn validate(&self) -> Result<(), SpecError> {
        positive("radius", self.radius)?;
        positive("bend-radius", self.bend_radius)?;
        if self.bend_radius <= 1.5 * self.radius {
            return Err(SpecError::invalid(
                "bend-radius",
                self.bend_radius,
                "must exceed 1.5 × radius (the inner wall would fold)",
            ));
        }
        if !(self.angle.is_finite() && self.angle > 0.0 && self.angle <= std::f64::consts::PI) {
            return Err(SpecError::invalid(
                "angle",
                self.angle.to_degrees(),
                "must be in (0, 180] degrees",
            ));
        }
        for (k, v) in [("lead-in", self.lead_in), ("lead-out", self.lead_out)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SpecError::invalid(k, v, "must be >= 0"));
            }
        }
        if !self.axis_z.is_finite() {
            return Err(SpecError::invalid("axis-z", self.axis_z, "must be finite"));
        }
        check_resolution(self.segments, self.max_triangles)
    }

    /// Total centerline length \[m\].
    pub fn length(&self) -> Real {
        self.lead_in + self.bend_radius * self.angle + self.lead_out
    }

    /// Centre of the bend's circle \[m\].
    fn bend_centre(&self) -> Vec3 {
        Vec3::new(self.lead_in, self.bend_radius, self.axis_z)
    }

    /// Centerline point and unit tangent at arc length `s` \[m\].
    pub fn centerline_at(&self, s: Real) -> (Vec3, Vec3) {
        let arc = self.bend_radius * self.angle;
        if s <= self.lead_in {
            (Vec3::new(s, 0.0, self.axis_z), Vec3::x())
        } else if s <= self.lead_in + arc {
            let phi = (s - self.lead_in) / self.bend_radius;
            let c = self.bend_centre();
            (
                c + Vec3::new(phi.sin(), -phi.cos(), 0.0) * self.bend_radius,
                Vec3::new(phi.cos(), phi.sin(), 0.0),
            )
        } else {
            let (end, t) = self.centerline_at(self.lead_in + arc);
            (end + t * (s - self.lead_in - arc), t)
        }
    }

    /// Exact signed distance to the wall \[m\], positive inside.
    pub fn signed_distance(&self, p: &Vec3) -> Real {
        let arc = self.bend_radius * self.angle;
        let (a0, _) = self.centerline_at(0.0);
        let (a1, _) = self.centerline_at(self.lead_in);
        let (b0, tb) = self.centerline_at(self.lead_in + arc);
        let b1 = b0 + tb * self.lead_out;
        let mut d = point_segment(p, &a0, &a1).min(point_segment(p, &b0, &b1));
        // The arc: in-plane angle of p around the bend centre, measured from the start radius.
        let c = self.bend_centre();
        let q = Vec3::new(p.x - c.x, p.y - c.y, 0.0);
        let phi = q.x.atan2(-q.y);
        if (0.0..=self.angle).contains(&phi) {
            let rho = q.norm();
            d = d.min(((rho - self.bend_radius).powi(2) + (p.z - c.z).powi(2)).sqrt());
        }
        self.radius - d
    }

    /// The mesh, its centerline and the exact surface.
    pub fn generate(&self) -> Result<GeneratedVessel, SpecError> {
        self.validate()?;
        let n = rings_for_budget(self.max_triangles, self.segments);
        let len = self.length();
        let rings: Vec<Ring> = (0..n)
            .map(|i| {
                let (centre, tangent) = self.centerline_at(len * i as Real / (n - 1) as Real);
                Ring {
                    centre,
                    tangent,
                    radius: self.radius,
                }
            })
            .collect();
        let points: Vec<Vec3> = rings.iter().map(|r| r.centre).collect();
        let ds = len / (n - 1) as Real;
        // Chord error of the outer wall between rings: (Rc + R)(1 − cos(Δφ/2)).
        let dphi = ds / self.bend_radius;
        let chord = (self.bend_radius + self.radius) * (1.0 - (dphi / 2.0).cos());
        Ok(GeneratedVessel {
            mesh: sweep(&rings, self.segments),
            centerline: CenterlineGraph::from_branches(vec![Branch::new(
                points.clone(),
                vec![self.radius; points.len()],
            )]),
            surface: IdealSurface::Curved(*self),
            sagitta: ring_sagitta(self.radius, self.segments) + chord,
            openings: vec![points[0], points[points.len() - 1]],
        })
    }
}

/// Distance from `p` to the segment `a`–`b` \[m\].
pub(crate) fn point_segment(p: &Vec3, a: &Vec3, b: &Vec3) -> Real {
    crate::math::point_segment_d2(p, a, b).sqrt()
}

/// Refuses non-positive or non-finite lengths.
pub(crate) fn positive(key: &str, v: Real) -> Result<(), SpecError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SpecError::invalid(key, v, "must be > 0"))
    }
}
