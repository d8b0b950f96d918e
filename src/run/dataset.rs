//! The dataset: one row per step in the paper's 12 columns (Section V-E), plus opt-in extras.

use std::io::{self, Write};

use crate::forces::Law;
use crate::math::Vec3;
use crate::run::Observer;
use crate::sim::{Simulation, StepOutcome};

/// The paper's 12 columns, in order.
pub const PAPER_COLUMNS: &str = "t,x,y,z,v_x,v_y,v_z,v_fluid,grad_bx,grad_by,grad_bz,reward";

/// The columns `--extended` appends after the 12 (forces in N, lengths in m).
///
/// With them every row's reward can be recomputed from that row and the one before (for the
/// first row, from `d_target_prev_m`): reward = w_p (d_prev − d_target_m) − w_c f_contact_n
/// (+ bonus when d_target_m < target radius), with `f_contact_max_n` in place of
/// `f_contact_n` when `reward.contact_force = "step_max"`. `f_contact_max_n` is the largest
/// ‖F_c‖ at the ends of the step's sub-steps \[N\], `contact_impulse_ns` ∫‖F_c‖ dt over the
/// step \[N·s\], `omega_*` the robot's angular velocity \[rad/s\] (zero unless the friction is
/// on).
pub const EXTENDED_COLUMNS: &str = "f_contact_n,f_electrostatic_n,f_drag_n,f_magnetic_n,gap_m,d_target_m,d_target_prev_m,substeps,terminated,truncated,f_contact_max_n,contact_impulse_ns,omega_x,omega_y,omega_z";

/// The column appended after [`EXTENDED_COLUMNS`] when the spec sets `task.control_dt`: 1 on
/// the first physics step of each decision (where the controller chose the action held
/// through the decision), 0 on the others.
pub const DECISION_COLUMN: &str = "decision";

/// The columns appended after [`EXTENDED_COLUMNS`] (and [`DECISION_COLUMN`]) when the spec has obstacles: the norm of
/// the robot–obstacle force \[N\] and the surface gap to the nearest obstacle \[m\] (negative:
/// indentation; empty-window runs write `NaN`).
pub const OBSTACLE_EXTENDED_COLUMNS: &str = "f_obstacle_n,nearest_obstacle_m";

/// The columns appended last (after the obstacle ones) in a coil mode: one current per coil,
/// `i_<name>_a` \[A\], then the field at the robot at the step's start, `bx_t,by_t,bz_t,b_t`
/// \[T\] (components and magnitude).
pub const COIL_FIELD_COLUMNS: &str = "bx_t,by_t,bz_t,b_t";

/// Rows are collected in a buffer of about this many bytes before they are written.
const CHUNK: usize = 1 << 20;

/// Room kept for one more row past [`CHUNK`]: 56 columns (27, and up to 16 currents and the
/// field, and the obstacles') of at most 24 bytes and a comma.
const ROW_MAX: usize = 56 * 25;

/// Writes `dataset.csv` rows. Every float is printed in the shortest form that parses back to
/// the same f64 (zmij), so the file is exact and byte-reproducible.
pub struct DatasetWriter<W: Write> {
    out: W,
    extended: bool,
    obstacles: bool,
    /// Whether the coil-mode columns follow (extended rows of a coil mode).
    coils: bool,
    /// Physics steps per decision when the `decision` column is written (extended rows
    /// with `task.control_dt` set).
    decisions: Option<u64>,
    /// Rows not yet written: `buf[..pos]` (the buffer always has [`ROW_MAX`] bytes of room
    /// past [`CHUNK`], so a row never checks for space).
    buf: Box<[u8]>,
    pos: usize,
    fmt: zmij::Buffer,
    /// The gradient columns of the last row (bits) and their text: actions are held for many
    /// steps, so they are formatted only when they change.
    gradient_bits: [u64; 3],
    gradient_text: Vec<u8>,
}

/// Copies `src` (at most 32 bytes, as a formatted float is) to the start of `dst` with two
/// overlapping fixed-size moves instead of a call to `memcpy`.
#[inline(always)]
fn put_short(dst: &mut [u8], src: &[u8]) {
    let n = src.len();
    if n >= 16 {
        dst[..16].copy_from_slice(&src[..16]);
        dst[n - 16..n].copy_from_slice(&src[n - 16..]);
    } else if n >= 8 {
        dst[..8].copy_from_slice(&src[..8]);
        dst[n - 8..n].copy_from_slice(&src[n - 8..]);
    } else if n >= 4 {
        dst[..4].copy_from_slice(&src[..4]);
        dst[n - 4..n].copy_from_slice(&src[n - 4..]);
    } else {
        dst[..n].copy_from_slice(src);
    }
}

