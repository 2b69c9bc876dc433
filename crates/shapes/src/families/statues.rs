//! Statues for the touch modality: a standing person, a dog and a sitting rabbit, each on a
//! pedestal resting on z = 0, facing -y (the person) or +x (the animals).

use super::common::*;
use crate::blueprint::{Blueprint, Draw, Parts};
use crate::latent::{Modality::Touch, PartKind as K, Term};
use crate::sdf::{Node, PartId, build::*};
use glam::{Quat, Vec3};

/// A pedestal of height `h` under a footprint of radius `r`: a cylinder or a box.
fn pedestal(d: &mut Draw, r: f32, h: f32, part: PartId) -> Node {
    if d.chance("round_pedestal", 0.5) {
        cylinder(Vec3::ZERO, v3(0.0, 0.0, h), r, 2.5, part)
    } else {
        let a = d.range("pedestal_aspect", 0.6, 1.0);
        rbox(v3(0.0, 0.0, h * 0.5), v3(r, r * a, h * 0.5), 2.5, part)
    }
}

/// Jitters a point by up to `amount` mm in each axis.
fn jitter(d: &mut Draw, name: &str, p: Vec3, amount: f32) -> Vec3 {
    p + v3(
        d.range(name, -amount, amount),
        d.range(name, -amount, amount),
        d.range(name, -amount, amount),
    )
}

/// The touch model of a head: the prior plus a ramp that peaks at the top of the head.
fn head_ramp(p: &mut Parts, head: PartId, chin: Vec3, top: Vec3) {
    p.term(
        head,
        Touch,
        Term::Ramp {
            from: chin,
            to: top,
            amount: 0.25,
        },
    );
}

