//! The compiled vessel a simulation runs in: wall queries, exits, the centerline.

use crate::error::SpecError;
use std::sync::Arc;

use crate::geometry::centerline::{Branch, CenterlineGraph, CenterlineIndex};
use crate::geometry::io::{
    load_mesh_cut, loaded_centerline, read_centerline_json, read_grid_surface, read_raw,
    read_vmtk_centerline,
};
use crate::geometry::surface::{CutPlane, LoadedMesh, Placement, load_raw_mesh_cut};
use crate::geometry::wall::{Cylinder, VesselMesh, Wall, WallCache, WallSample};
use crate::math::{Real, Vec3};
use crate::spec::{AnatomyKind, AnatomySpec, WallModel};

/// The smooth wall's band before [`Anatomy::prepare_queries`] sets the robot's reach: twice
/// the paper's robot radius (Table I: r = 250 µm) \[m\].
pub const DEFAULT_SMOOTH_BAND: Real = 0.5e-3;

/// A vessel: an enum, since the kind is picked by the spec.
#[derive(Clone, Debug)]
pub enum Anatomy {
    /// The analytic straight tube (exact reference).
    Cylinder {
        /// The tube.
        tube: Cylinder,
        /// Its centerline (one straight branch along the axis) and its index.
        centerline: Arc<CenterlineIndex>,
    },
    /// A triangle-mesh vessel (loaded, welded, oriented into the lumen).
    Mesh {
        /// The wall, its BVH and openings.
        mesh: Box<VesselMesh>,
        /// Its centerline and its index: from `anatomy.centerline`, the mesh's
        /// `NAME.centerline.json`, or extracted from the mesh.
        centerline: Arc<CenterlineIndex>,
    },
}

impl Anatomy {
    /// Builds the anatomy a spec describes (loading files where it names them).
    pub fn compile(spec: &AnatomySpec) -> Result<Self, SpecError> {
        spec.validate()?;
        match spec.kind {
            AnatomyKind::Cylinder => {
                let tube = Cylinder {
                    radius: spec.diameter / 2.0,
                    length: spec.length,
                    axis_y: spec.axis_y,
                    axis_z: spec.axis_z,
                };
                let centerline = CenterlineGraph {
                    branches: vec![Branch::new(
                        vec![tube.axis_point(0.0), tube.axis_point(tube.length)],
                        vec![tube.radius, tube.radius],
                    )],
                };
                let centerline = Arc::new(CenterlineIndex::new(centerline));
                Ok(Anatomy::Cylinder { tube, centerline })
            }
            AnatomyKind::Mesh | AnatomyKind::Grid => {
                let Some(file) = &spec.file else {
                    return Err(SpecError::invalid("anatomy.file", "(none)", "required"));
                };
                let placement = spec
                    .transform
                    .as_ref()
                    .map(|t| Placement::of_spec(t, spec.units.scale()));
                let loaded = match &placement {
                    None if spec.kind == AnatomyKind::Grid => {
                        let raw = read_grid_surface(file)?;
                        load_raw_mesh_cut(raw, spec.units, file, &cut_planes(spec))?
                    }
                    None => load_mesh_cut(file, spec.units, &cut_planes(spec))?,
                    Some(pl) => {
                        let mut raw = read_raw(file)?;
                        pl.raw(&mut raw);
                        let cuts: Vec<CutPlane> =
                            cut_planes(spec).iter().map(|c| pl.cut(c)).collect();
                        load_raw_mesh_cut(raw, spec.units, file, &cuts)?
                    }
                };
                let centerline = mesh_centerline(spec, file, &loaded, placement.as_ref())?;
                let mut mesh = Box::new(VesselMesh::from_loaded(loaded)?);
                mesh.set_centerline(&centerline);
                if let Some(w) = centerline_outside(&mesh, &centerline) {
                    mesh.warnings.push(w);
                }
                if spec.wall == WallModel::Smooth {
                    mesh.set_smooth(DEFAULT_SMOOTH_BAND);
                }
                let centerline = Arc::new(CenterlineIndex::new(centerline));
                Ok(Anatomy::Mesh { mesh, centerline })
            }
        }
    }

    /// Prepares the wall queries for a robot that queries with `reach` \[m\] (twice its
    /// radius, as the integrator does): precomputes a mesh's certified face cells (exact
    /// contact queries in four dot products). Nothing to do for the analytic cylinder.
    ///
    /// With the smooth wall, its band becomes `reach` instead (the facets then answer only
    /// beyond it, where no contact is possible, and need no cells).
    pub fn prepare_queries(&mut self, reach: Real) {
        if let Anatomy::Mesh { mesh, .. } = self {
            if mesh.smooth().is_some() {
                mesh.set_smooth(reach);
            } else {
                mesh.prepare_contact(reach);
            }
        }
    }

