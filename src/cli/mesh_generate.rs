//! `endonav mesh generate KIND [parameters] --out FILE`: a generated anatomy as binary STL or
//! OBJ, with its exact centerline next to it (`STEM.centerline.json`).

use crate::cli::BadInput;
use anyhow::Context;
use endonav::geometry::generate::{Bifurcation, Curved, CylinderParams, GeneratedVessel, Stenosis};
use endonav::geometry::io::{centerline_to_json, write_obj, write_stl};
use endonav::spec::Units;
use std::path::{Path, PathBuf};

/// Generator kinds on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Kind {
    /// The paper's straight 3 mm × 0.5 m vessel (axis x, y = 0, z = 1.5 mm).
    Cylinder,
    /// A parent splitting into two daughters (Murray's law radii, 70° by default).
    Bifurcation,
    /// A bend: lead-in, circular arc, lead-out.
    Curved,
    /// A straight tube with a cosine-profile narrowing.
    Stenosis,
}

/// Arguments of `endonav mesh generate`. Lengths in metres, angles in degrees; anything not
/// given keeps the documented default of the kind.
#[derive(Debug, clap::Args)]
pub struct MeshGenerateArgs {
    /// Which anatomy.
    #[arg(value_enum)]
    pub kind: Kind,
    /// Output mesh: `.stl` (binary) or `.obj`; the centerline goes to `STEM.centerline.json`.
    #[arg(long)]
    pub out: PathBuf,
    /// Units of the written coordinates (m, cm, mm).
    #[arg(long, default_value = "m")]
    pub units: String,
    /// Lumen diameter [m] (cylinder, curved, stenosis; default 3e-3).
    #[arg(long)]
    pub diameter: Option<f64>,
    /// Length [m] (cylinder default 0.5, stenosis default 0.03).
    #[arg(long)]
    pub length: Option<f64>,
    /// Vertices per ring (swept tubes; default 64).
    #[arg(long)]
    pub segments: Option<usize>,
    /// Triangle budget (swept tubes; default 38400, a binary STL under 2 MB).
    #[arg(long)]
    pub max_triangles: Option<usize>,
    /// Centerline radius of curvature [m] (curved; default 0.015).
    #[arg(long)]
    pub bend_radius: Option<f64>,
    /// Bend angle (curved, default 90) or total branching angle (bifurcation, default 70) [deg].
    #[arg(long)]
    pub angle: Option<f64>,
    /// Straight length before the bend [m] (curved; default 0.01).
    #[arg(long)]
    pub lead_in: Option<f64>,
    /// Straight length after the bend [m] (curved; default 0.01).
    #[arg(long)]
    pub lead_out: Option<f64>,
    /// Fractional diameter reduction at the throat (stenosis; default 0.5).
    #[arg(long)]
    pub severity: Option<f64>,
    /// Axial length of the narrowing [m] (stenosis; default 0.008).
    #[arg(long)]
    pub stenosis_length: Option<f64>,
    /// Parent diameter [m] (bifurcation; default 3e-3).
    #[arg(long)]
    pub parent_diameter: Option<f64>,
    /// Daughter diameters [m], `D1,D2` (bifurcation; default Murray's law, symmetric).
    #[arg(long, value_delimiter = ',', num_args = 2)]
    pub daughter_diameters: Option<Vec<f64>>,
    /// Parent length to the junction [m] (bifurcation; default 0.012).
    #[arg(long)]
    pub parent_length: Option<f64>,
    /// Daughter length [m] (bifurcation; default 0.012).
    #[arg(long)]
    pub daughter_length: Option<f64>,
    /// Blend width of the junction [m] (bifurcation; default 6e-4).
    #[arg(long)]
    pub blend: Option<f64>,
    /// Marching-tetrahedra grid spacing [m] (bifurcation; default 2.6e-4).
    #[arg(long)]
    pub spacing: Option<f64>,
}

