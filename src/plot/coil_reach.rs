//! The figure of a coil system's reach: the largest |(b̂·∇)B| and |B| within its limits over
//! the workspace's mid-plane z = 0 (`endonav coils info --figure FILE`).

use plotters::prelude::*;

use super::output::{Drawing, render};
use super::style::{FONT, LABEL_SIZE, TITLE_SIZE};
use super::{Format, PlotError};
use crate::actuation::{CoilSystem, max_gradient_at};
use crate::math::{Real, Vec3};

/// Grid points per side of the plane.
const GRID: usize = 21;
/// Directions per sphere of the reach search at each point.
const DIRECTIONS: usize = 12;
/// Figure size \[px\].
const SIZE: (u32, u32) = (1200, 560);

/// The largest |B| \[T\] at a point whose coils' fields per ampere are `unit`: the best corner
/// of the current box (|B| is convex in the currents), scaled into the power limit.
fn max_field(system: &CoilSystem, p: &Vec3) -> Real {
    let unit = system.unit_fields(p);
    let n = unit.len();
    let mut currents = vec![0.0; n];
    let mut best: Real = 0.0;
    for signs in 0..(1u32 << n) {
        for (k, i) in currents.iter_mut().enumerate() {
            let limit = system.coils[k].max_current;
            *i = if signs >> k & 1 == 1 { limit } else { -limit };
        }
        system.limit_power(&mut currents);
        best = best.max(CoilSystem::combine(&unit, &currents).b.norm());
    }
    best
}

/// A blue → yellow colour for `t` ∈ \[0, 1\].
fn colour(t: Real) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let mix = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    RGBColor(mix(40.0, 250.0), mix(30.0, 220.0), mix(120.0, 40.0))
}

/// Draws the two maps of `system` (workspace edge `half` × 2 \[m\]) on `root`.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    system: &CoilSystem,
    name: &str,
    half: Real,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let root = root.titled(
        &format!("coil system {name}: largest reach within the limits, plane z = 0"),
        (FONT, TITLE_SIZE),
    )?;
    let step = 2.0 * half / (GRID - 1) as Real;
    let at = |i: usize| -half + i as Real * step;
    let mut grad = vec![0.0; GRID * GRID];
    let mut field = vec![0.0; GRID * GRID];
    for j in 0..GRID {
        for i in 0..GRID {
            let p = Vec3::new(at(i), at(j), 0.0);
            grad[j * GRID + i] = max_gradient_at(system, &p, DIRECTIONS).gradient;
            field[j * GRID + i] = max_field(system, &p);
        }
    }
    let panels = root.split_evenly((1, 2));
    for (area, (values, label)) in panels.iter().zip([
        (&grad, "largest |(b·grad) B| along the field [T/m]"),
        (&field, "largest |B| [T]"),
    ]) {
        let (lo, hi) = values
            .iter()
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let mut chart = ChartBuilder::on(area)
            .caption(format!("{label}: {lo:.3} to {hi:.3}"), (FONT, LABEL_SIZE))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(48)
            .build_cartesian_2d(
                -half - 0.5 * step..half + 0.5 * step,
                -half - 0.5 * step..half + 0.5 * step,
            )?;
        chart
            .configure_mesh()
            .x_desc("x [m]")
            .y_desc("y [m]")
            .label_style((FONT, 14))
            .draw()?;
        let span = (hi - lo).max(Real::MIN_POSITIVE);
        chart.draw_series((0..GRID * GRID).map(|k| {
            let (x, y) = (at(k % GRID), at(k / GRID));
            Rectangle::new(
                [
                    (x - 0.5 * step, y - 0.5 * step),
                    (x + 0.5 * step, y + 0.5 * step),
                ],
                colour((values[k] - lo) / span).filled(),
            )
        }))?;
    }
    Ok(())
}

/// The reach figure of a coil system over the square of half-width `half` \[m\].
struct Reach<'a> {
    system: &'a CoilSystem,
    name: &'a str,
    half: Real,
}

impl Drawing for Reach<'_> {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw_on<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), PlotError>
    where
        DB::ErrorType: 'static,
    {
        draw(root, self.system, self.name, self.half)
    }
}

/// Renders the reach figure of `system` (called `name`) over its workspace (0.2 m when it
/// has none) as PNG or SVG bytes.
pub fn coil_reach_figure(
    system: &CoilSystem,
    name: &str,
    format: Format,
) -> Result<Vec<u8>, PlotError> {
    let half = system.workspace.map_or(0.1, |w| 0.5 * w.x.min(w.y));
    render(&Reach { system, name, half }, format)
}
