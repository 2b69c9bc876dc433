//! Hand tools: screwdriver, shovel, knife, hammer. Each stands along the z axis, working end up
//! for the knife, screwdriver and hammer, blade down for the shovel.

use super::common::*;
use crate::blueprint::{Blueprint, Draw, Parts};
use crate::latent::{Modality::Grasp, PartKind as K, Term};
use crate::sdf::{Node, build::*};
use glam::{Quat, Vec2, Vec3};

/// Local (x across, y along) to the world: y becomes z and the extrusion axis becomes -y.
fn stand_up(n: Node, offset: Vec3) -> Node {
    n.transform(Quat::from_rotation_x(std::f32::consts::FRAC_PI_2), offset)
}

pub fn screwdriver(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let grip = p.add("grip", K::Grip);
    let shaft = p.add("shaft", K::Shaft);
    let tip = p.add("tip", K::Tip);
    let stubby = d.chance("stubby", 0.15);
    let lg = if stubby {
        d.range("grip_mm", 45.0, 65.0)
    } else {
        d.range("grip_mm", 80.0, 125.0)
    };
    let r = if stubby {
        d.range("grip_radius_mm", 14.0, 18.0)
    } else {
        d.range("grip_radius_mm", 11.0, 17.0)
    };
    let ls = if stubby {
        d.range("shaft_mm", 20.0, 40.0)
    } else {
        d.range("shaft_mm", 60.0, 200.0)
    };
    let rs = d.range("shaft_radius_mm", 2.5, 4.5);
    let bulge = d.range("grip_bulge", 0.0, 0.12);
    let mut prof = vec![Vec2::new(0.0, 0.0)];
    let n = 20;
    for i in 0..=n {
        let t = i as f32 / n as f32;
        let z = lg * t;
        let butt = (t / 0.08).min(1.0);
        let front = if t > 0.75 {
            1.0 - (t - 0.75) / 0.25 * 0.45
        } else {
            1.0
        };
        let w = (1.0 - (1.0 - butt).powi(2)).sqrt().max(0.35)
            * front
            * (1.0 + bulge * (std::f32::consts::PI * t).sin());
        prof.push(Vec2::new(r * w, z));
    }
    prof.push(Vec2::new(0.0, lg));
    let mut grip_node = lathe(prof, grip);
    if d.chance("fluted", 0.6) {
        let flutes = d.count("flutes", 5, 8);
        let fr = d.range("flute_radius_mm", 2.0, 3.5);
        for k in 0..flutes {
            let a = std::f32::consts::TAU * k as f32 / flutes as f32;
            let (s, c) = a.sin_cos();
            let off = Vec3::new(c, s, 0.0) * (r + fr * 0.45);
            grip_node = grip_node.subtract(
                capsule(
                    off + Vec3::Z * (lg * 0.15),
                    off + Vec3::Z * (lg * 0.7),
                    fr,
                    grip,
                ),
                1.0,
            );
        }
    }
    let ferrule = cylinder(
        v3(0.0, 0.0, lg - 3.0),
        v3(0.0, 0.0, lg + 6.0),
        (r * 0.5).max(rs + 2.0),
        1.0,
        shaft,
    );
    let z_tip = lg + ls;
    let tip_len = d.range("tip_mm", 7.0, 12.0);
    let shaft_node = cylinder(
        v3(0.0, 0.0, lg),
        v3(0.0, 0.0, z_tip - tip_len + 1.0),
        rs,
        0.3,
        shaft,
    );
    let tip_node = if d.chance("flat_tip", 0.5) {
        cone(
            v3(0.0, 0.0, z_tip - tip_len),
            v3(0.0, 0.0, z_tip - rs * 0.3),
            rs,
            rs * 0.3,
            tip,
        )
        .intersect(rbox(
            v3(0.0, 0.0, z_tip - tip_len * 0.5),
            v3(rs * 1.2, rs * 0.5, tip_len * 0.5 + 1.0),
            0.2,
            tip,
        ))
    } else {
        cone(
            v3(0.0, 0.0, z_tip - tip_len),
            v3(0.0, 0.0, z_tip - 0.6),
            rs,
            0.6,
            tip,
        )
    };
    let root = smooth(1.5, vec![grip_node, ferrule, shaft_node, tip_node]);
    p.term(
        grip,
        Grasp,
        Term::Middle {
            from: Vec3::ZERO,
            to: v3(0.0, 0.0, lg),
            amount: 0.1,
        },
    );
    p.base(shaft, Grasp, 0.32);
    p.term(
        shaft,
        Grasp,
        Term::Ramp {
            from: v3(0.0, 0.0, lg),
            to: v3(0.0, 0.0, z_tip),
            amount: -0.2,
        },
    );
    let voxel = (rs / 3.0).clamp(0.7, 1.2);
    p.finish(root, mesh_options(voxel, 5000))
}

