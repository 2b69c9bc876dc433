//! Mesh checks: the report `tactile info` prints, and the facts later stages depend on
//! (voxelizing needs a closed surface, unfolding a manifold one).

use crate::components::connected_components;
use crate::normals::{face_height, surface_area};
use crate::topology::{Edges, UnionFind};
use crate::volume::signed_volume_of;
use crate::weld::weld_exact_map;
use crate::{Aabb, Mesh, bounding_box};
use std::collections::HashSet;
use std::fmt;

/// Settings for [`check_mesh`].
#[derive(Clone, Debug)]
pub struct CheckOptions {
    /// A face is degenerate when its smallest height (twice its area over its longest edge) is
    /// below `degenerate_height_ratio * diagonal`, where `diagonal` is the bounding-box diagonal.
    /// Default 1e-7: about the precision of f32 coordinates.
    pub degenerate_height_ratio: f64,
    /// How many example edges and vertices to list per problem. Default 10.
    pub max_examples: usize,
}

impl Default for CheckOptions {
    fn default() -> Self {
        CheckOptions {
            degenerate_height_ratio: 1e-7,
            max_examples: 10,
        }
    }
}

/// One connected component of the surface.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ComponentReport {
    pub faces: usize,
    /// Every edge of the component has exactly two faces.
    pub closed: bool,
    /// Signed volume in mm³ (meaningful when closed).
    pub volume_mm3: f64,
}

/// Everything [`check_mesh`] found, as a user-readable report (`Display`) or JSON (`Serialize`).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CheckReport {
    pub vertices: usize,
    pub faces: usize,
    pub edges: usize,
    /// Vertices at exactly the same position as an earlier vertex (a weld merges them).
    pub duplicate_vertices: usize,
    /// Vertices no face uses.
    pub unreferenced_vertices: usize,
    /// Faces that name the same vertex twice.
    pub collapsed_faces: usize,
    /// Faces with three distinct vertices but (almost) zero area: needles and caps.
    pub zero_area_faces: usize,
    /// Faces with the same three vertices as an earlier face (either winding).
    pub duplicate_faces: usize,
    /// Edges with one face.
    pub boundary_edges: usize,
    /// Edges with more than two faces.
    pub non_manifold_edges: usize,
    /// Vertices whose faces form more than one fan (two cones touching at a tip).
    pub non_manifold_vertices: usize,
    /// Two-face edges whose faces run the same way along them (a face is flipped).
    pub inconsistent_edges: usize,
    pub consistently_oriented: bool,
    /// No boundary, non-manifold or inconsistent edges, and no collapsed faces.
    pub watertight: bool,
    pub components: Vec<ComponentReport>,
    pub closed_components: usize,
    /// Signed volume of the whole surface, mm³ (the enclosed volume when watertight and outward).
    pub volume_mm3: f64,
    pub surface_area_mm2: f64,
    pub bounds: Aabb,
    /// Example boundary edges as vertex pairs, for messages that name the edges.
    pub boundary_edge_examples: Vec<[u32; 2]>,
    pub non_manifold_edge_examples: Vec<[u32; 2]>,
}

impl CheckReport {
    /// The number of components the report lists.
    pub fn component_count(&self) -> usize {
        self.components.len()
    }
}

