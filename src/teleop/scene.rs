//! What the 3D workspace draws, without any GUI type: the vessel as line segments, the
//! obstacles, and an orbit camera that projects world points to the screen.

use crate::geometry::Anatomy;
use crate::math::{Real, Vec3};
use crate::sim::Simulation;

/// A sphere to draw: centre \[m\] and radius \[m\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre \[m\].
    pub centre: Vec3,
    /// Radius \[m\].
    pub radius: Real,
}

/// Line segments (world coordinates \[m\]) outlining the vessel wall.
///
/// The analytic cylinder is drawn as rings and longitudinal lines, a mesh as the wireframe of
/// (at most about 4000 of) its triangles.
pub fn anatomy_wireframe(anatomy: &Anatomy) -> Vec<[Vec3; 2]> {
    match anatomy {
        Anatomy::Cylinder { tube, .. } => {
            const RINGS: usize = 26;
            const AROUND: usize = 24;
            const LINES: usize = 8;
            let point = |s: Real, phi: Real| {
                tube.axis_point(s) + Vec3::new(0.0, phi.cos(), phi.sin()) * tube.radius
            };
            let tau = std::f64::consts::TAU;
            let mut segs = Vec::with_capacity(RINGS * AROUND + LINES);
            for i in 0..RINGS {
                let s = tube.length * i as Real / (RINGS - 1) as Real;
                for j in 0..AROUND {
                    let a = tau * j as Real / AROUND as Real;
                    let b = tau * (j + 1) as Real / AROUND as Real;
                    segs.push([point(s, a), point(s, b)]);
                }
            }
            for j in 0..LINES {
                let a = tau * j as Real / LINES as Real;
                segs.push([point(0.0, a), point(tube.length, a)]);
            }
            segs
        }
        Anatomy::Mesh { mesh, .. } => {
            // Every edge of every k-th triangle: at most ~4000 triangles drawn.
            let (vertices, triangles) = mesh.surface();
            let step = (triangles.len() / 4000).max(1);
            let mut segs = Vec::with_capacity(3 * triangles.len() / step + 3);
            for t in triangles.iter().step_by(step) {
                let [a, b, c] = t.map(|i| vertices[i as usize]);
                segs.push([a, b]);
                segs.push([b, c]);
                segs.push([c, a]);
            }
            segs
        }
    }
}

/// The axis-aligned bounds of the vessel \[m\]: (min, max).
pub fn anatomy_bounds(anatomy: &Anatomy) -> (Vec3, Vec3) {
    let segs = anatomy_wireframe(anatomy);
    let mut lo = Vec3::repeat(Real::INFINITY);
    let mut hi = Vec3::repeat(Real::NEG_INFINITY);
    for p in segs.iter().flatten() {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    if segs.is_empty() {
        (Vec3::zeros(), Vec3::zeros())
    } else {
        (lo, hi)
    }
}

/// The red-blood-cell obstacles to draw in red: each body's centre and equivalent radius.
pub fn obstacle_spheres(sim: &Simulation) -> Vec<Sphere> {
    sim.obstacles()
        .iter()
        .map(|o| Sphere {
            centre: o.position,
            radius: o.radius,
        })
        .collect()
}

/// An orbit camera around a focus point, with a display-only stretch of the directions across
/// a long thin vessel (the paper's tube is 0.5 m long and 3 mm wide).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at \[m\].
    pub focus: Vec3,
    /// Azimuth around +z \[rad\].
    pub yaw: Real,
    /// Elevation above the x–y plane \[rad\], within ±1.5.
    pub pitch: Real,
    /// Eye distance from the focus \[m\].
    pub distance: Real,
    /// Vertical field of view \[rad\].
    pub fov: Real,
    /// Display stretch of y and z about `focus` \[-\] (1 = true proportions).
    pub stretch: Real,
}

impl OrbitCamera {
    /// A camera that frames the box `(lo, hi)` \[m\] from above the side.
    pub fn framing(lo: Vec3, hi: Vec3, stretch: Real) -> Self {
        let focus = (lo + hi) / 2.0;
        let extent = (hi - lo).component_mul(&Vec3::new(1.0, stretch, stretch));
        Self {
            focus,
            yaw: -1.2,
            pitch: 0.45,
            distance: 0.9 * extent.norm().max(1e-3),
            fov: 0.8,
            stretch,
        }
    }

    /// Turns the camera by a mouse drag (radians).
    pub fn orbit(&mut self, d_yaw: Real, d_pitch: Real) {
        self.yaw += d_yaw;
        self.pitch = (self.pitch + d_pitch).clamp(-1.5, 1.5);
    }

    /// Zooms by a factor (< 1: closer).
    pub fn zoom(&mut self, factor: Real) {
        if factor.is_finite() && factor > 0.0 {
            self.distance = (self.distance * factor).clamp(1e-4, 10.0);
        }
    }

    fn stretched(&self, p: &Vec3) -> Vec3 {
        let d = p - self.focus;
        self.focus + Vec3::new(d.x, d.y * self.stretch, d.z * self.stretch)
    }

    /// Eye position \[m\].
    pub fn eye(&self) -> Vec3 {
        let (cp, sp) = (self.pitch.cos(), self.pitch.sin());
        self.focus + Vec3::new(cp * self.yaw.cos(), cp * self.yaw.sin(), sp) * self.distance
    }

    /// Projects a world point into a `width` × `height` screen (pixels, y down); `None`
    /// behind the eye. Also returns the pixels per metre at that depth.
    pub fn project(&self, p: &Vec3, width: Real, height: Real) -> Option<(Real, Real, Real)> {
        let eye = self.eye();
        let forward = (self.focus - eye).normalize();
        let right = forward.cross(&Vec3::z());
        let right = if right.norm() < 1e-9 {
            Vec3::y()
        } else {
            right.normalize()
        };
        let up = right.cross(&forward);
        let q = self.stretched(p) - eye;
        let depth = q.dot(&forward);
        if depth < 1e-6 {
            return None;
        }
        let f = 0.5 * height / (0.5 * self.fov).tan();
        Some((
            0.5 * width + f * q.dot(&right) / depth,
            0.5 * height - f * q.dot(&up) / depth,
            f / depth,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;
    use crate::spec::Spec;

    #[test]
    fn cylinder_wireframe_lies_on_the_wall() {
        // Every vertex is on the analytic wall: distance to the axis (y = 0, z = 1.5 mm) is
        // the radius 1.5 mm (Table I: D = 3 mm).
        let m = Model::compile(&Spec::default()).unwrap();
        let segs = anatomy_wireframe(m.anatomy());
        assert!(!segs.is_empty());
        for p in segs.iter().flatten() {
            let r = (p.y.powi(2) + (p.z - 1.5e-3).powi(2)).sqrt();
            assert!((r - 1.5e-3).abs() < 1e-12, "{r}");
        }
        let (lo, hi) = anatomy_bounds(m.anatomy());
        assert!((hi.x - lo.x - 0.5).abs() < 1e-12);
    }

    #[test]
    fn focus_projects_to_the_screen_centre() {
        // The camera looks at its focus: it lands at (w/2, h/2) by construction.
        let cam = OrbitCamera::framing(Vec3::zeros(), Vec3::new(0.5, 0.003, 0.003), 20.0);
        let (x, y, _) = cam.project(&cam.focus, 800.0, 600.0).unwrap();
        assert!((x - 400.0).abs() < 1e-9 && (y - 300.0).abs() < 1e-9);
        // A point behind the eye is not drawn.
        let behind = cam.eye() + (cam.eye() - cam.focus);
        assert!(cam.project(&behind, 800.0, 600.0).is_none());
    }
}