impl MeshGenerateArgs {
    /// Options given that the kind does not use.
    fn stray(&self) -> Vec<&'static str> {
        let mut s = Vec::new();
        let tube = matches!(self.kind, Kind::Cylinder | Kind::Curved | Kind::Stenosis);
        let mut check = |given: bool, ok: bool, name: &'static str| {
            if given && !ok {
                s.push(name);
            }
        };
        check(self.diameter.is_some(), tube, "--diameter");
        check(
            self.length.is_some(),
            matches!(self.kind, Kind::Cylinder | Kind::Stenosis),
            "--length",
        );
        check(self.segments.is_some(), tube, "--segments");
        check(self.max_triangles.is_some(), tube, "--max-triangles");
        let curved = self.kind == Kind::Curved;
        let bif = self.kind == Kind::Bifurcation;
        let sten = self.kind == Kind::Stenosis;
        check(self.bend_radius.is_some(), curved, "--bend-radius");
        check(self.angle.is_some(), curved || bif, "--angle");
        check(self.lead_in.is_some(), curved, "--lead-in");
        check(self.lead_out.is_some(), curved, "--lead-out");
        check(self.severity.is_some(), sten, "--severity");
        check(self.stenosis_length.is_some(), sten, "--stenosis-length");
        check(self.parent_diameter.is_some(), bif, "--parent-diameter");
        check(
            self.daughter_diameters.is_some(),
            bif,
            "--daughter-diameters",
        );
        check(self.parent_length.is_some(), bif, "--parent-length");
        check(self.daughter_length.is_some(), bif, "--daughter-length");
        check(self.blend.is_some(), bif, "--blend");
        check(self.spacing.is_some(), bif, "--spacing");
        s
    }

    /// The vessel these arguments describe.
    pub fn vessel(&self) -> anyhow::Result<GeneratedVessel> {
        let stray = self.stray();
        if !stray.is_empty() {
            return Err(BadInput(format!(
                "{} not used by `mesh generate {:?}`",
                stray.join(", "),
                self.kind
            ))
            .into());
        }
        let v = match self.kind {
            Kind::Cylinder => {
                let mut p = CylinderParams::default();
                if let Some(d) = self.diameter {
                    p.tube.radius = d / 2.0;
                }
                set(&mut p.tube.length, self.length);
                set(&mut p.segments, self.segments);
                set(&mut p.max_triangles, self.max_triangles);
                p.generate()?
            }
            Kind::Curved => {
                let mut p = Curved::default();
                if let Some(d) = self.diameter {
                    p.radius = d / 2.0;
                }
                set(&mut p.bend_radius, self.bend_radius);
                set(&mut p.angle, self.angle.map(f64::to_radians));
                set(&mut p.lead_in, self.lead_in);
                set(&mut p.lead_out, self.lead_out);
                set(&mut p.segments, self.segments);
                set(&mut p.max_triangles, self.max_triangles);
                p.generate()?
            }
            Kind::Stenosis => {
                let mut p = Stenosis::default();
                if let Some(d) = self.diameter {
                    p.radius = d / 2.0;
                }
                set(&mut p.length, self.length);
                set(&mut p.severity, self.severity);
                set(&mut p.stenosis_length, self.stenosis_length);
                set(&mut p.segments, self.segments);
                set(&mut p.max_triangles, self.max_triangles);
                p.generate()?
            }
            Kind::Bifurcation => {
                let mut p = Bifurcation::default();
                if let Some(d) = self.parent_diameter {
                    p.parent_radius = d / 2.0;
                    // Murray's law for the daughters unless they are given.
                    let rd = p.parent_radius / 2f64.cbrt();
                    p.daughter_radii = [rd, rd];
                }
                if let Some(d) = &self.daughter_diameters {
                    p.daughter_radii = [d[0] / 2.0, d[1] / 2.0];
                }
                set(&mut p.angle, self.angle.map(f64::to_radians));
                set(&mut p.parent_length, self.parent_length);
                set(&mut p.daughter_length, self.daughter_length);
                set(&mut p.blend, self.blend);
                set(&mut p.spacing, self.spacing);
                p.generate()?
            }
        };
        Ok(v)
    }
}

fn set<T>(field: &mut T, value: Option<T>) {
    if let Some(v) = value {
        *field = v;
    }
}

/// `STEM.centerline.json` next to the mesh file.
pub fn centerline_path(mesh: &Path) -> PathBuf {
    let stem = mesh
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    mesh.with_file_name(format!("{stem}.centerline.json"))
}

/// Mesh bytes (STL or OBJ by extension) in `units`.
pub fn mesh_bytes(v: &GeneratedVessel, out: &Path, units: Units) -> anyhow::Result<Vec<u8>> {
    let scale = 1.0 / units.scale();
    let mut bytes = Vec::new();
    match out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("stl") => write_stl(&v.mesh, scale, &mut bytes)?,
        Some("obj") => write_obj(&v.mesh, scale, &mut bytes)?,
        _ => {
            return Err(BadInput(format!(
                "{}: output must end in .stl or .obj",
                out.display()
            ))
            .into());
        }
    }
    Ok(bytes)
}

/// Writes `bytes` to `path` atomically (a temporary file in the same folder, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    std::fs::write(&tmp, bytes).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| {
        let _ = std::fs::remove_file(&tmp);
        format!("cannot move {} to {}", tmp.display(), path.display())
    })
}

/// Runs `endonav mesh generate`.
pub fn run(args: MeshGenerateArgs) -> anyhow::Result<()> {
    let units: Units = args
        .units
        .parse()
        .map_err(|e| BadInput(format!("--units: {e}")))?;
    let v = args.vessel()?;
    let mesh = mesh_bytes(&v, &args.out, units)?;
    let centerline = centerline_to_json(&v.centerline, units.symbol());
    let cl_path = centerline_path(&args.out);
    write_atomic(&args.out, &mesh)?;
    write_atomic(&cl_path, centerline.as_bytes())?;
    println!(
        "{}: {:?} vessel, {} triangles, {} vertices, {} openings, facet sagitta {:.3e} m; centerline {} ({} branches)",
        args.out.display(),
        args.kind,
        v.mesh.triangles.len(),
        v.mesh.vertices.len(),
        v.openings.len(),
        v.sagitta,
        cl_path.display(),
        v.centerline.branches.len()
    );
    Ok(())
}