/// Checks a mesh. Runs in O(n log n); see [`CheckReport`] for what each count means.
pub fn check_mesh(mesh: &Mesh, options: &CheckOptions) -> CheckReport {
    let faces = &mesh.faces;
    let edges = Edges::build(faces);
    let bounds = bounding_box(&mesh.positions);
    let min_height = options.degenerate_height_ratio * bounds.diagonal() as f64;

    let duplicate_vertices =
        mesh.positions.len() - weld_exact_map(&mesh.positions).new_to_old.len();
    let mut used = vec![false; mesh.positions.len()];
    for f in faces {
        for &v in f {
            used[v as usize] = true;
        }
    }
    let unreferenced_vertices = used.iter().filter(|u| !**u).count();

    let collapsed = |f: &[u32; 3]| f[0] == f[1] || f[1] == f[2] || f[0] == f[2];
    let collapsed_faces = faces.iter().filter(|f| collapsed(f)).count();
    let zero_area_faces = (0..faces.len())
        .filter(|&f| !collapsed(&faces[f]) && face_height(mesh, f) < min_height)
        .count();
    let mut seen = HashSet::with_capacity(faces.len());
    let duplicate_faces = faces
        .iter()
        .filter(|f| {
            let mut k = **f;
            k.sort_unstable();
            !seen.insert(k)
        })
        .count();

    let mut boundary_edges = 0;
    let mut non_manifold_edges = 0;
    let mut inconsistent_edges = 0;
    let mut boundary_edge_examples = Vec::new();
    let mut non_manifold_edge_examples = Vec::new();
    for e in 0..edges.len() {
        if edges.is_degenerate(e) {
            continue;
        }
        match edges.valence(e) {
            1 => {
                boundary_edges += 1;
                if boundary_edge_examples.len() < options.max_examples {
                    boundary_edge_examples.push(edges.edges[e]);
                }
            }
            2 => {
                if !edges.is_consistent(faces, e) {
                    inconsistent_edges += 1;
                }
            }
            _ => {
                non_manifold_edges += 1;
                if non_manifold_edge_examples.len() < options.max_examples {
                    non_manifold_edge_examples.push(edges.edges[e]);
                }
            }
        }
    }

    let non_manifold_vertices = count_non_manifold_vertices(mesh, &edges);

    // Components are counted over the faces that have a surface: a collapsed face (a vertex
    // named twice) is reported above and left out here.
    let solid: Vec<[u32; 3]> = faces.iter().copied().filter(|f| !collapsed(f)).collect();
    let solid_edges = if solid.len() == faces.len() {
        edges.clone()
    } else {
        Edges::build(&solid)
    };
    let comps = connected_components(&solid, &solid_edges);
    // A component is closed when each of its edges has exactly two of its faces (a non-manifold
    // edge shared by two closed shells leaves both closed).
    let mut comp_open = vec![false; comps.count];
    let mut per_comp: Vec<u32> = Vec::new();
    for e in 0..solid_edges.len() {
        per_comp.clear();
        per_comp.extend(
            solid_edges
                .faces(e)
                .map(|f| comps.face_component[f as usize]),
        );
        per_comp.sort_unstable();
        for run in per_comp.chunk_by(|a, b| a == b) {
            if run.len() != 2 {
                comp_open[run[0] as usize] = true;
            }
        }
    }
    let solid_mesh = Mesh {
        positions: mesh.positions.clone(),
        faces: solid,
        parts: None,
    };
    let components: Vec<ComponentReport> = comps
        .faces()
        .into_iter()
        .enumerate()
        .map(|(c, list)| ComponentReport {
            faces: list.len(),
            closed: !comp_open[c],
            volume_mm3: signed_volume_of(&solid_mesh, &list),
        })
        .collect();
    let closed_components = components.iter().filter(|c| c.closed).count();
    let volume_mm3 = components.iter().map(|c| c.volume_mm3).sum();

    CheckReport {
        vertices: mesh.positions.len(),
        faces: faces.len(),
        edges: edges.len(),
        duplicate_vertices,
        unreferenced_vertices,
        collapsed_faces,
        zero_area_faces,
        duplicate_faces,
        boundary_edges,
        non_manifold_edges,
        non_manifold_vertices,
        inconsistent_edges,
        consistently_oriented: inconsistent_edges == 0,
        watertight: boundary_edges == 0
            && non_manifold_edges == 0
            && inconsistent_edges == 0
            && collapsed_faces == 0,
        components,
        closed_components,
        volume_mm3,
        surface_area_mm2: surface_area(mesh),
        bounds,
        boundary_edge_examples,
        non_manifold_edge_examples,
    }
}

