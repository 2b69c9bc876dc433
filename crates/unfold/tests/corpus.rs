//! The laws of a papercraft net, checked on the shared real meshes simplified to 300 and 1,000
//! faces, with an overlap check that shares no code with the unfolder's own (separating axes):
//! here every pair of pieces on a page is clipped against each other (Sutherland-Hodgman) and the
//! area of the intersection measured.
//!
//! - no two pieces (faces, tabs) on a page overlap by more than 1e-4 mm²;
//! - every face on paper is congruent to its 3D face (edge lengths within 0.1 %);
//! - every cut edge has exactly one tab, and both of its sides carry the same number;
//! - every piece lies inside its page's printable area;
//! - labels (edge numbers, island ids) do not collide: none at 300 faces, at most 2 pairs per
//!   100 labels at 1,000 faces (glyph boxes from the texts' size, turn and length alone).
//!
//! The meshes are research-only fixtures found by `testmeshes::shared` (`TACTILE_SHARED_MESHES`,
//! default `<repo>/../shared/meshes`); the test prints a note and passes when they are absent.

use glam::DVec2;
use mesh::{Mesh, Units};
use simplify::{SimplifyOptions, Target, simplify_mesh};
use std::collections::HashMap;
use unfold::{Papercraft, PapercraftOptions, PieceKind, Role, Scale, default_stocks, papercraft};

fn load(path: &std::path::Path) -> Mesh {
    let bytes = std::fs::read(path).unwrap();
    let ext = path.extension().and_then(|e| e.to_str());
    let mut m = meshio::read_canonical(&bytes, ext).unwrap().mesh;
    let u = Units::guess(&mesh::bounding_box(&m.positions));
    m.scale(u.to_mm());
    m
}

/// Area of a polygon (shoelace).
fn area(p: &[DVec2]) -> f64 {
    let mut a = 0.0;
    for i in 0..p.len() {
        a += p[i].x * p[(i + 1) % p.len()].y - p[(i + 1) % p.len()].x * p[i].y;
    }
    0.5 * a
}

/// Counter-clockwise copy of a convex polygon.
fn ccw(mut p: Vec<DVec2>) -> Vec<DVec2> {
    if area(&p) < 0.0 {
        p.reverse();
    }
    p
}

/// Sutherland-Hodgman: `subject` clipped by the convex, counter-clockwise `clip`.
fn clip(subject: &[DVec2], clip: &[DVec2]) -> Vec<DVec2> {
    let mut out = subject.to_vec();
    for i in 0..clip.len() {
        if out.is_empty() {
            break;
        }
        let (a, b) = (clip[i], clip[(i + 1) % clip.len()]);
        let side = |p: DVec2| (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
        let input = std::mem::take(&mut out);
        for j in 0..input.len() {
            let (p, q) = (input[j], input[(j + 1) % input.len()]);
            let (sp, sq) = (side(p), side(q));
            if sp >= 0.0 {
                out.push(p);
            }
            if (sp >= 0.0) != (sq >= 0.0) {
                let t = sp / (sp - sq);
                out.push(p + (q - p) * t);
            }
        }
    }
    out
}

struct Checked {
    pieces: usize,
    overlaps: Vec<(usize, usize, f64)>,
}

fn overlaps(pc: &Papercraft) -> Checked {
    let polys: Vec<(usize, Vec<DVec2>, DVec2, DVec2)> = pc
        .pieces
        .iter()
        .map(|p| {
            let v: Vec<DVec2> = p.polygon.iter().map(|q| DVec2::new(q[0], q[1])).collect();
            let lo = v.iter().fold(DVec2::splat(f64::INFINITY), |l, &q| l.min(q));
            let hi = v
                .iter()
                .fold(DVec2::splat(f64::NEG_INFINITY), |l, &q| l.max(q));
            (p.page, ccw(v), lo, hi)
        })
        .collect();
    // Sort by page then x, sweep over x.
    let mut order: Vec<usize> = (0..polys.len()).collect();
    order.sort_by(|&a, &b| {
        (polys[a].0, polys[a].2.x)
            .partial_cmp(&(polys[b].0, polys[b].2.x))
            .unwrap()
    });
    let mut found = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if polys[j].0 != polys[i].0 || polys[j].2.x > polys[i].3.x {
                break;
            }
            if polys[j].2.y > polys[i].3.y || polys[i].2.y > polys[j].3.y {
                continue;
            }
            let a = area(&clip(&polys[i].1, &polys[j].1)).abs();
            if a > 1e-4 {
                found.push((i, j, a));
            }
        }
    }
    Checked {
        pieces: polys.len(),
        overlaps: found,
    }
}