    /// Warnings from loading the anatomy (implausible size for the units, a centerline outside
    /// the mesh, …); none for the analytic cylinder.
    pub fn warnings(&self) -> &[String] {
        match self {
            Anatomy::Cylinder { .. } => &[],
            Anatomy::Mesh { mesh, .. } => &mesh.warnings,
        }
    }

    /// The centerline graph (branch 0 starts at the inlet).
    pub fn centerline(&self) -> &CenterlineGraph {
        self.centerline_index().graph()
    }

    /// The centerline's nearest-point index (shared: cloning the handle is cheap).
    pub fn centerline_index(&self) -> &Arc<CenterlineIndex> {
        match self {
            Anatomy::Cylinder { centerline, .. } | Anatomy::Mesh { centerline, .. } => centerline,
        }
    }

    /// A nominal lumen radius \[m\] (the tube's; for meshes the inlet's).
    pub fn nominal_radius(&self) -> Real {
        match self {
            Anatomy::Cylinder { tube, .. } => tube.radius,
            Anatomy::Mesh { mesh, centerline } => mesh
                .largest_opening()
                .map(|i| mesh.openings[i].diameter / 2.0)
                .or_else(|| centerline.graph().branches.first().map(|b| b.radii[0]))
                .unwrap_or(0.0),
        }
    }

    /// The vessel's bounding box \[m\] (min, max).
    pub fn bbox(&self) -> (Vec3, Vec3) {
        match self {
            Anatomy::Cylinder { tube, .. } => {
                let r = tube.radius;
                (
                    Vec3::new(0.0, tube.axis_y - r, tube.axis_z - r),
                    Vec3::new(tube.length, tube.axis_y + r, tube.axis_z + r),
                )
            }
            Anatomy::Mesh { mesh, .. } => mesh.bbox,
        }
    }

    /// A short phrase naming the anatomy for error messages (e.g. " (mesh file.stl)").
    pub fn describe(&self) -> String {
        match self {
            Anatomy::Cylinder { tube, .. } => format!(
                " (analytic cylinder, D = {} m, length {} m, axis at y = {}, z = {})",
                2.0 * tube.radius,
                tube.length,
                tube.axis_y,
                tube.axis_z
            ),
            Anatomy::Mesh { mesh, .. } => format!(" (mesh {})", mesh.path.display()),
        }
    }

    /// The exact wall at `p` whatever the wall model: a mesh's facets
    /// ([`VesselMesh::query_facets`]), the analytic tube itself.
    pub fn query_exact(&self, p: &Vec3, cache: &mut WallCache) -> WallSample {
        match self {
            Anatomy::Cylinder { tube, .. } => tube.query(p, cache),
            Anatomy::Mesh { mesh, .. } => mesh.query_facets(p, cache),
        }
    }

    /// [`query_exact`](Self::query_exact), but a mesh may answer [`WallSample::far`] where its
    /// facets are provably farther than `reach` \[m\] ([`VesselMesh::query_facets_within`]).
    pub fn query_exact_within(&self, p: &Vec3, reach: Real, cache: &mut WallCache) -> WallSample {
        match self {
            Anatomy::Cylinder { tube, .. } => tube.query(p, cache),
            Anatomy::Mesh { mesh, .. } => mesh.query_facets_within(p, reach, cache),
        }
    }

    /// The bound on the distance between the wall model's answer at `p` and the exact
    /// wall's \[m\], right after a [`Wall::query_within`] at `p` with the same cache: the
    /// smooth wall's [`SmoothWall::facet_error`](crate::geometry::wall::SmoothWall::facet_error);
    /// 0 for the facets and the analytic tube (exact).
    pub fn model_error(&self, p: &Vec3, cache: &WallCache) -> Real {
        match self {
            Anatomy::Mesh { mesh, .. } => mesh.smooth().map_or(0.0, |s| s.facet_error(p, cache)),
            Anatomy::Cylinder { .. } => 0.0,
        }
    }

    /// Narrows a mesh's smooth wall to `band` \[m\] ([`VesselMesh::narrow_smooth`]):
    /// for callers that need the wall only near it (the red cells).
    pub fn narrow_smooth(&mut self, band: Real) {
        if let Anatomy::Mesh { mesh, .. } = self {
            mesh.narrow_smooth(band);
        }
    }

    /// Sets a mesh's [`VesselMesh::far_tolerance`] (nothing for the analytic tube): infinity
    /// for callers that use far samples only as a proof of no contact.
    pub fn set_far_tolerance(&mut self, tolerance: Real) {
        if let Anatomy::Mesh { mesh, .. } = self {
            mesh.far_tolerance = tolerance;
        }
    }

    /// The flow direction where the flow is uniform: the inlet branch's tangent.
    pub fn inlet_direction(&self) -> Vec3 {
        match self {
            Anatomy::Cylinder { .. } => Vec3::x(),
            // Into the lumen through the inlet (opening normals point out of it).
            Anatomy::Mesh { mesh, centerline } => match mesh.largest_opening() {
                Some(i) => -mesh.openings[i].normal,
                None => centerline
                    .graph()
                    .branches
                    .first()
                    .map_or(Vec3::x(), |b| b.at(0.0).1),
            },
        }
    }
}

