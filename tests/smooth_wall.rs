//! The smooth wall of mesh anatomies (issue 20): within its stated error bound of the exact
//! surface of generated tubes, and continuous across facet edges and vertices.
//!
//! The reference is the generators' exact signed distance to the ideal surface
//! (`IdealSurface::signed_distance`: closed forms for the straight tube, the torus bend and the
//! cosine stenosis; the smooth union of three capsules for the marching-tetrahedra
//! bifurcation), never the program's mesh queries.

use endonav::geometry::generate::{Bifurcation, Curved, CylinderParams, GeneratedVessel, Stenosis};
use endonav::geometry::surface::{RawMesh, load_raw_mesh};
use endonav::geometry::wall::{Cylinder, VesselMesh, Wall, WallCache};
use endonav::math::Vec3;
use endonav::spec::Units;
use rand::{Rng, SeedableRng};
use std::path::Path;

/// The band the tests query in: twice the paper's robot radius (Table I: r = 250 µm) \[m\].
const BAND: f64 = 0.5e-3;

fn straight(segments: usize, ring_spacing: f64) -> GeneratedVessel {
    let tube = Cylinder {
        radius: 1.5e-3,
        length: 0.02,
        axis_y: 0.0,
        axis_z: 1.5e-3,
    };
    let rings = (tube.length / ring_spacing).round() as usize + 1;
    CylinderParams {
        tube,
        segments,
        max_triangles: 2 * segments * (rings - 1),
    }
    .generate()
    .unwrap()
}

/// The generated vessels of the issue: straight 12- and 24-gons, the torus bend, the
/// stenosis and the marching-tetrahedra bifurcation (the shipped meshes' generators).
pub fn vessels() -> Vec<(&'static str, GeneratedVessel)> {
    vec![
        ("straight 12", straight(12, 0.5e-3)),
        ("straight 24", straight(24, 0.4e-3)),
        ("torus bend", Curved::default().generate().unwrap()),
        ("stenosis", Stenosis::default().generate().unwrap()),
        (
            "marching-tetrahedra bifurcation",
            Bifurcation::default().generate().unwrap(),
        ),
    ]
}

/// The generated mesh as a smooth-walled `VesselMesh`.
pub fn smooth_mesh(g: &GeneratedVessel) -> VesselMesh {
    let raw = RawMesh {
        vertices: g.mesh.vertices.clone(),
        triangles: g
            .mesh
            .triangles
            .iter()
            .map(|t| t.map(|i| i as usize))
            .collect(),
        format: "generated",
        ..Default::default()
    };
    let mut m =
        VesselMesh::from_loaded(load_raw_mesh(raw, Units::M, Path::new("<gen>")).unwrap()).unwrap();
    m.set_smooth(BAND);
    m
}

/// Gradient of the exact signed distance (central differences, step 10 nm; the surfaces are
/// C¹ with curvature ≤ 1/0.6 mm, so the truncation error is below 1e-9 rad).
fn true_normal(g: &GeneratedVessel, p: &Vec3) -> Vec3 {
    let e = 1e-8;
    Vec3::from_fn(|k, _| {
        let mut a = *p;
        let mut b = *p;
        a[k] += e;
        b[k] -= e;
        (g.surface.signed_distance(&a) - g.surface.signed_distance(&b)) / (2.0 * e)
    })
    .normalize()
}

/// A wall point of triangle `t`: inside the face, on an edge or at a corner (by `kind`).
fn wall_point(g: &GeneratedVessel, t: usize, kind: u32, rng: &mut impl Rng) -> Vec3 {
    let [a, b, c] = g.mesh.triangles[t].map(|i| g.mesh.vertices[i as usize]);
    match kind {
        0 => {
            let (mut u, mut v): (f64, f64) = (rng.random(), rng.random());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            a + (b - a) * u + (c - a) * v
        }
        1 => {
            let u: f64 = rng.random();
            a + (b - a) * u
        }
        _ => a,
    }
}