/// The box a label's glyphs cover on the page: baseline middle `at`, reading at `angle_deg`
/// clockwise (y down), `chars` characters of 0.62 em, cap height 0.72 em above the baseline
/// (a trailing dot counts as a third of a digit). Corners in order.
fn text_box(t: &unfold::drawing::Text) -> [DVec2; 4] {
    let a = t.angle_deg.to_radians();
    let u = DVec2::new(a.cos(), a.sin());
    let up = DVec2::new(a.sin(), -a.cos());
    let digits = t.text.chars().filter(|c| *c != '.').count() as f64;
    let dots = t.text.chars().filter(|c| *c == '.').count() as f64;
    let w = 0.62 * t.size_mm * (digits + dots / 3.0);
    let h = 0.72 * t.size_mm;
    let o = DVec2::new(t.at[0], t.at[1]) - 0.5 * w * u;
    [o, o + w * u, o + w * u + h * up, o + h * up]
}

/// Whether two convex quadrilaterals overlap by more than `eps` along every separating axis.
fn boxes_overlap(p: &[DVec2; 4], q: &[DVec2; 4], eps: f64) -> bool {
    for poly in [p, q] {
        for i in 0..4 {
            let e = poly[(i + 1) % 4] - poly[i];
            let n = e.perp().normalize_or_zero();
            let (mut a0, mut a1, mut b0, mut b1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
            for v in p {
                a0 = a0.min(v.dot(n));
                a1 = a1.max(v.dot(n));
            }
            for v in q {
                b0 = b0.min(v.dot(n));
                b1 = b1.max(v.dot(n));
            }
            if a1 <= b0 + eps || b1 <= a0 + eps {
                return false;
            }
        }
    }
    true
}

/// Pairs of labels (edge numbers and island ids) on one page whose glyph boxes overlap.
fn colliding_labels(pc: &Papercraft) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for page in &pc.drawing.pages {
        let labels: Vec<(&unfold::drawing::Text, [DVec2; 4])> = page
            .texts
            .iter()
            .filter(|t| matches!(t.role, Role::Number | Role::IslandId))
            .map(|t| (t, text_box(t)))
            .collect();
        for i in 0..labels.len() {
            for j in i + 1..labels.len() {
                if boxes_overlap(&labels[i].1, &labels[j].1, 0.02) {
                    out.push((labels[i].0.text.clone(), labels[j].0.text.clone()));
                }
            }
        }
    }
    out
}

