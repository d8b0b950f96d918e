//! Drive the robot upstream against the paper's pulsatile flow and check that it got there.

use endonav::control::Controller;
use endonav::task::Scenario;
use endonav::{Simulation, Spec};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let preset = Scenario::find("upstream").ok_or("no upstream preset")?;
    let spec = Spec::from_toml_layers(&[("upstream", preset.toml)])?;
    let mut sim = Simulation::new(&spec)?;
    let mut controller = endonav::control::Scripted::from_spec(&spec.controller);
    let mut obs = sim.reset(0);
    let x0 = obs.position.x;
    while !sim.done() {
        let action = controller.act(&obs);
        sim.step(action)?;
        obs = sim.observation();
    }
    let x1 = sim.data().position.x;
    println!("x: {x0:.4} m -> {x1:.4} m in {:.2} s", sim.data().t);
    assert!(x1 < x0 - 0.1, "the robot should have moved upstream");
    Ok(())
}
