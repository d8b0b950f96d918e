//! Edge topology of a welded mesh: manifold, boundary and non-manifold edges, triangle
//! neighbours, connected components, and the ordered boundary loops.

use std::collections::HashMap;

/// Edges and adjacency of a triangle mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Topology {
    /// Number of distinct undirected edges.
    pub edges: usize,
    /// Edges used by exactly one triangle (the rims of the open loops).
    pub boundary_edges: usize,
    /// Edges used by three or more triangles.
    pub non_manifold_edges: usize,
    /// For each triangle, the triangles sharing a manifold edge with it (at most 3).
    pub neighbours: Vec<Vec<u32>>,
    /// Connected component of each triangle (through manifold edges).
    pub component: Vec<u32>,
    /// Number of connected components.
    pub components: usize,
}

/// Undirected edge key.
fn key(a: u32, b: u32) -> (u32, u32) {
    if a < b { (a, b) } else { (b, a) }
}

/// The edge → triangles map.
fn edge_map(tris: &[[u32; 3]]) -> HashMap<(u32, u32), Vec<u32>> {
    let mut map: HashMap<(u32, u32), Vec<u32>> = HashMap::with_capacity(tris.len() * 2);
    for (t, tri) in tris.iter().enumerate() {
        for k in 0..3 {
            map.entry(key(tri[k], tri[(k + 1) % 3]))
                .or_default()
                .push(t as u32);
        }
    }
    map
}

/// Builds the topology of `tris`.
pub fn topology(tris: &[[u32; 3]]) -> Topology {
    let map = edge_map(tris);
    let mut topo = Topology {
        edges: map.len(),
        neighbours: vec![Vec::with_capacity(3); tris.len()],
        ..Default::default()
    };
    for faces in map.values() {
        match faces.len() {
            1 => topo.boundary_edges += 1,
            2 => {
                topo.neighbours[faces[0] as usize].push(faces[1]);
                topo.neighbours[faces[1] as usize].push(faces[0]);
            }
            _ => topo.non_manifold_edges += 1,
        }
    }
    // Components by flood fill.
    topo.component = vec![u32::MAX; tris.len()];
    let mut stack = Vec::new();
    for seed in 0..tris.len() {
        if topo.component[seed] != u32::MAX {
            continue;
        }
        let c = topo.components as u32;
        topo.components += 1;
        topo.component[seed] = c;
        stack.push(seed as u32);
        while let Some(t) = stack.pop() {
            for &n in &topo.neighbours[t as usize] {
                if topo.component[n as usize] == u32::MAX {
                    topo.component[n as usize] = c;
                    stack.push(n);
                }
            }
        }
    }
    topo
}

/// The boundary loops as ordered vertex lists, each following its triangles' edge direction
/// (for a consistently wound mesh, every loop then runs the same way relative to the surface).
///
/// Where two loops touch at one vertex the walk takes the first unused edge; a chain that
/// cannot close is returned as it is.
pub fn boundary_loops(tris: &[[u32; 3]]) -> Vec<Vec<u32>> {
    let map = edge_map(tris);
    // Directed boundary half-edges a → b, as their single triangle runs them.
    let mut next: HashMap<u32, Vec<u32>> = HashMap::new();
    let mut starts = Vec::new();
    for tri in tris {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if map.get(&key(a, b)).is_some_and(|f| f.len() == 1) {
                next.entry(a).or_default().push(b);
                starts.push(a);
            }
        }
    }
    let mut loops = Vec::new();
    for s in starts {
        if next.get(&s).is_none_or(|v| v.is_empty()) {
            continue;
        }
        let mut lp = vec![s];
        let mut cur = s;
        while let Some(b) = next.get_mut(&cur).and_then(|v| v.pop()) {
            if b == s {
                break;
            }
            lp.push(b);
            cur = b;
        }
        loops.push(lp);
    }
    loops
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn open_strip_has_one_ordered_boundary_loop() {
        // A square of two triangles: 5 edges, 4 on the boundary, one loop of 4 vertices.
        let tris = [[0, 1, 2], [0, 2, 3]];
        let t = topology(&tris);
        assert_eq!((t.edges, t.boundary_edges, t.non_manifold_edges), (5, 4, 0));
        assert_eq!(t.components, 1);
        let loops = boundary_loops(&tris);
        assert_eq!(loops.len(), 1);
        assert_eq!(loops[0].len(), 4);
    }

    #[test]
    fn three_triangles_on_one_edge_are_non_manifold() {
        let t = topology(&[[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
        assert_eq!(t.non_manifold_edges, 1);
    }
}
