//! The dataset: one row per step in the paper's 12 columns (Section V-E), plus opt-in extras.

use std::io::{self, Write};

use crate::sim::StepOutcome;

/// The paper's 12 columns, in order.
pub const PAPER_COLUMNS: &str = "t,x,y,z,v_x,v_y,v_z,v_fluid,grad_bx,grad_by,grad_bz,reward";

/// The columns `--extended` appends after the 12 (forces in N, lengths in m).
///
/// With them every row's reward can be recomputed from that row and the one before (for the
/// first row, from `d_target_prev_m`): reward = w_p (d_prev − d_target_m) − w_c f_contact_n
/// (+ bonus when d_target_m < target radius).
pub const EXTENDED_COLUMNS: &str = "f_contact_n,f_electrostatic_n,f_drag_n,f_magnetic_n,gap_m,d_target_m,d_target_prev_m,substeps,terminated,truncated";

/// The columns appended after [`EXTENDED_COLUMNS`] when the spec has obstacles: the norm of
/// the robot–obstacle force \[N\] and the surface gap to the nearest obstacle \[m\] (negative:
/// indentation; empty-window runs write `NaN`).
pub const OBSTACLE_EXTENDED_COLUMNS: &str = "f_obstacle_n,nearest_obstacle_m";

/// Rows are collected in a buffer of about this many bytes before they are written.
const CHUNK: usize = 1 << 20;

/// Receives one record per step (observers: dataset writers, plots, the GUI).
pub trait RecordSink {
    /// Called after every committed step.
    fn record(&mut self, out: &StepOutcome) -> io::Result<()>;
}

/// No observer.
impl RecordSink for () {
    #[inline]
    fn record(&mut self, _out: &StepOutcome) -> io::Result<()> {
        Ok(())
    }
}

/// Writes `dataset.csv` rows. Every float is printed in the shortest form that parses back to
/// the same f64 (zmij), so the file is exact and byte-reproducible.
pub struct DatasetWriter<W: Write> {
    out: W,
    extended: bool,
    obstacles: bool,
    line: Vec<u8>,
    fmt: zmij::Buffer,
    /// The gradient columns of the last row (bits) and their text: actions are held for many
    /// steps, so they are formatted only when they change.
    gradient_bits: [u64; 3],
    gradient_text: Vec<u8>,
}

impl<W: Write> DatasetWriter<W> {
    /// Writes the header; `extended` adds [`EXTENDED_COLUMNS`].
    pub fn new(out: W, extended: bool) -> io::Result<Self> {
        Self::with_obstacles(out, extended, false)
    }

    /// Like [`DatasetWriter::new`]; with `extended` and `obstacles` the
    /// [`OBSTACLE_EXTENDED_COLUMNS`] follow the extended ones.
    pub fn with_obstacles(mut out: W, extended: bool, obstacles: bool) -> io::Result<Self> {
        let obstacles = extended && obstacles;
        out.write_all(PAPER_COLUMNS.as_bytes())?;
        if extended {
            out.write_all(b",")?;
            out.write_all(EXTENDED_COLUMNS.as_bytes())?;
        }
        if obstacles {
            out.write_all(b",")?;
            out.write_all(OBSTACLE_EXTENDED_COLUMNS.as_bytes())?;
        }
        out.write_all(b"\n")?;
        Ok(Self {
            out,
            extended,
            obstacles,
            line: Vec::with_capacity(CHUNK + 4096),
            fmt: zmij::Buffer::new(),
            gradient_bits: [u64::MAX; 3],
            gradient_text: Vec::with_capacity(96),
        })
    }

    #[inline]
    fn num(&mut self, v: f64) {
        if v.is_finite() {
            self.line
                .extend_from_slice(self.fmt.format_finite(v).as_bytes());
        } else {
            self.line.extend_from_slice(b"NaN");
        }
        self.line.push(b',');
    }

    /// Flushes the buffered rows and gives the writer back (e.g. to commit an
    /// [`crate::mdp::AtomicFile`]).
    pub fn into_inner(mut self) -> io::Result<W> {
        self.out.write_all(&self.line)?;
        self.line.clear();
        Ok(self.out)
    }
}

impl<W: Write> RecordSink for DatasetWriter<W> {
    fn record(&mut self, o: &StepOutcome) -> io::Result<()> {
        let p = o.position;
        let v = o.velocity;
        let g = o.gradient;
        for x in [
            o.t,
            p.x,
            p.y,
            p.z,
            v.x,
            v.y,
            v.z,
            o.forces.fluid_velocity.norm(),
        ] {
            self.num(x);
        }
        let bits = [g.x.to_bits(), g.y.to_bits(), g.z.to_bits()];
        if bits != self.gradient_bits {
            let start = self.line.len();
            for x in [g.x, g.y, g.z] {
                self.num(x);
            }
            self.gradient_text.clear();
            self.gradient_text.extend_from_slice(&self.line[start..]);
            self.gradient_bits = bits;
        } else {
            self.line.extend_from_slice(&self.gradient_text);
        }
        self.num(o.reward);
        if self.extended {
            let f = &o.forces;
            for x in [
                f.contact.norm(),
                f.electrostatic.norm(),
                f.drag.norm(),
                f.magnetic.norm(),
                f.gap,
                o.d_target,
                o.d_target_prev,
            ] {
                self.num(x);
            }
            let s = o.substeps.to_string();
            self.line.extend_from_slice(s.as_bytes());
            self.line.push(b',');
            self.line.push(if o.terminated { b'1' } else { b'0' });
            self.line.push(b',');
            self.line.push(if o.truncated { b'1' } else { b'0' });
            self.line.push(b',');
        }
        if self.obstacles {
            self.num(o.forces.obstacle.norm());
            self.num(o.nearest_obstacle);
        }
        // Replace the trailing comma by the newline.
        if let Some(last) = self.line.last_mut() {
            *last = b'\n';
        }
        if self.line.len() >= CHUNK {
            self.out.write_all(&self.line)?;
            self.line.clear();
        }
        Ok(())
    }
}
