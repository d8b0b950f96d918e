//! Hydrodynamic drag: the hybrid Newton + Stokes law of eq. 9 and Section III-G ([`DragLaw`]),
//! with the vessel's wall effect, nominal or from the local lumen radius ([`Drag`]), and the
//! Haberman–Sayre factor it uses ([`haberman_sayre`]).

mod law;
mod wall_factor;

pub use law::{Drag, DragLaw};
pub use wall_factor::{LAMBDA_MAX, haberman_sayre};