pub fn human(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let bottom = p.add("bottom", K::Bottom);
    let stand = p.add("pedestal", K::Stand);
    let foot = p.add("feet", K::Foot);
    let leg = p.add("legs", K::Limb);
    let torso = p.add("torso", K::Torso);
    let belly = p.add("belly", K::Belly);
    let arm = p.add("arms", K::Limb);
    let hand = p.add("hands", K::Hand);
    let head = p.add("head", K::Head);
    let face = p.add("nose", K::Mouth);
    let ear = p.add("ears", K::Ear);
    let hf = d.range("figure_mm", 150.0, 240.0);
    let s = hf / 8.0; // one head height
    let ph = d.range("pedestal_mm", 12.0, 28.0);
    let stance = s * d.range("stance", 0.2, 0.55);
    let girth = d.range("girth", 0.85, 1.2);
    let robe = d.chance("robe", 0.25);
    let z = |u: f32| ph + u * s;
    let pr = s * d.range("pedestal_radius", 1.6, 2.3);
    let mut nodes = vec![pedestal(d, pr, ph, stand)];
    let mut body = Vec::new();
    for sx in [-1.0f32, 1.0] {
        let hip = v3(sx * 0.42 * s, 0.0, z(4.0));
        let knee = jitter(
            d,
            "knee",
            v3(sx * (stance * 0.8 + 0.1 * s), -0.08 * s, z(2.1)),
            0.12 * s,
        );
        let ankle = v3(sx * stance, 0.0, z(0.32));
        body.push(cone(hip, knee, 0.42 * s * girth, 0.3 * s, leg));
        body.push(cone(knee, ankle, 0.3 * s, 0.2 * s, leg));
        body.push(ellipsoid(
            v3(sx * stance, -0.28 * s, z(0.1)),
            v3(0.22 * s, 0.5 * s, 0.17 * s),
            foot,
        ));
    }
    body.push(ellipsoid(
        v3(0.0, 0.0, z(4.2)),
        v3(0.78 * s * girth, 0.47 * s * girth, 0.55 * s),
        torso,
    ));
    body.push(ellipsoid(
        v3(0.0, -0.04 * s, z(4.85)),
        v3(0.68 * s * girth, 0.5 * s * girth, 0.65 * s),
        torso,
    ));
    body.push(ellipsoid(
        v3(0.0, 0.0, z(5.7)),
        v3(0.85 * s, 0.47 * s, 0.85 * s),
        torso,
    ));
    if robe {
        body.push(cone(
            v3(0.0, 0.0, z(4.4)),
            v3(0.0, 0.0, z(0.9)),
            0.8 * s * girth,
            1.05 * s * girth,
            torso,
        ));
    }
    body.push(cone(
        v3(0.0, 0.0, z(6.3)),
        v3(0.0, 0.0, z(7.0)),
        0.24 * s,
        0.2 * s,
        torso,
    ));
    let turn = d.range("head_turn_deg", -25.0, 25.0).to_radians();
    let hc = v3(0.0, 0.0, z(7.45));
    let rot = Quat::from_rotation_z(turn);
    let mut head_nodes = vec![ellipsoid(Vec3::ZERO, v3(0.4 * s, 0.46 * s, 0.53 * s), head)];
    if d.chance("hat", 0.25) {
        head_nodes.push(cylinder(
            v3(0.0, 0.0, 0.3 * s),
            v3(0.0, 0.0, 0.4 * s),
            0.75 * s,
            0.05 * s,
            head,
        ));
        head_nodes.push(cylinder(
            v3(0.0, 0.0, 0.3 * s),
            v3(0.0, 0.0, 0.85 * s),
            0.4 * s,
            0.1 * s,
            head,
        ));
    } else if d.chance("bun", 0.3) {
        head_nodes.push(sphere(v3(0.0, 0.25 * s, 0.4 * s), 0.22 * s, head));
    }
    head_nodes.push(ellipsoid(
        v3(0.0, -0.45 * s, -0.05 * s),
        v3(0.07 * s, 0.11 * s, 0.12 * s),
        face,
    ));
    for sx in [-1.0f32, 1.0] {
        head_nodes.push(ellipsoid(
            v3(sx * 0.4 * s, 0.02 * s, 0.0),
            v3(0.06 * s, 0.11 * s, 0.15 * s),
            ear,
        ));
    }
    body.push(smooth(0.06 * s, head_nodes).transform(rot, hc));
    let pose = d.pick("arm_pose", 4); // hanging, hands on hips, waving, holding forward
    for sx in [-1.0f32, 1.0] {
        let shoulder = v3(sx * 0.95 * s, 0.0, z(6.2));
        let (elbow, wrist) = match (pose, sx > 0.0) {
            (1, _) => (
                v3(sx * 1.6 * s, 0.15 * s, z(5.0)),
                v3(sx * 0.85 * s, -0.05 * s, z(4.35)),
            ),
            (2, true) => (v3(1.55 * s, 0.0, z(7.0)), v3(1.65 * s, -0.15 * s, z(8.2))),
            (3, _) => (
                v3(sx * 1.05 * s, -0.3 * s, z(4.9)),
                v3(sx * 0.55 * s, -1.15 * s, z(4.95)),
            ),
            _ => (
                v3(sx * 1.12 * s, 0.05 * s, z(4.9)),
                v3(sx * 1.18 * s, -0.1 * s, z(3.85)),
            ),
        };
        let elbow = jitter(d, "elbow", elbow, 0.12 * s);
        let wrist = jitter(d, "wrist", wrist, 0.12 * s);
        body.push(cone(shoulder, elbow, 0.23 * s * girth, 0.18 * s, arm));
        body.push(cone(elbow, wrist, 0.18 * s, 0.13 * s, arm));
        let dir = (wrist - elbow).normalize();
        body.push(
            ellipsoid(Vec3::ZERO, v3(0.13 * s, 0.1 * s, 0.24 * s), hand)
                .transform(Quat::from_rotation_arc(Vec3::Z, dir), wrist + dir * 0.2 * s),
        );
    }
    // The figure stands in its pedestal, blended so the two are one solid.
    nodes.push(smooth(0.12 * s, body));
    let root = smooth(0.08 * s, nodes);
    head_ramp(&mut p, head, v3(0.0, 0.0, z(6.95)), v3(0.0, 0.0, z(8.0)));
    p.base(arm, Touch, 0.4);
    p.base(leg, Touch, 0.28);
    let belly_z = (z(4.3), z(5.3));
    p.finish_with(
        root,
        mesh_options((0.13 * s / 3.2).clamp(0.8, 1.2), 8000),
        move |q, part| {
            if part == stand && q.z < 0.8 {
                bottom
            } else if part == torso && q.y < -0.25 * s && q.z > belly_z.0 && q.z < belly_z.1 {
                belly
            } else {
                part
            }
        },
    )
}

