//! Robot–obstacle contact: Hertz between the robot and the obstacle's equivalent sphere.
//!
//! F = K d^{3/2} (eq. 21) along the line of centres, K = (4/3) E* √R_eff (eq. 22), with
//! 1/E* = (1 − ν_r²)/E_r + (1 − ν_o²)/E_o (eq. 23) and 1/R_eff = 1/r_robot + 1/r_obstacle;
//! d = r_robot + r_obstacle − |c_o − c_r| \[m\]. Elastic (no hysteresis): a red cell recovers
//! its shape in ~0.1 s (Hochmuth 1979), and its dissipation is the viscous drag of the flow.
//! The force on the robot is −F n, on the obstacle +F n (n from robot to obstacle).

use crate::forces::ContactLaw;
use crate::math::{MIN_VAL, Real, Vec3};

/// The robot–obstacle Hertz law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObstacleContactLaw {
    /// Hertz stiffness K \[N/m^{3/2}\].
    pub stiffness: Real,
    /// Contact radius of the obstacle (its equivalent sphere) \[m\].
    pub obstacle_radius: Real,
    /// Robot radius \[m\].
    pub robot_radius: Real,
}

impl ObstacleContactLaw {
    /// From both moduli \[Pa\], Poisson ratios \[-\] and radii \[m\].
    ///
    /// ```
    /// use endonav::forces::ObstacleContactLaw;
    /// // Robot E = 1 MPa, ν = 0.45; cell E = 26 kPa, ν = 0.5 → E* = 3.373e4 Pa;
    /// // R_eff = 250·3.02/253.02 µm = 2.984 µm; K = 4/3·E*·√R_eff = 77.7 N/m^1.5.
    /// let law = ObstacleContactLaw::new(1e6, 0.45, 250e-6, 26e3, 0.5, 3.02e-6);
    /// assert!((law.stiffness - 77.7).abs() < 0.1, "{}", law.stiffness);
    /// ```
    pub fn new(
        e_robot: Real,
        nu_robot: Real,
        r_robot: Real,
        e_obstacle: Real,
        nu_obstacle: Real,
        r_obstacle: Real,
    ) -> Self {
        let e_star = ContactLaw::effective_modulus(e_robot, nu_robot, e_obstacle, nu_obstacle);
        let r_eff = 1.0 / (1.0 / r_robot + 1.0 / r_obstacle);
        Self {
            stiffness: 4.0 / 3.0 * e_star * r_eff.sqrt(),
            obstacle_radius: r_obstacle,
            robot_radius: r_robot,
        }
    }

    /// Contact distance r_robot + r_obstacle \[m\].
    #[inline]
    pub fn reach(&self) -> Real {
        self.robot_radius + self.obstacle_radius
    }

    /// Force on the robot \[N\] from an obstacle centred at `c` when the robot is at `p`.
    #[inline]
    pub fn force_on_robot(&self, p: &Vec3, c: &Vec3) -> Vec3 {
        let r = c - p;
        let dist = r.norm();
        let d = self.reach() - dist;
        if d <= 0.0 || dist < MIN_VAL {
            return Vec3::zeros();
        }
        -r * (self.stiffness * d * d.sqrt() / dist)
    }
}

/// An obstacle near the robot, frozen in velocity for one logged step: its centre moves as
/// `position + velocity (t − t0)` during the step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NearObstacle {
    /// Index of the obstacle.
    pub id: u32,
    /// Centre at the start of the step \[m\].
    pub position: Vec3,
    /// Velocity over the step \[m/s\].
    pub velocity: Vec3,
}

impl ObstacleContactLaw {
    /// Sum of the forces of the obstacles `near` on the robot at `p` \[N\], `dt_in` \[s\]
    /// into the step (their centres moved on at their frozen velocities).
    #[inline]
    pub fn force(&self, near: &[NearObstacle], p: &Vec3, dt_in: Real) -> Vec3 {
        let mut f = Vec3::zeros();
        for o in near {
            f += self.force_on_robot(p, &(o.position + o.velocity * dt_in));
        }
        f
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_pushes_the_robot_away_from_the_obstacle() {
        let law = ObstacleContactLaw::new(1e6, 0.45, 250e-6, 26e3, 0.5, 3e-6);
        // Obstacle 1 µm into the robot's +x side: force along −x of K·(1e-6)^1.5.
        let f = law.force_on_robot(&Vec3::zeros(), &Vec3::new(252e-6, 0.0, 0.0));
        let expect = law.stiffness * 1e-9;
        assert!((f.x + expect).abs() < 1e-12 * expect.max(1.0), "{f:?}");
        assert!(f.y.abs() < 1e-30 && f.z.abs() < 1e-30);
        assert_eq!(
            law.force_on_robot(&Vec3::zeros(), &Vec3::new(254e-6, 0.0, 0.0)),
            Vec3::zeros()
        );
    }
}