#[test]
fn smooth_wall_is_within_its_stated_bound_of_the_exact_surface() {
    for (name, g) in vessels() {
        let mesh = smooth_mesh(&g);
        let smooth = mesh.smooth().unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(20);
        let samples = if name.contains("bifurcation") {
            600
        } else {
            3000
        };
        let (mut n, mut worst_d, mut worst_n, mut worst_rd, mut worst_rn) =
            (0, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let (mut facet_d, mut facet_n) = (0.0f64, 0.0f64);
        let mut cache = WallCache::default();
        while n < samples {
            let t = rng.random_range(0..g.mesh.triangles.len());
            let q = wall_point(&g, t, n % 3, &mut rng);
            if g.openings.iter().any(|o| (q - o).norm() < 2.0e-3) {
                continue;
            }
            // On the exact surface, then up its normal to a height in [−20 µm, band].
            let nq = true_normal(&g, &q);
            let q0 = q - nq * g.surface.signed_distance(&q);
            let height = rng.random_range(-20e-6..BAND);
            let p = q0 + true_normal(&g, &q0) * height;
            let want = g.surface.signed_distance(&p);
            let want_n = true_normal(&g, &p);
            let got = mesh.query(&p, &mut cache);
            assert!(!got.far, "{name}: far sample within the band at {p:?}");
            let scale = smooth.local_scale(&p, &mut cache).unwrap();
            let (h, kappa) = (scale.spacing, scale.curvature);
            let ed = (got.distance - want).abs();
            let en = got.normal.angle(&want_n);
            let facets = mesh.query_facets(&p, &mut WallCache::default());
            facet_d = facet_d.max((facets.distance - want).abs());
            facet_n = facet_n.max(facets.normal.angle(&want_n));
            worst_d = f64::max(worst_d, ed);
            worst_n = f64::max(worst_n, en);
            worst_rd = worst_rd.max(ed / scale.delta_bound());
            worst_rn = worst_rn.max(en / scale.angle_bound());
            assert!(
                ed <= scale.delta_bound() && en <= scale.angle_bound(),
                "{name}: at {p:?} (height {height:e}): δ {} vs exact {want}, normal {:?} vs \
                 {want_n:?} ({en} rad); h = {h:e} m, κ = {kappa} 1/m",
                got.distance,
                got.normal
            );
            // The curvature the bound is stated in is the surface's own: on the straight tubes
            // and the torus bend (tube radius 1.5 mm) the largest principal curvature is 1/R;
            // the jets' estimate is O(h) off (Cazals & Pouget 2005), 31 % on the 12-gon
            // (h/R ≈ 0.6), a few % on the finer tubes.
            if !name.contains("stenosis") && !name.contains("bifurcation") {
                assert!(
                    kappa * 1.5e-3 < 1.5,
                    "{name}: estimated κ = {kappa} 1/m vs 1/R = 667"
                );
            }
            n += 1;
        }
        eprintln!(
            "{name}: {} triangles; smooth |Δδ| ≤ {worst_d:.3e} m ({worst_rd:.3} of its bound), \
             angle ≤ {worst_n:.3e} rad ({worst_rn:.3} of its bound); facets |Δδ| ≤ {facet_d:.3e} m, angle ≤ \
             {facet_n:.3e} rad",
            g.mesh.triangles.len()
        );
    }
}

#[test]
fn smooth_wall_is_continuous_across_edges_and_vertices() {
    // Pairs of points 1e-9 m apart straddling a facet edge (in its bisector plane, where the
    // facets' nearest triangle and normal switch) or a vertex: a continuous field changes δ by
    // at most its Lipschitz constant (≈ 1) × 1e-9 m and n by about (curvature + weight
    // gradients) × 1e-9 m ≪ 1e-5 rad; a facet normal jumps by the dihedral angle (2π/N on a
    // straight N-gon), which this probe must see.
    for (name, g) in vessels() {
        let mesh = smooth_mesh(&g);
        let mut edges: std::collections::HashMap<(u32, u32), Vec<usize>> = Default::default();
        for (i, t) in g.mesh.triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                edges.entry((a.min(b), a.max(b))).or_default().push(i);
            }
        }
        let mut inner: Vec<((u32, u32), Vec<usize>)> =
            edges.into_iter().filter(|(_, ts)| ts.len() == 2).collect();
        inner.sort_unstable();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let face = |t: usize| {
            let [a, b, c] = g.mesh.triangles[t].map(|i| g.mesh.vertices[i as usize]);
            (b - a).cross(&(c - a)).normalize()
        };
        let (mut n, mut facet_jumps, mut worst_d, mut worst_n) = (0, 0, 0.0f64, 0.0f64);
        while n < 2000 {
            let ((a, b), ts) = &inner[rng.random_range(0..inner.len())];
            let (va, vb) = (g.mesh.vertices[*a as usize], g.mesh.vertices[*b as usize]);
            let at_vertex = n % 4 == 3;
            let m = if at_vertex {
                va
            } else {
                va + (vb - va) * rng.random::<f64>()
            };
            if g.openings.iter().any(|o| (m - o).norm() < 2.0e-3) {
                continue;
            }
            let up = (face(ts[0]) + face(ts[1])).normalize();
            let across = if at_vertex {
                let r = Vec3::new(rng.random(), rng.random(), rng.random()) - Vec3::repeat(0.5);
                (r - up * r.dot(&up)).normalize()
            } else {
                (vb - va).cross(&up).normalize()
            };
            let height = if n % 2 == 0 {
                rng.random_range(1e-7..10e-6)
            } else {
                rng.random_range(10e-6..BAND)
            };
            let c = m + up * height;
            let (p1, p2) = (c - across * 0.5e-9, c + across * 0.5e-9);
            let s1 = mesh.query(&p1, &mut WallCache::default());
            let s2 = mesh.query(&p2, &mut WallCache::default());
            let dd = (s1.distance - s2.distance).abs();
            let dn = s1.normal.angle(&s2.normal);
            worst_d = worst_d.max(dd);
            worst_n = worst_n.max(dn);
            assert!(
                dd <= 1.5e-9 && dn <= 1e-5,
                "{name}: across {} at {c:?}: δ {} vs {}, normals {:?} vs {:?}",
                if at_vertex { "a vertex" } else { "an edge" },
                s1.distance,
                s2.distance,
                s1.normal,
                s2.normal
            );
            let f1 = mesh.query_facets(&p1, &mut WallCache::default());
            let f2 = mesh.query_facets(&p2, &mut WallCache::default());
            if f1.normal.angle(&f2.normal) > 1e-3 {
                facet_jumps += 1;
            }
            n += 1;
        }
        eprintln!(
            "{name}: smooth |Δδ| ≤ {worst_d:.2e} m, |Δn| ≤ {worst_n:.2e} rad over 1e-9 m; \
             facet normals jump at {facet_jumps} of {n} pairs"
        );
        // The probe can fail: on the same pairs the facets' normal jumps.
        assert!(facet_jumps > n / 10, "{name}: the probe saw no facet jump");
    }
}