/// Writes `bytes` (at most 32) and a comma at `buf[*pos..]`, advancing `pos`.
#[inline(always)]
fn put_field(buf: &mut [u8], pos: &mut usize, bytes: &[u8]) {
    let dst = &mut buf[*pos..];
    put_short(dst, bytes);
    dst[bytes.len()] = b',';
    *pos += bytes.len() + 1;
}

/// Writes `v` in decimal at the end of `out`; returns the number of digits.
fn decimal(mut v: u32, out: &mut [u8; 10]) -> usize {
    let mut n = 0;
    loop {
        out[9 - n] = b'0' + (v % 10) as u8;
        n += 1;
        v /= 10;
        if v == 0 {
            return n;
        }
    }
}

impl<W: Write> DatasetWriter<W> {
    /// Writes the header (the paper's 12 columns, then the extended ones if asked for).
    pub fn new(out: W, extended: bool) -> io::Result<Self> {
        Self::with_obstacles(out, extended, false)
    }

    /// Like [`DatasetWriter::new`]; with `obstacles` (and `extended`) the two obstacle
    /// columns follow the extended ones.
    pub fn with_obstacles(out: W, extended: bool, obstacles: bool) -> io::Result<Self> {
        Self::with_columns(out, extended, obstacles, &[])
    }

    /// Like [`DatasetWriter::with_obstacles`]; with the names of a coil mode's coils (and
    /// `extended`) the coil columns (currents, then `COIL_FIELD_COLUMNS`) come last.
    pub fn with_columns(
        out: W,
        extended: bool,
        obstacles: bool,
        coils: &[&str],
    ) -> io::Result<Self> {
        Self::with_decisions(out, extended, obstacles, coils, None)
    }

    /// Like [`DatasetWriter::with_columns`]; with `decision_steps` (physics steps per decision,
    /// when `task.control_dt` is set) and `extended` the [`DECISION_COLUMN`] follows the
    /// extended columns.
    pub fn with_decisions(
        mut out: W,
        extended: bool,
        obstacles: bool,
        coils: &[&str],
        decision_steps: Option<u64>,
    ) -> io::Result<Self> {
        let obstacles = extended && obstacles;
        let has_coils = extended && !coils.is_empty();
        let decisions = decision_steps.filter(|_| extended).map(|k| k.max(1));
        out.write_all(PAPER_COLUMNS.as_bytes())?;
        if extended {
            out.write_all(b",")?;
            out.write_all(EXTENDED_COLUMNS.as_bytes())?;
        }
        if decisions.is_some() {
            out.write_all(b",")?;
            out.write_all(DECISION_COLUMN.as_bytes())?;
        }
        if obstacles {
            out.write_all(b",")?;
            out.write_all(OBSTACLE_EXTENDED_COLUMNS.as_bytes())?;
        }
        if has_coils {
            for name in coils {
                let name: String = name
                    .chars()
                    .map(|c| {
                        if c == ',' || c.is_whitespace() {
                            '_'
                        } else {
                            c
                        }
                    })
                    .collect();
                write!(out, ",i_{name}_a")?;
            }
            out.write_all(b",")?;
            out.write_all(COIL_FIELD_COLUMNS.as_bytes())?;
        }
        out.write_all(b"\n")?;
        Ok(Self {
            out,
            extended,
            obstacles,
            coils: has_coils,
            decisions,
            buf: vec![0; CHUNK + ROW_MAX].into_boxed_slice(),
            pos: 0,
            fmt: zmij::Buffer::new(),
            gradient_bits: [u64::MAX; 3],
            gradient_text: Vec::with_capacity(96),
        })
    }

    /// Appends `bytes` (at most 32) and a comma.
    #[inline(always)]
    fn push_field(&mut self, bytes: &[u8]) {
        put_field(&mut self.buf, &mut self.pos, bytes);
    }

    #[inline(always)]
    fn num(&mut self, v: f64) {
        if v.is_finite() {
            // Disjoint fields: the formatter's text goes straight into the row buffer.
            put_field(
                &mut self.buf,
                &mut self.pos,
                self.fmt.format_finite(v).as_bytes(),
            );
        } else {
            self.push_field(b"NaN");
        }
    }

