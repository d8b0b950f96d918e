//! The coil modes: from an action to coil currents, and from currents to the field at the
//! robot (`[actuation] mode = "currents" | "field"`, docs/coils.md).

use crate::actuation::{Action, CoilSystem, Currents, Field, solve_currents};
use crate::math::{Real, Vec3};

/// How an action drives the coils.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DriveMode {
    /// The action is the coil currents \[A\] ([`Action::Currents`]), clamped to the limits.
    Currents,
    /// The action is the paper's gradient command: the currents are solved for it
    /// ([`solve_currents`]) with the target field.
    Field,
}

/// A coil system placed around the anatomy, driven in one of the coil modes.
#[derive(Clone, Debug, PartialEq)]
pub struct CoilDrive {
    /// The coils.
    pub system: CoilSystem,
    /// The mode.
    pub mode: DriveMode,
    /// Where the anatomy's origin is in the coil system's frame \[m\].
    pub origin: Vec3,
    /// The magnitude of the field the `field` mode makes at the robot \[T\] (> 0).
    pub field: Real,
    /// Its direction (unit), or `None`: along the commanded gradient (+z while it is zero).
    pub field_direction: Option<Vec3>,
    /// The levitation gradient added to every commanded gradient \[T/m\] (zero when off).
    pub levitation: Vec3,
}

impl CoilDrive {
    /// The field \[T\] and gradient \[T/m\] at the anatomy point `p` \[m\] with `currents`.
    #[inline]
    pub fn field_at(&self, p: &Vec3, currents: &Currents) -> Field {
        self.system.field(&(p + self.origin), currents.as_slice())
    }

    /// Each coil's field per ampere at the anatomy point `p` \[m\].
    pub fn unit_fields(&self, p: &Vec3) -> Vec<Field> {
        self.system.unit_fields(&(p + self.origin))
    }

    /// The currents for `action` with the robot at `p` \[m\] (within the limits) and their
    /// field there, or what is wrong with the action.
    /// `unit`: the coils' fields per ampere at `p` if already evaluated there.
    pub fn drive(
        &self,
        action: &Action,
        p: &Vec3,
        unit: Option<&[Field]>,
    ) -> Result<(Currents, Field), String> {
        let owned;
        let unit = match unit {
            Some(u) => u,
            None => {
                owned = self.unit_fields(p);
                &owned
            }
        };
        let c = match (self.mode, action) {
            (DriveMode::Field, Action::Currents(_)) | (DriveMode::Currents, _) => {
                self.currents_for(action, p)?
            }
            (DriveMode::Field, _) => {
                let (b, g) = self.target(action)?;
                solve_currents(&self.system, unit, &b, &g)
            }
        };
        Ok((c, CoilSystem::combine(unit, c.as_slice())))
    }

    /// The gradient command of a gradient action \[T/m\] (levitation added if commanded).
    fn command(&self, action: &Action) -> Vec3 {
        match action {
            Action::Commanded(g) | Action::Directed { gradient: g, .. } => g + self.levitation,
            a => a.gradient(),
        }
    }

    /// The `field` mode's target for a gradient action: the field B \[T\] and the gradient
    /// along it \[T/m\] (the action's direction if it has a non-zero one), or what is wrong
    /// with the direction.
    fn target(&self, action: &Action) -> Result<(Vec3, Vec3), String> {
        let g = self.command(action);
        let dir = match action {
            Action::Directed { direction: d, .. } => {
                if !d.iter().all(|x| x.is_finite()) {
                    return Err(format!("non-finite field direction {:?}", d.as_slice()));
                }
                let n = d.norm();
                if n > 0.0 {
                    d / n
                } else {
                    self.field_direction_for(&g)
                }
            }
            _ => self.field_direction_for(&g),
        };
        Ok((dir * self.field, g))
    }

    /// The currents for `action` with the robot at `p` \[m\] (within the limits), or what is
    /// wrong with the action.
    pub fn currents_for(&self, action: &Action, p: &Vec3) -> Result<Currents, String> {
        let n = self.system.len();
        match (self.mode, action) {
            (_, Action::Currents(c)) => {
                if c.len() != n {
                    return Err(format!(
                        "the action has {} currents, the coil system {n} coils",
                        c.len()
                    ));
                }
                let mut c = *c;
                self.system.limit(c.as_mut_slice());
                Ok(c)
            }
            (DriveMode::Currents, _) => Err(format!(
                "mode \"currents\" takes {n} coil currents as the action, not a gradient"
            )),
            (DriveMode::Field, a) => {
                let (b, g) = self.target(a)?;
                Ok(self.currents_for_target(p, &b, &g))
            }
        }
    }

    /// The direction of the `field` mode's field for the gradient command `g` \[T/m\].
    pub fn field_direction_for(&self, g: &Vec3) -> Vec3 {
        match self.field_direction {
            Some(d) => d,
            None if g.norm() > 0.0 => g.normalize(),
            None => Vec3::z(),
        }
    }

    /// The currents that make the field `b` \[T\] and gradient along it `g` \[T/m\] at `p` \[m\],
    /// within the limits ([`solve_currents`]).
    pub fn currents_for_target(&self, p: &Vec3, b: &Vec3, g: &Vec3) -> Currents {
        solve_currents(&self.system, &self.unit_fields(p), b, g)
    }

    /// The power of `currents` \[W\].
    pub fn power(&self, currents: &Currents) -> Real {
        self.system.power(currents.as_slice())
    }
}