/// Counts vertices whose incident faces do not form a single fan. Face corners at the same vertex
/// are joined across every non-degenerate edge they share; a vertex whose corners fall into more
/// than one group is non-manifold.
fn count_non_manifold_vertices(mesh: &Mesh, edges: &Edges) -> usize {
    let faces = &mesh.faces;
    let mut uf = UnionFind::new(faces.len() * 3);
    let corner = |f: u32, v: u32| -> Option<u32> {
        faces[f as usize]
            .iter()
            .position(|&x| x == v)
            .map(|i| f * 3 + i as u32)
    };
    for e in 0..edges.len() {
        if edges.is_degenerate(e) {
            continue;
        }
        let h = edges.half_edges(e);
        for w in h.windows(2) {
            let (f0, f1) = (w[0] / 3, w[1] / 3);
            for v in edges.edges[e] {
                if let (Some(a), Some(b)) = (corner(f0, v), corner(f1, v)) {
                    uf.union(a, b);
                }
            }
        }
    }
    let mut root_of_vertex = vec![u32::MAX; mesh.positions.len()];
    let mut bad = vec![false; mesh.positions.len()];
    for (f, face) in faces.iter().enumerate() {
        for (i, &v) in face.iter().enumerate() {
            if face[..i].contains(&v) {
                continue;
            }
            let r = uf.find((f * 3 + i) as u32);
            let slot = &mut root_of_vertex[v as usize];
            if *slot == u32::MAX {
                *slot = r;
            } else if *slot != r {
                bad[v as usize] = true;
            }
        }
    }
    bad.iter().filter(|b| **b).count()
}

fn yes(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

impl fmt::Display for CheckReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = self.bounds.size();
        writeln!(f, "vertices             {}", self.vertices)?;
        writeln!(f, "faces                {}", self.faces)?;
        writeln!(f, "edges                {}", self.edges)?;
        writeln!(
            f,
            "size                 {:.2} x {:.2} x {:.2} mm",
            s.x, s.y, s.z
        )?;
        writeln!(f, "surface area         {:.2} mm²", self.surface_area_mm2)?;
        writeln!(
            f,
            "volume               {:.2} mm³{}",
            self.volume_mm3,
            if self.watertight {
                ""
            } else {
                " (not watertight: approximate)"
            }
        )?;
        writeln!(f, "duplicate vertices   {}", self.duplicate_vertices)?;
        writeln!(f, "unreferenced verts   {}", self.unreferenced_vertices)?;
        writeln!(f, "collapsed faces      {}", self.collapsed_faces)?;
        writeln!(f, "zero-area faces      {}", self.zero_area_faces)?;
        writeln!(f, "duplicate faces      {}", self.duplicate_faces)?;
        writeln!(f, "boundary edges       {}", self.boundary_edges)?;
        writeln!(f, "non-manifold edges   {}", self.non_manifold_edges)?;
        writeln!(f, "non-manifold verts   {}", self.non_manifold_vertices)?;
        writeln!(
            f,
            "consistent winding   {}{}",
            yes(self.consistently_oriented),
            if self.consistently_oriented {
                String::new()
            } else {
                format!(
                    " ({} edges with both faces the same way)",
                    self.inconsistent_edges
                )
            }
        )?;
        writeln!(
            f,
            "components           {} ({} closed, {} open)",
            self.components.len(),
            self.closed_components,
            self.components.len() - self.closed_components
        )?;
        write!(f, "watertight           {}", yes(self.watertight))?;
        if !self.boundary_edge_examples.is_empty() {
            write!(f, "\nboundary edges at    ")?;
            for e in &self.boundary_edge_examples {
                write!(f, "{}-{} ", e[0], e[1])?;
            }
        }
        if !self.non_manifold_edge_examples.is_empty() {
            write!(f, "\nnon-manifold edges at ")?;
            for e in &self.non_manifold_edge_examples {
                write!(f, "{}-{} ", e[0], e[1])?;
            }
        }
        Ok(())
    }
}
