//! Centerline projection: the grid index against the brute force, on the shipped
//! bifurcation's exact centerline and on VMTK's aorta centerline.

use criterion::{Criterion, criterion_group, criterion_main};
use endonav::geometry::centerline::{CenterlineGraph, CenterlineIndex};
use endonav::geometry::generate::GeneratorKind;
use endonav::geometry::io::read_vmtk_centerline;
use endonav::math::Vec3;
use rand::{Rng, SeedableRng};
use std::hint::black_box;

/// Points near the centerline (within one radius), as a robot inside the lumen would be.
fn points(g: &CenterlineGraph, n: usize) -> Vec<Vec3> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    (0..n)
        .map(|_| {
            let b = &g.branches[rng.random_range(0..g.branches.len())];
            let (p, _, r) = b.at(rng.random_range(0.0..b.length()));
            p + Vec3::new(
                rng.random_range(-r..r),
                rng.random_range(-r..r),
                rng.random_range(-r..r),
            ) * 0.5
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut graphs = vec![(
        "bifurcation",
        GeneratorKind::Bifurcation
            .generate_default()
            .unwrap()
            .centerline,
    )];
    let vtp = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../shared/meshes/vmtk-test-data/aorta-centerline.vtp"
    );
    match read_vmtk_centerline(std::path::Path::new(vtp), 1e-3) {
        Ok(g) => graphs.push(("aorta_vmtk", g)),
        Err(e) => eprintln!("SKIPPED aorta: {e}"),
    }
    for (name, g) in graphs {
        let pts = points(&g, 1024);
        let index = CenterlineIndex::new(g.clone());
        c.bench_function(&format!("centerline_project_index_{name}"), |b| {
            b.iter(|| {
                pts.iter()
                    .map(|p| index.project(black_box(p)).unwrap().s)
                    .sum::<f64>()
            })
        });
        c.bench_function(&format!("centerline_project_brute_{name}"), |b| {
            b.iter(|| {
                pts.iter()
                    .map(|p| g.project(black_box(p)).unwrap().s)
                    .sum::<f64>()
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