fn check(name: &str, m: &Mesh, faces: usize) -> Option<String> {
    let s = match simplify_mesh(
        m,
        None,
        &SimplifyOptions {
            target: Target::Faces(faces),
            ..Default::default()
        },
    ) {
        Ok(s) => s,
        Err(simplify::SimplifyError::MoreThanInput { .. }) => return None,
        Err(e) => panic!("{name}: {e}"),
    };
    let sm = &s.mesh;
    // Saliency: a smooth function of position (height plus a ripple), so clusters are real regions.
    let b = mesh::bounding_box(&sm.positions);
    let sal: Vec<f32> = sm
        .positions
        .iter()
        .map(|p| {
            let q = (*p - b.min) / b.size().max(mesh::Vec3::splat(1e-6));
            q.z + 0.3 * (6.0 * q.x).sin()
        })
        .collect();
    let options = PapercraftOptions {
        scale: Scale::LongestSideMm(150.0),
        ..PapercraftOptions::default()
    };
    let pc = papercraft(
        sm,
        Some(&sal),
        &default_stocks(),
        &options,
        &progress::Silent,
    )
    .unwrap_or_else(|e| panic!("{name} at {faces}: {e}"));

    // Overlaps, by clipping.
    let c = overlaps(&pc);
    assert!(
        c.overlaps.is_empty(),
        "{name} at {faces}: {} overlapping pairs, first {:?} ({:?} / {:?})",
        c.overlaps.len(),
        c.overlaps[0],
        pc.pieces[c.overlaps[0].0].kind,
        pc.pieces[c.overlaps[0].1].kind
    );
    assert_eq!(pc.report.overlaps, 0);

    // Congruence.
    let scale = pc.report.scale;
    let mut faces_seen = vec![0; sm.faces.len()];
    for p in &pc.pieces {
        if let PieceKind::Face(f) = p.kind {
            faces_seen[f as usize] += 1;
            let t = sm.triangle(f as usize);
            for i in 0..3 {
                let l3 = (t[(i + 1) % 3].as_dvec3() - t[i].as_dvec3()).length() * scale;
                let (a, bb) = (p.polygon[i], p.polygon[(i + 1) % 3]);
                let l2 = ((bb[0] - a[0]).powi(2) + (bb[1] - a[1]).powi(2)).sqrt();
                assert!(
                    (l2 - l3).abs() <= 1e-3 * l3 + 1e-9,
                    "{name}: face {f} side {i}: {l2} on paper, {l3} in 3D"
                );
            }
        }
    }
    assert!(
        faces_seen.iter().all(|&n| n == 1),
        "{name}: every face appears once"
    );

    // Exactly one tab per cut edge, and matching numbers.
    let mut tabs_on: HashMap<u32, usize> = HashMap::new();
    for p in &pc.pieces {
        if let PieceKind::Tab(h) = p.kind {
            *tabs_on.entry(h).or_default() += 1;
        }
    }
    let mut text_of: HashMap<u32, Vec<&str>> = HashMap::new();
    for page in &pc.drawing.pages {
        for t in &page.texts {
            if let (Role::Number, Some(h)) = (t.role, t.side) {
                text_of.entry(h).or_default().push(&t.text);
            }
        }
    }
    // The partner side of each numbered low side: the unfolder's gluing is not consulted; the
    // two sides of an edge are the two face sides with the same vertex pair.
    let mut side_of: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
    for (f, face) in sm.faces.iter().enumerate() {
        for i in 0..3 {
            let (a, bb) = (face[i], face[(i + 1) % 3]);
            side_of
                .entry((a.min(bb), a.max(bb)))
                .or_default()
                .push((3 * f + i) as u32);
        }
    }
    for &(h, n) in &pc.edge_numbers {
        let face = sm.faces[(h / 3) as usize];
        let (a, bb) = (face[(h % 3) as usize], face[((h % 3 + 1) % 3) as usize]);
        let sides = &side_of[&(a.min(bb), a.max(bb))];
        let tab_count: usize = sides
            .iter()
            .map(|s| tabs_on.get(s).copied().unwrap_or(0))
            .sum();
        if sides.len() == 2 {
            assert_eq!(tab_count, 1, "{name}: cut edge {n} has {tab_count} tabs");
            let (t0, t1) = (&text_of[&sides[0]], &text_of[&sides[1]]);
            assert_eq!(
                (t0.len(), t1.len()),
                (1, 1),
                "{name}: edge {n}: one number per side"
            );
            assert_eq!(
                t0[0], t1[0],
                "{name}: edge {n}: both sides carry the same number"
            );
            assert!(t0[0].trim_end_matches('.') == n.to_string());
        }
    }
    assert_eq!(
        tabs_on.values().sum::<usize>(),
        pc.edge_numbers.len(),
        "{name}: tabs only on cut edges"
    );

    // Inside the printable area.
    let page = options.page;
    for p in &pc.pieces {
        for q in &p.polygon {
            assert!(
                q[0] >= page.margin_mm - 1e-6 && q[0] <= page.width_mm - page.margin_mm + 1e-6,
                "{name}: x {}",
                q[0]
            );
            assert!(
                q[1] >= page.margin_mm - 1e-6
                    && q[1] <= page.height_mm - page.margin_mm - page.legend_mm + 1e-6,
                "{name}: y {}",
                q[1]
            );
        }
    }
    // Readable labels: no two labels touch at 300 faces; at 1,000 faces, where a few spots have
    // more numbers than paper at the smallest size, at most 2 pairs per 100 labels (before the
    // labels kept clear of each other, the spatula had 206 pairs in 1,018 labels).
    let collisions = colliding_labels(&pc);
    let labels = pc
        .drawing
        .pages
        .iter()
        .flat_map(|p| &p.texts)
        .filter(|t| matches!(t.role, Role::Number | Role::IslandId))
        .count();
    let allowed = if faces <= 300 { 0 } else { labels / 50 };
    assert!(
        collisions.len() <= allowed,
        "{name} at {faces}: {} pairs of labels collide (at most {allowed} of {labels} labels), first {:?}",
        collisions.len(),
        collisions.first()
    );
    let r = &pc.report;
    // The lowest tab on paper and the length of its edge.
    let mut low: Option<(f64, f64)> = None;
    for p in &pc.pieces {
        if let PieceKind::Tab(_) = p.kind {
            let q: Vec<DVec2> = p.polygon.iter().map(|q| DVec2::new(q[0], q[1])).collect();
            let l = q[1].distance(q[0]);
            let u = (q[1] - q[0]) / l;
            let h = (q[3] - q[0])
                .perp_dot(u)
                .abs()
                .max((q[2] - q[0]).perp_dot(u).abs());
            if low.is_none_or(|(lh, _)| h < lh) {
                low = Some((h, l));
            }
        }
    }
    // No sliver tabs: every tab is at least the minimum height (cut edges left without a tab are
    // reported, and none are expected here).
    let min_h = options.tabs.min_height_mm.min(options.tabs.height_mm);
    if let Some((h, l)) = low {
        assert!(
            h >= min_h - 1e-6,
            "{name} at {faces}: a {h:.2} mm tab on a {l:.2} mm edge, below the {min_h} mm minimum"
        );
    }
    assert_eq!(
        r.edges_without_tab, 0,
        "{name} at {faces}: edges left without a tab"
    );
    Some(format!(
        "{name:28} {faces:5} faces: {:3} islands {:2} pages {:4} tabs {:5} pieces, splits {}+{}, smallest tab {:.2} mm (edge {:.2} mm), number {:.1} mm, {} label collisions {:?}",
        r.islands,
        r.pages,
        r.tabs,
        c.pieces,
        r.splits_for_tabs,
        r.splits_for_pages,
        r.smallest_tab_mm.unwrap_or(0.0),
        low.map_or(0.0, |x| x.1),
        r.smallest_number_mm.unwrap_or(0.0),
        collisions.len(),
        collisions.first()
    ))
}

#[test]
fn nets_of_the_shared_meshes_obey_the_laws() {
    let Some(dir) = testmeshes::shared::shared_meshes_dir() else {
        eprintln!("note: shared meshes not found (set TACTILE_SHARED_MESHES); skipping");
        return;
    };
    let files = testmeshes::shared::mesh_files(&dir);
    assert!(!files.is_empty());
    for f in files {
        let m = load(&f);
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        for faces in [300, 1000] {
            if let Some(line) = check(&name, &m, faces) {
                eprintln!("{line}");
            }
        }
    }
}