    /// Writes out the rows still buffered and returns the writer (flush it, or commit the
    /// file, afterwards).
    pub fn into_inner(mut self) -> io::Result<W> {
        self.out.write_all(&self.buf[..self.pos])?;
        self.pos = 0;
        Ok(self.out)
    }
}

impl<W: Write> Observer for DatasetWriter<W> {
    #[inline]
    fn step(&mut self, _sim: &Simulation, out: &StepOutcome) -> io::Result<()> {
        self.record(out)
    }
}

impl<W: Write> DatasetWriter<W> {
    /// Whether rows take the coil columns ([`DatasetWriter::record_coils`]).
    pub fn has_coils(&self) -> bool {
        self.coils
    }

    /// Appends the row of one step of a coil mode: the columns of [`DatasetWriter::record`],
    /// then the `currents` \[A\] and the `field` \[T\] (when the writer has the coil columns).
    pub fn record_coils(
        &mut self,
        o: &StepOutcome,
        currents: &[f64],
        field: &Vec3,
    ) -> io::Result<()> {
        self.fields(o);
        if self.coils {
            for &i in currents {
                self.num(i);
            }
            for x in [field.x, field.y, field.z, field.norm()] {
                self.num(x);
            }
        }
        self.end_row()
    }

    /// Appends the row of one step.
    #[inline]
    pub fn record(&mut self, o: &StepOutcome) -> io::Result<()> {
        self.fields(o);
        self.end_row()
    }

    /// The fields of one step's row, each followed by a comma.
    #[inline(always)]
    fn fields(&mut self, o: &StepOutcome) {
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
            let start = self.pos;
            for x in [g.x, g.y, g.z] {
                self.num(x);
            }
            self.gradient_text.clear();
            self.gradient_text
                .extend_from_slice(&self.buf[start..self.pos]);
            self.gradient_bits = bits;
        } else {
            let n = self.gradient_text.len();
            self.buf[self.pos..self.pos + n].copy_from_slice(&self.gradient_text);
            self.pos += n;
        }
        self.num(o.reward);
        if self.extended {
            let f = &o.forces;
            for x in [
                f[Law::Contact].norm(),
                f[Law::Electrostatic].norm(),
                f[Law::Drag].norm(),
                f[Law::Magnetic].norm(),
                f.gap,
                o.d_target,
                o.d_target_prev,
            ] {
                self.num(x);
            }
            let mut digits = [0u8; 10];
            let n = decimal(o.substeps, &mut digits);
            self.push_field(&digits[10 - n..]);
            self.push_field(if o.terminated { b"1" } else { b"0" });
            self.push_field(if o.truncated { b"1" } else { b"0" });
            self.num(o.contact_max);
            self.num(o.contact_impulse);
            for w in o.angular_velocity.iter() {
                self.num(*w);
            }
            if let Some(k) = self.decisions {
                self.push_field(if o.step.is_multiple_of(k) { b"1" } else { b"0" });
            }
        }
        if self.obstacles {
            self.num(o.forces[Law::Obstacle].norm());
            self.num(o.nearest_obstacle);
        }
    }

    /// Ends the row and writes the buffer out when it is full.
    #[inline(always)]
    fn end_row(&mut self) -> io::Result<()> {
        // Replace the trailing comma by the newline.
        self.buf[self.pos - 1] = b'\n';
        if self.pos >= CHUNK {
            self.out.write_all(&self.buf[..self.pos])?;
            self.pos = 0;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_copies_and_integers_are_exact() {
        // Every length a field can have, against a plain slice copy.
        let src: Vec<u8> = (b'a'..=b'z').chain(b'0'..=b'5').collect();
        for n in 0..=32 {
            let mut dst = [b'#'; 40];
            put_short(&mut dst, &src[..n]);
            assert_eq!(&dst[..n], &src[..n], "length {n}");
            assert!(
                dst[n..].iter().all(|&b| b == b'#'),
                "length {n} wrote past its end"
            );
        }
        for v in [0u32, 7, 10, 99, 1234, u32::MAX] {
            let mut d = [0u8; 10];
            let n = decimal(v, &mut d);
            assert_eq!(std::str::from_utf8(&d[10 - n..]).unwrap(), v.to_string());
        }
    }
}
