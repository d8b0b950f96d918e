//! `obstacles.csv`: every body's centre over time, for figures and the panel.

use std::io::{self, Write};

use crate::obstacles::ObstacleState;

/// Columns of `obstacles.csv` (SI: s, m).
pub const OBSTACLE_COLUMNS: &str = "t,id,x,y,z,radius";

/// Writes one row per body per recorded instant; floats in the shortest exact form.
pub struct ObstacleCsvWriter<W: Write> {
    out: W,
    fmt: zmij::Buffer,
    line: Vec<u8>,
}

impl<W: Write> ObstacleCsvWriter<W> {
    /// Writes the header.
    pub fn new(mut out: W) -> io::Result<Self> {
        out.write_all(OBSTACLE_COLUMNS.as_bytes())?;
        out.write_all(b"\n")?;
        Ok(Self {
            out,
            fmt: zmij::Buffer::new(),
            line: Vec::with_capacity(1 << 16),
        })
    }

    fn num(&mut self, v: f64) {
        if v.is_finite() {
            self.line
                .extend_from_slice(self.fmt.format_finite(v).as_bytes());
        } else {
            self.line.extend_from_slice(b"NaN");
        }
    }

    /// Rows for every body at time `t` \[s\] (positions as given).
    pub fn record(&mut self, t: f64, bodies: &[ObstacleState]) -> io::Result<()> {
        for b in bodies {
            self.num(t);
            self.line.push(b',');
            self.line.extend_from_slice(b.id.to_string().as_bytes());
            for v in [b.position.x, b.position.y, b.position.z, b.radius] {
                self.line.push(b',');
                self.num(v);
            }
            self.line.push(b'\n');
        }
        if self.line.len() >= 1 << 16 {
            self.out.write_all(&self.line)?;
            self.line.clear();
        }
        Ok(())
    }

    /// Flushes and gives the writer back.
    pub fn into_inner(mut self) -> io::Result<W> {
        self.out.write_all(&self.line)?;
        self.line.clear();
        Ok(self.out)
    }
}