pub fn dog(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let bottom = p.add("bottom", K::Bottom);
    let stand = p.add("base", K::Stand);
    let torso = p.add("torso", K::Torso);
    let belly = p.add("belly", K::Belly);
    let leg = p.add("legs", K::Limb);
    let paw = p.add("paws", K::Foot);
    let head = p.add("head", K::Head);
    let mouth = p.add("muzzle", K::Mouth);
    let ear = p.add("ears", K::Ear);
    let tail = p.add("tail", K::Tail);
    let l = d.range("length_mm", 140.0, 230.0);
    let s = l / 10.0;
    let bh = d.range("base_mm", 10.0, 20.0);
    let sitting = d.chance("sitting", 0.35);
    let leg_len = s * d.range("leg_length", 0.8, 1.25);
    let girth = d.range("girth", 0.85, 1.2);
    let z0 = bh;
    let mut body = Vec::new();
    let (head_c, belly_z, chest, belly_x);
    if !sitting {
        let zb = z0 + 4.4 * leg_len;
        chest = v3(2.2 * s, 0.0, zb + 0.4 * s);
        body.push(ellipsoid(
            v3(0.0, 0.0, zb),
            v3(3.2 * s, 1.25 * s * girth, 1.3 * s * girth),
            torso,
        ));
        body.push(ellipsoid(
            chest,
            v3(1.4 * s, 1.2 * s * girth, 1.55 * s * girth),
            torso,
        ));
        let stride = d.range("stride", -0.4, 0.4) * s;
        for (x, y, st) in [
            (2.1, 0.65, 1.0),
            (2.1, -0.65, -1.0),
            (-2.3, 0.7, -1.0),
            (-2.3, -0.7, 1.0),
        ] {
            let top = v3(x * s, y * s, zb - 0.2 * s);
            let foot = v3(x * s + st * stride, y * s * 1.05, z0 + 0.35 * s);
            let knee = (top + foot) * 0.5 + v3(if x < 0.0 { -0.3 * s } else { 0.15 * s }, 0.0, 0.0);
            body.push(cone(top, knee, 0.5 * s * girth, 0.33 * s, leg));
            body.push(cone(knee, foot, 0.33 * s, 0.28 * s, leg));
            body.push(ellipsoid(
                foot + v3(0.25 * s, 0.0, -0.18 * s),
                v3(0.5 * s, 0.33 * s, 0.25 * s),
                paw,
            ));
        }
        head_c = chest + v3(1.3 * s, 0.0, d.range("head_height", 1.6, 2.6) * s);
        belly_z = zb - 0.55 * s;
        belly_x = f32::MIN;
        let tail_base = v3(-3.05 * s, 0.0, zb + 0.4 * s);
        let up = d.range("tail_up", -0.6, 1.0);
        let pts = bezier(
            tail_base,
            tail_base + v3(-0.9 * s, 0.0, 0.6 * s),
            tail_base + v3(-1.4 * s, 0.0, (1.2 + up * 1.2) * s),
            8,
        );
        body.push(tube(pts, taper(9, 0.3 * s, 0.17 * s), tail));
    } else {
        let hip = v3(-1.3 * s, 0.0, z0 + 1.6 * s);
        chest = v3(0.8 * s, 0.0, z0 + 3.7 * s * leg_len.sqrt() / s.sqrt());
        body.push(cone(hip, chest, 1.2 * s * girth, 1.0 * s * girth, torso));
        for sy in [-1.0f32, 1.0] {
            body.push(ellipsoid(
                v3(-1.1 * s, sy * 0.95 * s, z0 + 1.25 * s),
                v3(1.35 * s, 0.5 * s, 1.05 * s),
                leg,
            ));
            body.push(ellipsoid(
                v3(0.1 * s, sy * 1.1 * s, z0 + 0.2 * s),
                v3(0.8 * s, 0.35 * s, 0.28 * s),
                paw,
            ));
            let top = chest + v3(0.3 * s, sy * 0.6 * s, -0.6 * s);
            let foot = v3(1.4 * s, sy * 0.6 * s, z0 + 0.35 * s);
            body.push(cone(top, foot, 0.42 * s, 0.3 * s, leg));
            body.push(ellipsoid(
                foot + v3(0.25 * s, 0.0, -0.18 * s),
                v3(0.5 * s, 0.33 * s, 0.25 * s),
                paw,
            ));
        }
        head_c = chest + v3(0.8 * s, 0.0, d.range("head_height", 1.8, 2.6) * s);
        belly_z = z0 + 2.4 * s;
        belly_x = -0.2 * s;
        let tail_base = hip + v3(-1.3 * s, 0.0, -0.6 * s);
        let pts = bezier(
            tail_base,
            tail_base + v3(-0.6 * s, 0.8 * s, -0.5 * s),
            tail_base + v3(0.2 * s, 1.6 * s, -0.9 * s),
            8,
        );
        body.push(tube(pts, taper(9, 0.3 * s, 0.17 * s), tail));
    }
    body.push(cone(
        chest + v3(0.4 * s, 0.0, 0.6 * s),
        head_c - v3(0.3 * s, 0.0, 0.2 * s),
        0.75 * s * girth,
        0.55 * s,
        torso,
    ));
    let hr = s * d.range("head_size", 0.85, 1.05);
    body.push(ellipsoid(head_c, v3(hr * 1.1, hr * 0.9, hr), head));
    let snout = d.range("snout", 0.8, 1.5) * s;
    let m0 = head_c + v3(0.5 * s, 0.0, -0.3 * s);
    let m1 = m0 + v3(snout, 0.0, -0.1 * s);
    body.push(cone(m0, m1, 0.5 * s, 0.34 * s, mouth));
    body.push(sphere(m1 + v3(0.25 * s, 0.0, 0.12 * s), 0.2 * s, mouth));
    let floppy = d.chance("floppy_ears", 0.5);
    for sy in [-1.0f32, 1.0] {
        if floppy {
            body.push(
                ellipsoid(Vec3::ZERO, v3(0.3 * s, 0.14 * s, 0.65 * s), ear).transform(
                    Quat::from_rotation_x(sy * 0.3),
                    head_c + v3(-0.2 * s, sy * 0.75 * hr, -0.2 * s),
                ),
            );
        } else {
            body.push(cone(
                head_c + v3(-0.15 * s, sy * 0.45 * s, 0.6 * hr),
                head_c + v3(-0.25 * s, sy * 0.6 * s, 0.6 * hr + 0.95 * s),
                0.32 * s,
                0.12 * s,
                ear,
            ));
        }
    }
    let reach = if sitting { 2.4 * s } else { 4.2 * s };
    let root = smooth(
        0.08 * s,
        vec![
            pedestal(d, reach, bh, stand).translate(v3(
                if sitting { 0.0 } else { 0.3 * s },
                0.0,
                0.0,
            )),
            smooth(0.25 * s, body),
        ],
    );
    head_ramp(
        &mut p,
        head,
        head_c - v3(0.0, 0.0, hr),
        head_c + v3(0.0, 0.0, hr),
    );
    p.base(mouth, Touch, 0.72);
    p.base(tail, Touch, 0.68);
    p.base(ear, Touch, 0.62);
    p.base(torso, Touch, 0.28);
    p.base(leg, Touch, 0.3);
    p.finish_with(
        root,
        mesh_options((0.17 * s / 3.0).clamp(0.8, 1.3), 8000),
        move |q, part| {
            if part == stand && q.z < 0.8 {
                bottom
            } else if part == torso && q.z < belly_z && q.x > belly_x {
                belly
            } else {
                part
            }
        },
    )
}

