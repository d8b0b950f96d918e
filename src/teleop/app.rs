//! The eframe window (feature `teleop`): the five components of Section V-B around a
//! [`TeleopState`] and a [`Runner`].

use std::sync::Arc;
use std::time::{Duration, Instant};

use eframe::egui;

use crate::math::{Real, Vec3};
use crate::model::Model;
use crate::teleop::draw;
use crate::teleop::history::History;
use crate::teleop::scene::{OrbitCamera, anatomy_bounds, anatomy_wireframe};
use crate::teleop::{HeldKeys, Runner, Session, Status, TeleopState};

/// Height of the plot row (B, C, E) \[px\].
const PLOTS_HEIGHT: f32 = 260.0;

/// How the window runs.
#[derive(Clone, Debug, Default)]
pub struct WindowOptions {
    /// Close the window after this many seconds of wall time (scripted screenshots and
    /// performance measurements); `None`: run until closed.
    pub quit_after: Option<Duration>,
}

/// What the window measured, returned when it closes (component D's performance line).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WindowReport {
    /// Frames drawn.
    pub frames: u64,
    /// Mean frames per second over the window's life \[1/s\].
    pub fps: Real,
    /// The simulation thread's status at the end (achieved real-time factor, capacity, …).
    pub status: Status,
    /// Steps recorded in the last episode.
    pub steps: u64,
}

struct TeleopApp {
    state: TeleopState,
    runner: Runner,
    history: History,
    status: Status,
    camera: OrbitCamera,
    wireframe: Vec<[Vec3; 2]>,
    follow: bool,
    started: Instant,
    frames: u64,
    fps: Real,
    fps_clock: (Instant, u64),
    options: WindowOptions,
    report: Arc<std::sync::Mutex<WindowReport>>,
}

impl TeleopApp {
    fn held_keys(ctx: &egui::Context) -> HeldKeys {
        // Keys typed into a focused widget (e.g. a slider) are the widget's.
        if ctx.memory(|m| m.focused().is_some()) {
            return HeldKeys::default();
        }
        ctx.input(|i| HeldKeys {
            left: i.key_down(egui::Key::ArrowLeft),
            right: i.key_down(egui::Key::ArrowRight),
            up: i.key_down(egui::Key::ArrowUp),
            down: i.key_down(egui::Key::ArrowDown),
            w: i.key_down(egui::Key::W),
            s: i.key_down(egui::Key::S),
        })
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        if ctx.memory(|m| m.focused().is_some()) {
            return;
        }
        let (space, p, r, l) = ctx.input(|i| {
            (
                i.key_pressed(egui::Key::Space),
                i.key_pressed(egui::Key::P),
                i.key_pressed(egui::Key::R),
                i.key_pressed(egui::Key::L),
            )
        });
        if space {
            self.state.zero();
        }
        if p {
            self.state.toggle_pause();
        }
        if r {
            self.state.reset();
        }
        if l {
            self.state.toggle_levitation();
        }
    }

    fn exchange(&mut self) {
        let requests = self.state.take_requests();
        self.runner.send(self.state.controls(), requests);
        let (snaps, status) = self.runner.receive();
        for s in snaps {
            self.history.push(s);
        }
        if status.episode != self.history.episode {
            self.history = History {
                episode: status.episode,
                ..History::default()
            };
        }
        self.status = status;
    }

    fn count_frame(&mut self) {
        self.frames += 1;
        let (t0, n0) = self.fps_clock;
        let span = t0.elapsed().as_secs_f64();
        if span >= 1.0 {
            self.fps = (self.frames - n0) as Real / span;
            self.fps_clock = (Instant::now(), self.frames);
        }
        if let Ok(mut r) = self.report.lock() {
            r.frames = self.frames;
            r.fps = self.frames as Real / self.started.elapsed().as_secs_f64().max(1e-9);
            r.status = self.status.clone();
            r.steps = self.status.steps;
        }
    }
}

impl eframe::App for TeleopApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        self.shortcuts(&ctx);
        self.state.frame(Self::held_keys(&ctx));
        self.exchange();

        egui::Panel::top("status").show(ui, |ui| {
            draw::status_line(ui, &self.state, &self.status, self.fps);
        });
        egui::Panel::right("utilities")
            .resizable(false)
            .default_size(250.0)
            .show(ui, |ui| {
                draw::utilities(ui, &mut self.state, &self.status, &mut self.follow);
            });
        egui::Panel::bottom("plots")
            .resizable(false)
            .exact_size(PLOTS_HEIGHT)
            .show(ui, |ui| {
                draw::plots(ui, &self.state, &self.history);
            });
        egui::CentralPanel::default_margins().show(ui, |ui| {
            ui.heading("A. 3D navigation workspace");
            if self.follow {
                self.camera.focus = self.status.position;
            }
            draw::workspace(
                ui,
                &mut self.camera,
                &self.wireframe,
                &self.history.trajectory,
                &self.status,
            );
        });

        self.count_frame();
        if let Some(limit) = self.options.quit_after
            && self.started.elapsed() >= limit
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        ctx.request_repaint();
    }
}

/// Opens the panel over `model` and blocks until the window is closed. Every simulated step
/// is recorded; "Export" writes run folders under `state.out_dir`.
pub fn run_window(
    model: Arc<Model>,
    session: Session,
    state: TeleopState,
    options: WindowOptions,
) -> Result<WindowReport, String> {
    let (lo, hi) = anatomy_bounds(model.anatomy());
    // Stretch the cross-section so a 3 mm × 0.5 m tube reads as a tube (display only).
    let extent = hi - lo;
    let thin = extent.y.max(extent.z).max(1e-9);
    let stretch = (0.15 * extent.x / thin).clamp(1.0, 40.0);
    let camera = OrbitCamera::framing(lo, hi, stretch);
    let runner = Runner::spawn(session, state.controls())
        .map_err(|e| format!("cannot start the simulation thread: {e}"))?;
    let report = Arc::new(std::sync::Mutex::new(WindowReport::default()));
    let app = TeleopApp {
        state,
        runner,
        history: History::default(),
        status: Status::default(),
        camera,
        wireframe: anatomy_wireframe(model.anatomy()),
        follow: false,
        started: Instant::now(),
        frames: 0,
        fps: 0.0,
        fps_clock: (Instant::now(), 0),
        options,
        report: report.clone(),
    };
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("endonav teleop")
            .with_inner_size([1280.0, 820.0]),
        ..Default::default()
    };
    eframe::run_native(
        "endonav teleop",
        native,
        Box::new(move |_cc| Ok(Box::new(app))),
    )
    .map_err(|e| format!("cannot open the window: {e}"))?;
    let r = report.lock().map(|r| r.clone()).unwrap_or_default();
    Ok(r)
}