/// Static dispatch to the tube or the mesh (the hot path: inlined).
impl Wall for Anatomy {
    /// Nearest wall point, distance and inward normal at `p` \[m\].
    #[inline]
    fn query(&self, p: &Vec3, cache: &mut WallCache) -> WallSample {
        match self {
            Anatomy::Cylinder { tube, .. } => tube.query(p, cache),
            Anatomy::Mesh { mesh, .. } => mesh.query(p, cache),
        }
    }

    /// [`Wall::query_within`]: the analytic cylinder is always exact.
    #[inline]
    fn query_within(&self, p: &Vec3, reach: Real, cache: &mut WallCache) -> WallSample {
        match self {
            Anatomy::Cylinder { tube, .. } => tube.query(p, cache),
            Anatomy::Mesh { mesh, .. } => mesh.query_within(p, reach, cache),
        }
    }

    /// Whether the point has left the domain through an inlet or outlet.
    #[inline]
    fn exited(&self, p: &Vec3) -> bool {
        match self {
            Anatomy::Cylinder { tube, .. } => tube.exited(p),
            Anatomy::Mesh { mesh, .. } => mesh.exited(p),
        }
    }
}

/// The centerline of a mesh anatomy: the spec's `anatomy.centerline` file (our JSON format or a
/// VMTK `.vtp`), else `NAME.centerline.json` beside the mesh (the shipped meshes have one),
/// else extracted from the mesh (inlet = the largest opening). A file's centerline is placed
/// like the mesh (`placement`; the extracted one already is).
fn mesh_centerline(
    spec: &AnatomySpec,
    file: &std::path::Path,
    loaded: &LoadedMesh,
    placement: Option<&Placement>,
) -> Result<CenterlineGraph, SpecError> {
    let sibling = file.with_extension("centerline.json");
    let path = match &spec.centerline {
        Some(p) => Some(p.clone()),
        None if sibling.is_file() => Some(sibling),
        None => None,
    };
    let graph = match path {
        Some(p) if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("vtp")) => {
            placed(read_vmtk_centerline(&p, spec.units.scale())?, placement)
        }
        Some(p) => placed(read_centerline_json(&p)?, placement),
        None => loaded_centerline(loaded, None)?,
    };
    Ok(graph)
}

/// `graph` (metres) placed by `placement` (unchanged without one).
fn placed(graph: CenterlineGraph, placement: Option<&Placement>) -> CenterlineGraph {
    let Some(pl) = placement else {
        return graph;
    };
    CenterlineGraph {
        branches: graph
            .branches
            .into_iter()
            .map(|b| {
                let points = b.points.iter().map(|p| pl.metre_point(p)).collect();
                Branch {
                    parent: b.parent,
                    children: b.children,
                    ..Branch::new(points, b.radii)
                }
            })
            .collect(),
    }
}

/// A warning when the centerline does not lie in the mesh: its bounding box not within the
/// mesh's (grown by 10 % of the mesh's diagonal), or more than half of 5 points per branch
/// outside the wall (e.g. a centerline file in other units than the mesh).
fn centerline_outside(mesh: &VesselMesh, graph: &CenterlineGraph) -> Option<String> {
    let (lo, hi) = mesh.bbox;
    let margin = 0.1 * (hi - lo).norm();
    let mut clo = Vec3::repeat(Real::INFINITY);
    let mut chi = Vec3::repeat(Real::NEG_INFINITY);
    for p in graph.branches.iter().flat_map(|b| &b.points) {
        clo = clo.inf(p);
        chi = chi.sup(p);
    }
    let inside_box = (0..3).all(|k| clo[k] >= lo[k] - margin && chi[k] <= hi[k] + margin);
    let mut cache = WallCache::default();
    let (mut outside, mut total) = (0, 0);
    for b in &graph.branches {
        for k in 1..=5 {
            let (p, _, _) = b.at(b.length() * k as Real / 6.0);
            total += 1;
            if mesh.query_facets(&p, &mut cache).distance < 0.0 {
                outside += 1;
            }
        }
    }
    if inside_box && 2 * outside <= total {
        return None;
    }
    let v = |v: Vec3| format!("({:.4}, {:.4}, {:.4})", v.x, v.y, v.z);
    Some(format!(
        "the centerline is not within the mesh: {outside} of {total} sampled centerline points \
         lie outside the wall; centerline bounding box {} – {} m, mesh {} – {} m (are both in \
         the same units?)",
        v(clo),
        v(chi),
        v(lo),
        v(hi)
    ))
}

/// `anatomy.cuts` as planes in metres, normals normalised.
fn cut_planes(spec: &AnatomySpec) -> Vec<CutPlane> {
    let s = spec.units.scale();
    spec.cuts
        .iter()
        .map(|&c| CutPlane::from_row(c, s))
        .collect()
}