pub fn shovel(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let blade = p.add("blade", K::Blade);
    let step = p.add("step", K::Rim);
    let socket = p.add("socket", K::Shaft);
    let shaft = p.add("shaft", K::Grip);
    let grip = p.add("grip", K::Handle);
    let lb = d.range("blade_length_mm", 220.0, 320.0);
    let wb = d.range("blade_width_mm", 170.0, 260.0);
    let t = d.range("blade_mm", 5.0, 7.0);
    let pointed = d.chance("pointed", 0.6);
    // Blade outline in (x across, y along), tip at y = 0.
    let mut outline = Vec::new();
    let n = 12;
    if pointed {
        for i in 0..=n {
            let a = i as f32 / n as f32;
            let y = lb * 0.45 * a;
            outline.push(Vec2::new(wb * 0.5 * a.sqrt().min(1.0), y));
        }
        outline.push(Vec2::new(wb * 0.5, lb));
        outline.push(Vec2::new(-wb * 0.5, lb));
        for i in (1..=n).rev() {
            let a = i as f32 / n as f32;
            outline.push(Vec2::new(-wb * 0.5 * a.sqrt(), lb * 0.45 * a));
        }
    } else {
        outline = rounded_rect(wb, lb, d.range("corner_mm", 15.0, 45.0));
        for q in &mut outline {
            q.y += lb * 0.5;
        }
    }
    let curve = d.range("blade_curve_radius_mm", 220.0, 500.0);
    let flat = stand_up(extrude(outline, 80.0, 0.0, blade), Vec3::ZERO);
    let bent = shell(
        t,
        cylinder(
            v3(0.0, curve, -50.0),
            v3(0.0, curve, lb + 50.0),
            curve,
            0.0,
            blade,
        ),
    );
    let blade_node = flat.intersect(bent);
    let step_node = capsule(
        v3(-wb * 0.5 + 8.0, 0.5 * t, lb),
        v3(wb * 0.5 - 8.0, 0.5 * t, lb),
        d.range("step_radius_mm", 4.0, 6.0),
        step,
    );
    let socket_node = cone(
        v3(0.0, 8.0, lb * 0.55),
        v3(0.0, 4.0, lb + 90.0),
        26.0,
        19.0,
        socket,
    );
    let ls = d.range("shaft_mm", 650.0, 1050.0);
    let rs = d.range("shaft_radius_mm", 15.0, 19.0);
    let z_top = lb + ls;
    let shaft_node = cylinder(v3(0.0, 4.0, lb + 60.0), v3(0.0, 4.0, z_top), rs, 3.0, shaft);
    let gw = d.range("grip_width_mm", 100.0, 140.0);
    let grip_node = match d.pick("grip_style", 3) {
        0 => {
            let gh = d.range("grip_height_mm", 110.0, 150.0);
            let top = z_top + gh;
            let pts = vec![
                v3(0.0, 4.0, z_top - 20.0),
                v3(-gw * 0.45, 4.0, z_top + gh * 0.55),
                v3(-gw * 0.5, 4.0, top),
                v3(gw * 0.5, 4.0, top),
                v3(gw * 0.45, 4.0, z_top + gh * 0.55),
                v3(0.0, 4.0, z_top - 20.0),
            ];
            smooth(
                8.0,
                vec![
                    tube(pts, vec![rs * 0.75; 6], grip),
                    capsule(
                        v3(-gw * 0.42, 4.0, top),
                        v3(gw * 0.42, 4.0, top),
                        rs * 0.95,
                        grip,
                    ),
                ],
            )
        }
        1 => capsule(
            v3(-gw * 0.55, 4.0, z_top + rs * 0.4),
            v3(gw * 0.55, 4.0, z_top + rs * 0.4),
            rs * 0.95,
            grip,
        ),
        _ => ellipsoid(
            v3(0.0, 4.0, z_top + 10.0),
            v3(rs * 1.35, rs * 1.35, 35.0),
            grip,
        ),
    };
    let root = union(vec![
        smooth(6.0, vec![blade_node, socket_node, step_node]),
        smooth(10.0, vec![shaft_node, grip_node]),
    ]);
    // Picked up by the grip or the middle of the shaft, not the blade (paper figure 5, left).
    p.base(grip, Grasp, 0.9);
    p.base(shaft, Grasp, 0.7);
    p.term(
        shaft,
        Grasp,
        Term::Middle {
            from: v3(0.0, 0.0, lb + 60.0),
            to: v3(0.0, 0.0, z_top),
            amount: 0.14,
        },
    );
    p.base(socket, Grasp, 0.28);
    let voxel = (t / 2.7).clamp(1.8, 2.6);
    p.finish(root, mesh_options(voxel, 7000))
}