/// `meshes/NAME` of this repository (the generated meshes `mesh generate` ships).
fn repo_mesh(name: &str) -> String {
    format!("{}/meshes/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn ring_swept_cylinder_rest_force_and_indentation_match_the_analytic_cylinder() {
    // The passive robot on the floor of meshes/cylinder.stl (the paper's tube, 64-gon rings)
    // with the smooth wall, against Table I's closed form for the analytic tube (as
    // physics::passive_robot_rests_on_the_floor_with_contact_force_equal_to_weight):
    // F_c = W_a + F_el, W_a = V(ρ − ρ_f)g (eq. 11–12), F_el = q²/(4πεε₀r²) (eq. 20 at δ ≤ 0),
    // and the elastic rest indentation ((W_a + F_el)/K)^(2/3), K = 4/3 E* √r (eq. 22–23).
    let mut s = crate::common::sim(&format!(
        "[anatomy]\nkind = \"mesh\"\nfile = \"{}\"\n[task]\nduration = 1.5\n\
         start = [0.01, 0.0, 0.0015]\n[wall]\nrestitution = 1.0\n",
        repo_mesh("cylinder.stl")
    ));
    let mut substeps = Vec::new();
    while !s.done() {
        substeps.push(s.step(Vec3::zeros()).unwrap().substeps);
    }
    let pi = std::f64::consts::PI;
    let (r, q, eps0) = (250e-6_f64, 1e-12, 8.854_187_812_8e-12);
    let v = 4.0 / 3.0 * pi * r.powi(3);
    let w_a = v * (0.8 * 7500.0 + 0.2 * 1500.0 - 1060.0) * 9.81;
    let e_star = 1.0 / ((1.0 - 0.45f64.powi(2)) / 1e6 + (1.0 - 0.5f64.powi(2)) / 0.5e6);
    let k = 4.0 / 3.0 * e_star * r.sqrt();
    let f_el = q * q / (4.0 * pi * 74.2 * eps0 * r * r);
    let rest = ((w_a + f_el) / k).powf(2.0 / 3.0);
    let d = s.data();
    let fc = d.forces[endonav::forces::Law::Contact].norm();
    let indentation = -d.forces.gap;
    assert!(
        (fc - (w_a + f_el)).abs() < 5e-3 * (w_a + f_el),
        "rest force {fc} N vs {} N",
        w_a + f_el
    );
    assert!(
        (indentation - rest).abs() < 5e-3 * rest,
        "rest indentation {indentation} m vs {rest} m"
    );
    // Resting on the smooth wall takes one sub-step per step, as in the analytic tube.
    let tail = &substeps[substeps.len() / 2..];
    let mean = tail.iter().map(|&x| x as f64).sum::<f64>() / tail.len() as f64;
    assert!(mean < 1.2, "mean sub-steps at rest {mean}");
}

#[test]
fn passive_robot_slides_smoothly_on_the_bifurcation_daughter_floor() {
    // Issue 20: meshes/bifurcation.stl (marching tetrahedra, spacing 0.26 mm), steady 3 cm/s,
    // the robot set on the floor of daughter 1 (centerline plane z = 1.5 mm, daughter radius
    // 1.191 mm: floor at z = 0.309 mm) 2 mm past the junction, sliding downstream over many
    // facets. After 0.1 s of settling: the contact force's standard deviation ≤ 2 % of the
    // apparent weight, its maximum ≤ 1.05 W, never zero (no airborne rows), and fewer than 1.2
    // sub-steps per step on average. W_a = V(ρ − ρ_f)g (eq. 11–12) from Table I.
    let (a, rd, zc): (f64, f64, f64) = (35f64.to_radians(), 1.5e-3 / 2f64.cbrt(), 1.5e-3);
    let along = 2.0e-3;
    let start = Vec3::new(
        12e-3 + along * a.cos(),
        along * a.sin(),
        zc - rd + 250e-6 + 5e-6,
    );
    let mut s = crate::common::sim(&format!(
        "[anatomy]\nkind = \"mesh\"\nfile = \"{}\"\n[flow]\nv_mean = 0.03\nv_pulse = 0.0\n\
         [task]\nduration = 0.5\ntarget = \"auto\"\nstart = [{}, {}, {}]\n",
        repo_mesh("bifurcation.stl"),
        start.x,
        start.y,
        start.z
    ));
    let pi = std::f64::consts::PI;
    let r = 250e-6_f64;
    let w = 4.0 / 3.0 * pi * r.powi(3) * (0.8 * 7500.0 + 0.2 * 1500.0 - 1060.0) * 9.81;
    let (mut forces, mut substeps, mut xs) = (Vec::new(), Vec::new(), Vec::new());
    while !s.done() {
        let out = s.step(Vec3::zeros()).unwrap();
        let (t, sub, p) = (out.t, out.substeps, out.position);
        if t > 0.1 {
            forces.push(s.data().forces[endonav::forces::Law::Contact].norm());
            substeps.push(sub as f64);
            xs.push(p);
        }
    }
    assert!(forces.len() > 1000, "left early: {} rows", forces.len());
    let n = forces.len() as f64;
    let mean = forces.iter().sum::<f64>() / n;
    let std = (forces.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / n).sqrt();
    let max = forces.iter().cloned().fold(0.0, f64::max);
    let airborne = forces.iter().filter(|&&f| f == 0.0).count();
    let mean_sub = substeps.iter().sum::<f64>() / n;
    let travelled = (xs[xs.len() - 1] - xs[0]).norm();
    eprintln!(
        "bifurcation daughter: F_c mean {:.4} W, std {:.3} % W, max {:.4} W, airborne {airborne}, \
         sub-steps {mean_sub:.3}, slid {:.2} mm (~{:.0} facets)",
        mean / w,
        100.0 * std / w,
        max / w,
        travelled * 1e3,
        travelled / 0.26e-3
    );
    assert!(
        travelled > 1e-3,
        "did not slide over many facets: {travelled} m"
    );
    assert!(std <= 0.02 * w, "std {std} N vs W {w} N");
    assert!(max <= 1.05 * w, "max {max} N vs W {w} N");
    assert_eq!(airborne, 0, "airborne rows");
    assert!(mean_sub < 1.2, "mean sub-steps {mean_sub}");
}

#[test]
fn red_cells_stay_inside_the_stenosis_mesh_wall() {
    // Issue 20: 150 cells (scale 10: bounding radius a = 39 µm; density 5000 kg/m³, so that
    // they sediment at ~2 mm/s, reach the floor and slide into the converging throat) carried
    // at 0.1 m/s through meshes/stenosis.stl (50 % stenosis, throat radius 0.75 mm). They meet
    // the anatomy's own (smooth) wall, so after every step no body centre (the simulated
    // states and the positions obstacles.csv writes) is outside the mesh lumen, checked
    // against the exact facets of an independently loaded copy (no smooth wall), nor beyond
    // an opening. The check is not vacuous: bodies do touch the wall (a centre comes within
    // 1.2 a of the exact wall; the flow's streamlines keep ρ/R, docs/flow.md, so only the
    // sedimented ones do).
    let file = repo_mesh("stenosis.stl");
    let mut s = crate::common::sim(&format!(
        "[anatomy]\nkind = \"mesh\"\nfile = \"{file}\"\n[flow]\nv_pulse = 0.0\n\
         [task]\nduration = 0.1\ntarget = \"auto\"\n\
         [obstacles]\ncount = 150\nscale = 10.0\ndensity = 5000.0\nwindow = 0.0\nseed = 5\n"
    ));
    let exact = VesselMesh::load(Path::new(&file), Units::M).unwrap();
    assert!(exact.smooth().is_none());
    let a = 10.0 * 3.9e-6;
    let (mut worst, mut rows) = (f64::INFINITY, 0);
    let mut cache = WallCache::default();
    while !s.done() {
        s.step(Vec3::zeros()).unwrap();
        // The simulated states and what obstacles.csv writes (extrapolated to the robot's t).
        let states = s.obstacle_world().unwrap().states().to_vec();
        for o in s.obstacles().iter().chain(&states) {
            let d = exact.query(&o.position, &mut cache).distance;
            assert!(
                d >= 0.0 && !exact.exited(&o.position),
                "body {} at {:?} (v {:?}, t {}, robot {:?}) is outside the lumen: exact wall \
                 distance {d} m",
                o.id,
                o.position,
                o.velocity,
                s.data().t,
                s.data().position
            );
            worst = worst.min(d);
            rows += 1;
        }
    }
    eprintln!("stenosis cells: {rows} body rows, nearest centre {worst:e} m from the exact wall");
    assert!(worst < 1.2 * a, "no body touched the wall: {worst} m");
}

#[test]
fn bench_anatomy_prints_mesh_and_tube_steps_per_second_as_json() {
    // The schema of issue 20; the numbers are speeds (not asserted beyond being positive).
    let dir = crate::common::tempdir();
    let out = crate::common::run_in(
        dir.path(),
        &[
            "bench",
            "--anatomy",
            &repo_mesh("cylinder.stl"),
            "--scenario",
            "lateral",
            "--seconds",
            "0.05",
            "--json",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v["scenarios"].as_array().unwrap();
    assert_eq!(rows.len(), 1);
    assert_eq!(rows[0]["name"], "lateral");
    assert!(rows[0]["anatomy_steps_per_second"].as_f64().unwrap() > 0.0);
    assert!(rows[0]["tube_steps_per_second"].as_f64().unwrap() > 0.0);
    // Every step takes at least one sub-step (src/integrate/substeps.rs: 1 in free flight).
    for key in ["anatomy_substeps_per_step", "tube_substeps_per_step"] {
        let n = rows[0][key].as_f64().unwrap();
        assert!(n.is_finite() && n >= 1.0, "{key} = {n}");
    }
    // Bad input: exit code 2, nothing on stdout.
    let bad = crate::common::run_in(dir.path(), &["bench", "--anatomy", "missing.stl"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(bad.stdout.is_empty());
    let units = crate::common::run_in(dir.path(), &["bench", "--units", "mm"]);
    assert_eq!(units.status.code(), Some(2));
}

#[test]
fn mesh_check_reports_both_wall_models_against_the_analytic_cylinder() {
    // meshes/cylinder.stl is the paper's tube as 64-gon rings (R = 1.5 mm, axis y = 0,
    // z = 1.5 mm along x): the facets' gap error is at most the sagitta R(1 − cos(π/64)) =
    // 1.807 µm (reached at the midpoints of ring edges, which the samples include), their
    // normal error the facet half-angle π/64; the smooth wall must stay within its stated
    // bound and turn its normal far less.
    let dir = crate::common::tempdir();
    let out = crate::common::run_in(
        dir.path(),
        &[
            "mesh",
            "check",
            &repo_mesh("cylinder.stl"),
            "--against",
            "cylinder",
            "--radius",
            "0.0015",
            "--axis",
            "0,0,0.0015,1,0,0",
            "--json",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f = |a: &str, b: &str| v[a][b].as_f64().unwrap();
    let sagitta = 1.5e-3 * (1.0 - (std::f64::consts::PI / 64.0).cos());
    let facets = f("facets", "delta_max_m");
    assert!(
        facets <= 1.001 * sagitta && facets > 0.9 * sagitta,
        "facets {facets}"
    );
    // (binary STL: single-precision vertices tilt a facet by ~1e-6 rad)
    let half_angle = std::f64::consts::PI / 64.0;
    let facet_angle = f("facets", "angle_max_rad");
    assert!(
        facet_angle <= 1.001 * half_angle && facet_angle > 0.9 * half_angle,
        "facet angle {facet_angle}"
    );
    let smooth = f("smooth", "delta_max_m");
    assert!(
        smooth <= v["bound_delta_m"].as_f64().unwrap(),
        "smooth {smooth}"
    );
    assert!(smooth < facets);
    assert!(f("smooth", "angle_max_rad") < 0.1 * f("facets", "angle_max_rad"));
    assert!(v["samples"].as_u64().unwrap() > 1000);
    // Bad input: exit code 2.
    let bad = crate::common::run_in(dir.path(), &["mesh", "check", "missing.stl"]);
    assert_eq!(bad.status.code(), Some(2));
    let stray = crate::common::run_in(
        dir.path(),
        &["mesh", "check", &repo_mesh("cylinder.stl"), "--radius", "1"],
    );
    assert_eq!(stray.status.code(), Some(2));
}

#[test]
fn smooth_wall_answers_do_not_depend_on_the_cache_history() {
    // The per-robot lists (`geometry::wall::smooth`: the vertex list within `margin` of where
    // it was collected, and the short list filtered from it) only skip vertices of zero
    // weight, and the blend sums the rest in index order: a query through a cache carried
    // along a path (lists built elsewhere, reused) must give the same sample, bit for bit,
    // as a query through a fresh cache (lists built at the point itself). The path slides
    // along the floor of meshes/bifurcation.stl's daughter at the rest height of the paper's
    // robot (r = 250 µm, Table I) in 2 µm steps, over many facets, and climbs off the wall.
    let mut mesh = VesselMesh::load(Path::new(&repo_mesh("bifurcation.stl")), Units::M).unwrap();
    mesh.set_smooth(BAND);
    let smooth = mesh.smooth().unwrap();
    let (a, rd, zc): (f64, f64, f64) = (35f64.to_radians(), 1.5e-3 / 2f64.cbrt(), 1.5e-3);
    let dir = Vec3::new(a.cos(), a.sin(), 0.0);
    let start = Vec3::new(12e-3, 0.0, zc) + dir * 1e-3;
    let mut carried = WallCache::default();
    let (mut checked, mut facets_cache) = (0, WallCache::default());
    for k in 0..3000 {
        let along = start + dir * (2e-6 * k as f64);
        // The floor below the daughter's centerline, then 250 µm above it, rising to 0.6 mm.
        let floor = mesh.query_facets(&(along - Vec3::z() * (0.7 * rd)), &mut facets_cache);
        let h = 250e-6
            + if k > 2000 {
                0.35e-3 * (k - 2000) as f64 / 1000.0
            } else {
                0.0
            };
        let p = floor.closest + floor.normal * h;
        let fresh = smooth.query(&p, &mut WallCache::default());
        let moving = smooth.query(&p, &mut carried);
        assert_eq!(fresh, moving, "at step {k}, {p:?}");
        checked += fresh.is_some() as usize;
    }
    // Not vacuous: the smooth wall answered along the path.
    assert!(checked > 2500, "{checked}");
}
