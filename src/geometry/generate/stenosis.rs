//! A straight tube with a local cosine-profile narrowing.

use crate::error::SpecError;
use crate::geometry::centerline::{Branch, CenterlineGraph};
use crate::geometry::generate::curved::positive;
use crate::geometry::generate::straight::check_resolution;
use crate::geometry::generate::tube::{Ring, ring_sagitta, rings_for_budget, sweep};
use crate::geometry::generate::{GeneratedVessel, IdealSurface};
use crate::math::{Real, Vec3};
use std::f64::consts::TAU;

/// A straight tube along +x from x = 0 to `length`, axis at (y = 0, z = `axis_z`), narrowed
/// around x = `length`/2 by the cosine profile
/// r(x) = R·(1 − S·(1 + cos(2π(x − x_c)/L_s))/2) for |x − x_c| ≤ L_s/2 and R elsewhere,
/// so the throat radius is R(1 − S) (S = `severity`, the fractional diameter reduction).
///
/// The signed distance to this surface of revolution is computed in the meridian plane as
/// the distance from (x, ρ) to the profile curve, minimised numerically (dense sampling, then
/// golden-section refinement: accurate to ~1e-12 m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stenosis {
    /// Unobstructed lumen radius R \[m\] (default 1.5 mm).
    pub radius: Real,
    /// Tube length \[m\] (default 30 mm).
    pub length: Real,
    /// Fractional diameter reduction S at the throat \[-\] (default 0.5: a 50 % stenosis,
    /// the usual threshold of clinical significance).
    pub severity: Real,
    /// Axial length L_s of the narrowing \[m\] (default 8 mm).
    pub stenosis_length: Real,
    /// z of the axis \[m\] (default 1.5 mm).
    pub axis_z: Real,
    /// Vertices per ring (default 64).
    pub segments: usize,
    /// Triangle budget (default 38,400: binary STL under 2 MB).
    pub max_triangles: usize,
}

impl Default for Stenosis {
    fn default() -> Self {
        Self {
            radius: 1.5e-3,
            length: 30e-3,
            severity: 0.5,
            stenosis_length: 8e-3,
            axis_z: 1.5e-3,
            segments: 64,
            max_triangles: 38_400,
        }
    }
}

impl Stenosis {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), SpecError> {
        positive("radius", self.radius)?;
        positive("length", self.length)?;
        positive("stenosis-length", self.stenosis_length)?;
        if self.stenosis_length > self.length {
            return Err(SpecError::invalid(
                "stenosis-length",
                self.stenosis_length,
                "must not exceed the length",
            ));
        }
        if !(self.severity.is_finite() && (0.0..0.95).contains(&self.severity)) {
            return Err(SpecError::invalid(
                "severity",
                self.severity,
                "must be in [0, 0.95)",
            ));
        }
        if !self.axis_z.is_finite() {
            return Err(SpecError::invalid("axis-z", self.axis_z, "must be finite"));
        }
        check_resolution(self.segments, self.max_triangles)
    }

    /// Profile radius r(x) \[m\].
    pub fn profile(&self, x: Real) -> Real {
        let u = x - self.length / 2.0;
        if u.abs() >= self.stenosis_length / 2.0 {
            self.radius
        } else {
            self.radius
                * (1.0 - self.severity * (1.0 + (TAU * u / self.stenosis_length).cos()) / 2.0)
        }
    }

    /// Exact signed distance to the wall \[m\], positive inside.
    pub fn signed_distance(&self, p: &Vec3) -> Real {
        let rho = (p.y * p.y + (p.z - self.axis_z).powi(2)).sqrt();
        let d = self.meridian_distance(p.x, rho);
        if rho < self.profile(p.x) { d } else { -d }
    }

    /// Distance from (x, ρ) in the meridian plane to the profile curve \[m\].
    fn meridian_distance(&self, x: Real, rho: Real) -> Real {
        let f = |xp: Real| ((x - xp).powi(2) + (rho - self.profile(xp)).powi(2)).sqrt();
        // The vertical distance bounds the answer, so the foot lies within ±w of x.
        let w = (rho - self.profile(x)).abs();
        if w <= 0.0 {
            return 0.0;
        }
        const SAMPLES: usize = 200;
        let step = 2.0 * w / SAMPLES as Real;
        let (mut best_x, mut best) = (x, f(x));
        for k in 0..=SAMPLES {
            let xp = x - w + step * k as Real;
            let v = f(xp);
            if v < best {
                (best_x, best) = (xp, v);
            }
        }
        // Golden-section refinement in the bracketing cell.
        let (mut a, mut b) = (best_x - step, best_x + step);
        let g = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..80 {
            let c = b - g * (b - a);
            let d = a + g * (b - a);
            if f(c) < f(d) {
                b = d;
            } else {
                a = c;
            }
        }
        best.min(f((a + b) / 2.0))
    }

    /// The mesh, its centerline and the exact surface.
    pub fn generate(&self) -> Result<GeneratedVessel, SpecError> {
        self.validate()?;
        let n = rings_for_budget(self.max_triangles, self.segments);
        let axis = |x: Real| Vec3::new(x, 0.0, self.axis_z);
        let xs: Vec<Real> = (0..n)
            .map(|i| self.length * i as Real / (n - 1) as Real)
            .collect();
        let rings: Vec<Ring> = xs
            .iter()
            .map(|&x| Ring {
                centre: axis(x),
                tangent: Vec3::x(),
                radius: self.profile(x),
            })
            .collect();
        // Centerline radii are inscribed-sphere radii (distance from the axis to the wall), not
        // the profile radius: they differ by up to ~1/√(1 + r'²) on the flanks.
        let points: Vec<Vec3> = xs.iter().map(|&x| axis(x)).collect();
        let radii: Vec<Real> = points.iter().map(|p| self.signed_distance(p)).collect();
        let dx = self.length / (n - 1) as Real;
        // Chord error of the profile between rings: max|r''|·Δx²/8.
        let r2 = self.radius * self.severity / 2.0 * (TAU / self.stenosis_length).powi(2);
        Ok(GeneratedVessel {
            mesh: sweep(&rings, self.segments),
            centerline: CenterlineGraph::from_branches(vec![Branch::new(points, radii)]),
            surface: IdealSurface::Stenosis(*self),
            sagitta: ring_sagitta(self.radius, self.segments) + r2 * dx * dx / 8.0,
            openings: vec![axis(0.0), axis(self.length)],
        })
    }
}