pub fn knife(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let grip = p.add("grip", K::Grip);
    let bolster = p.add("bolster", K::Shaft);
    let blade = p.add("blade", K::Blade);
    let style = d.pick("style", 3); // chef, bread, paring
    let (lb, hb) = match style {
        0 => (
            d.range("blade_length_mm", 160.0, 240.0),
            d.range("blade_height_mm", 38.0, 55.0),
        ),
        1 => (
            d.range("blade_length_mm", 190.0, 260.0),
            d.range("blade_height_mm", 25.0, 34.0),
        ),
        _ => (
            d.range("blade_length_mm", 70.0, 110.0),
            d.range("blade_height_mm", 16.0, 24.0),
        ),
    };
    let lh = d.range("handle_length_mm", 95.0, 135.0) * if style == 2 { 0.8 } else { 1.0 };
    let hh = d.range("handle_height_mm", 18.0, 26.0);
    let ht = d.range("handle_thickness_mm", 12.0, 18.0);
    let bt = d.range("blade_mm", 2.6, 3.4);
    let spine = hh * 0.5 - d.range("spine_drop_mm", 0.0, 3.0);
    let mut outline = vec![
        Vec2::new(spine, -2.0),
        Vec2::new(spine, lb * if style == 1 { 0.97 } else { 0.8 }),
    ];
    let n = 16;
    for i in 0..=n {
        let t = i as f32 / n as f32;
        // From the tip back to the heel along the edge.
        let y = lb * (1.0 - t);
        let rise = if style == 1 {
            (1.0 - t).powi(6) * 0.8
        } else {
            (1.0 - t).powf(2.2)
        };
        let x = spine - hb * (1.0 - rise).max(0.06);
        outline.push(Vec2::new(x, y));
    }
    outline.push(Vec2::new(spine - hb, -2.0));
    let blade_node = extrude(outline, bt * 0.5, bt * 0.3, blade);
    let mut handle_outline = rounded_rect(hh, lh, hh * d.range("handle_round", 0.25, 0.45));
    for q in &mut handle_outline {
        q.y -= lh * 0.5;
        // A slight belly under the grip.
        q.x -= 1.5 * (std::f32::consts::PI * (-q.y / lh)).sin() * (q.x < 0.0) as u8 as f32;
    }
    let mut handle_parts = vec![extrude(handle_outline, ht * 0.5, ht * 0.3, grip)];
    if d.chance("rivets", 0.6) {
        for k in 0..3 {
            let y = -lh * (0.2 + 0.3 * k as f32);
            handle_parts.push(cylinder(
                v3(0.0, y, -ht * 0.5 - 0.6),
                v3(0.0, y, ht * 0.5 + 0.6),
                2.8,
                0.4,
                grip,
            ));
        }
    }
    let mut nodes = vec![union(handle_parts), blade_node];
    if d.chance("bolster", 0.4) {
        nodes.push(rbox(
            v3(0.0, 3.0, 0.0),
            v3(hh * 0.5 + 1.0, 7.0, ht * 0.4),
            3.0,
            bolster,
        ));
    }
    let root = stand_up(smooth(2.0, nodes), v3(0.0, 0.0, lh));
    p.term(
        grip,
        Grasp,
        Term::Middle {
            from: Vec3::ZERO,
            to: v3(0.0, 0.0, lh),
            amount: 0.1,
        },
    );
    p.base(bolster, Grasp, 0.42);
    p.term(
        blade,
        Grasp,
        Term::Ramp {
            from: v3(0.0, 0.0, lh),
            to: v3(0.0, 0.0, lh + lb),
            amount: -0.03,
        },
    );
    let voxel = (bt / 3.4).clamp(0.7, 1.0);
    p.finish(root, mesh_options(voxel, 5000))
}