pub fn rabbit(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let bottom = p.add("bottom", K::Bottom);
    let stand = p.add("base", K::Stand);
    let torso = p.add("torso", K::Torso);
    let belly = p.add("belly", K::Belly);
    let head = p.add("head", K::Head);
    let mouth = p.add("muzzle", K::Mouth);
    let ear = p.add("ears", K::Ear);
    let paw = p.add("front_paws", K::Hand);
    let foot = p.add("hind_feet", K::Foot);
    let tail = p.add("tail", K::Tail);
    let h = d.range("height_mm", 110.0, 200.0);
    let s = h / 10.0;
    let bh = d.range("base_mm", 8.0, 18.0);
    let z0 = bh;
    let plump = d.range("plumpness", 0.85, 1.2);
    let mut body = vec![
        ellipsoid(
            v3(-0.5 * s, 0.0, z0 + 2.4 * s),
            v3(2.5 * s * plump, 1.9 * s * plump, 2.3 * s),
            torso,
        ),
        ellipsoid(
            v3(0.8 * s, 0.0, z0 + 3.6 * s),
            v3(1.4 * s, 1.3 * s * plump, 1.8 * s),
            torso,
        ),
    ];
    let lift = d.range("head_lift", -0.3, 0.5) * s;
    let head_c = v3(1.6 * s, 0.0, z0 + 6.1 * s + lift);
    let hr = s * d.range("head_size", 1.0, 1.25);
    body.push(ellipsoid(head_c, v3(hr * 1.15, hr * 0.95, hr), head));
    // The neck joins head and chest whatever the head's lift.
    body.push(cone(
        v3(0.9 * s, 0.0, z0 + 4.6 * s),
        head_c - v3(0.1 * s, 0.0, 0.3 * hr),
        0.9 * s,
        0.7 * s,
        torso,
    ));
    for sy in [-1.0f32, 1.0] {
        body.push(sphere(
            head_c + v3(0.85 * hr, sy * 0.35 * s, -0.35 * s),
            0.45 * s,
            mouth,
        ));
    }
    body.push(sphere(head_c + v3(1.2 * hr, 0.0, -0.1 * s), 0.2 * s, mouth));
    let ear_len = s * d.range("ear_length", 2.6, 3.8);
    let back = d.range("ear_back_deg", 0.0, 35.0).to_radians();
    let flop = d.chance("flopped_ear", 0.25);
    for sy in [-1.0f32, 1.0] {
        let splay = sy * d.range("ear_splay_deg", 5.0, 20.0).to_radians();
        let mut rot = Quat::from_rotation_y(-back) * Quat::from_rotation_x(-splay);
        if flop && sy > 0.0 {
            rot = Quat::from_rotation_x(-1.7) * Quat::from_rotation_y(-0.3);
        }
        let base = head_c + v3(-0.3 * s, sy * 0.45 * s, 0.75 * hr);
        let e = ellipsoid(
            v3(0.0, 0.0, ear_len * 0.5),
            v3(0.42 * s, 0.2 * s, ear_len * 0.55),
            ear,
        );
        body.push(e.transform(rot, base));
    }
    for sy in [-1.0f32, 1.0] {
        body.push(cone(
            v3(1.3 * s, sy * 0.6 * s, z0 + 3.0 * s),
            v3(1.7 * s, sy * 0.6 * s, z0 + 0.5 * s),
            0.4 * s,
            0.3 * s,
            torso,
        ));
        body.push(ellipsoid(
            v3(1.9 * s, sy * 0.6 * s, z0 + 0.22 * s),
            v3(0.6 * s, 0.3 * s, 0.3 * s),
            paw,
        ));
        body.push(ellipsoid(
            v3(-0.3 * s, sy * 1.35 * s * plump, z0 + 0.28 * s),
            v3(1.5 * s, 0.45 * s, 0.38 * s),
            foot,
        ));
    }
    body.push(sphere(
        v3(-2.95 * s * plump, 0.0, z0 + 1.7 * s),
        0.6 * s,
        tail,
    ));
    let root = smooth(
        0.08 * s,
        vec![pedestal(d, 3.4 * s, bh, stand), smooth(0.3 * s, body)],
    );
    head_ramp(
        &mut p,
        head,
        head_c - v3(0.0, 0.0, hr),
        head_c + v3(0.0, 0.0, hr),
    );
    p.term(
        ear,
        Touch,
        Term::Ramp {
            from: head_c,
            to: head_c + v3(0.0, 0.0, ear_len + hr),
            amount: 0.1,
        },
    );
    p.base(mouth, Touch, 0.72);
    p.base(tail, Touch, 0.68);
    p.base(ear, Touch, 0.62);
    p.base(paw, Touch, 0.62);
    p.base(torso, Touch, 0.28);
    let chest_x = 0.8 * s;
    p.finish_with(
        root,
        mesh_options((0.2 * s / 3.0).clamp(0.8, 1.3), 7000),
        move |q, part| {
            if part == stand && q.z < 0.8 {
                bottom
            } else if part == torso && q.x > chest_x && q.z < z0 + 3.2 * s {
                belly
            } else {
                part
            }
        },
    )
}