pub fn hammer(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let grip = p.add("grip", K::Grip);
    let handle = p.add("handle", K::Shaft);
    let head = p.add("head", K::ToolHead);
    let face = p.add("face", K::ToolHead);
    let claw = p.add("claw", K::Tip);
    let l = d.range("handle_mm", 230.0, 360.0);
    let r0 = d.range("handle_radius_mm", 12.0, 16.0);
    let handle_node = smooth(
        20.0,
        vec![cone(
            v3(0.0, 0.0, 5.0),
            v3(0.0, 0.0, l),
            r0,
            r0 * 0.75,
            handle,
        )],
    );
    let grip_len = l * d.range("grip_share", 0.3, 0.5);
    let grip_node = smooth(
        10.0,
        vec![
            cone(
                v3(0.0, 0.0, 4.0),
                v3(0.0, 0.0, grip_len),
                r0 * 1.15 + 1.5,
                r0 * 0.95 + 1.5,
                grip,
            ),
            ellipsoid(
                v3(0.0, 0.0, l * 0.12),
                v3(r0 * 1.3, r0 * 1.15, l * 0.14),
                grip,
            ),
        ],
    );
    let style = d.pick("style", 3); // claw, ball-peen, mallet
    let zh = l + 5.0;
    let head_node = match style {
        0 | 1 => {
            let rh = d.range("head_radius_mm", 11.0, 15.0);
            let lf = d.range("face_reach_mm", 40.0, 60.0);
            let body = cylinder(v3(-35.0, 0.0, zh), v3(lf, 0.0, zh), rh, 2.0, head);
            let face_node = cylinder(
                v3(lf - 8.0, 0.0, zh),
                v3(lf + 8.0, 0.0, zh),
                rh * 1.2,
                2.5,
                face,
            );
            let back = if style == 0 {
                let reach = d.range("claw_reach_mm", 55.0, 80.0);
                let drop = d.range("claw_drop_mm", 15.0, 40.0);
                let prong = |y: f32| {
                    let pts = bezier(
                        v3(-30.0, y, zh),
                        v3(-30.0 - reach * 0.6, y, zh + 4.0),
                        v3(-30.0 - reach, y * 1.4, zh - drop),
                        8,
                    );
                    tube(pts, taper(9, rh * 0.7, 2.5), claw)
                };
                union(vec![prong(rh * 0.45), prong(-rh * 0.45)])
            } else {
                sphere(
                    v3(-42.0, 0.0, zh),
                    rh * d.range("peen_size", 1.0, 1.3),
                    claw,
                )
            };
            smooth(3.0, vec![body, face_node, back])
        }
        _ => {
            let rm = d.range("mallet_radius_mm", 26.0, 40.0);
            let lm = d.range("mallet_length_mm", 90.0, 140.0);
            union(vec![
                cylinder(
                    v3(-lm * 0.5, 0.0, zh + rm * 0.5),
                    v3(lm * 0.5, 0.0, zh + rm * 0.5),
                    rm,
                    4.0,
                    head,
                ),
                cylinder(
                    v3(lm * 0.5 - 2.0, 0.0, zh + rm * 0.5),
                    v3(lm * 0.5 + 3.0, 0.0, zh + rm * 0.5),
                    rm - 2.0,
                    2.0,
                    face,
                ),
            ])
        }
    };
    let root = smooth(4.0, vec![union(vec![handle_node, grip_node]), head_node]);
    // Held near the end of the handle, less towards the head.
    p.base(grip, Grasp, 0.8);
    p.term(
        grip,
        Grasp,
        Term::Ramp {
            from: v3(0.0, 0.0, grip_len),
            to: Vec3::ZERO,
            amount: 0.12,
        },
    );
    p.base(handle, Grasp, 0.5);
    p.term(
        handle,
        Grasp,
        Term::Ramp {
            from: v3(0.0, 0.0, grip_len),
            to: v3(0.0, 0.0, l),
            amount: -0.2,
        },
    );
    p.base(face, Grasp, 0.12);
    let voxel = 0.9;
    p.finish(root, mesh_options(voxel, 5000))
}
