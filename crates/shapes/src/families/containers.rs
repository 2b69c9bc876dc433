//! Containers and vessels: mug, cup, teapot, pan, bottle, trophy. All stand on z = 0, z up.

use super::common::*;
use crate::blueprint::{Blueprint, Draw, Parts};
use crate::latent::{Modality::Grasp, PartKind as K, Term};
use crate::sdf::{Node, PartId, build::*};
use glam::{Quat, Vec2, Vec3};

/// A loop handle on the +x side of an outline between heights `zb` and `zt`.
fn side_handle(
    d: &mut Draw,
    outline: &[Vec2],
    wall: f32,
    zt: f32,
    zb: f32,
    reach: f32,
    radius: f32,
    part: PartId,
) -> Node {
    let square = d.range("handle_squareness", 2.0, 5.5);
    let skew = d.range("handle_skew", -0.15, 0.45);
    let top = Vec3::new(radius_at(outline, zt) - wall * 0.5, 0.0, zt);
    let bot = Vec3::new(radius_at(outline, zb) - wall * 0.5, 0.0, zb);
    let pts = loop_handle(top, bot, reach, square, skew);
    let radii = taper(
        pts.len(),
        radius * d.range("handle_taper", 0.95, 1.15),
        radius * 0.9,
    );
    tube(pts, radii, part)
}

/// The grasp model of a cup-like vessel with a handle: the handle's top above its middle and
/// bottom (paper section 5.1), body middles moderate.
fn handled_vessel_latent(p: &mut Parts, body: PartId, handle: PartId, zb: f32, zt: f32, h: f32) {
    p.base(handle, Grasp, 0.8);
    p.term(
        handle,
        Grasp,
        Term::Ramp {
            from: v3(0.0, 0.0, zb),
            to: v3(0.0, 0.0, zt),
            amount: 0.15,
        },
    );
    p.term(
        body,
        Grasp,
        Term::Middle {
            from: Vec3::ZERO,
            to: v3(0.0, 0.0, h),
            amount: 0.12,
        },
    );
}

pub fn mug(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let bottom = p.add("bottom", K::Bottom);
    let body = p.add("body", K::Body);
    let interior = p.add("interior", K::Interior);
    let rim = p.add("rim", K::Rim);
    let handle = p.add("handle", K::Handle);

    let h = d.range("height_mm", 78.0, 118.0);
    let rt = d.range("top_radius_mm", 34.0, 48.0);
    let (rb, bulge) = match d.pick("body_style", 3) {
        0 => (rt * d.range("bottom_ratio", 0.95, 1.02), 0.0),
        1 => (rt * d.range("bottom_ratio", 0.72, 0.9), 0.0),
        _ => (
            rt * d.range("bottom_ratio", 0.88, 1.0),
            d.range("bulge", 0.05, 0.13),
        ),
    };
    let t = d.range("wall_mm", 3.5, 6.0);
    let outline = body_outline(
        rb,
        rt,
        h - t * 0.5,
        bulge,
        d.range("foot_round_mm", 3.0, 9.0),
    );
    let zt = h * d.range("handle_top", 0.68, 0.9);
    let zb = h * d.range("handle_bottom", 0.12, 0.42);
    let reach = d.range("handle_reach_mm", 18.0, 36.0);
    let rh = d.range("handle_radius_mm", 4.0, 7.0);
    let loop_node = side_handle(d, &outline, t, zt, zb, reach, rh, handle);
    let mut root = open_vessel(
        &outline,
        t,
        vec![loop_node],
        3.0,
        Vessel {
            body,
            interior,
            rim,
        },
    );
    if d.chance("recessed_base", 0.5) {
        let r = (rb - 6.0).max(8.0);
        root = root.subtract(
            cylinder(v3(0.0, 0.0, -5.0), v3(0.0, 0.0, 1.5), r, 0.0, bottom),
            1.0,
        );
    }
    handled_vessel_latent(&mut p, body, handle, zb, zt, h);
    let voxel = (t / 3.5).clamp(0.9, 1.4);
    p.finish_with(root, mesh_options(voxel, 6000), move |q, part| {
        if part == body && q.z < 0.8 {
            bottom
        } else {
            part
        }
    })
}

pub fn cup(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let bottom = p.add("bottom", K::Bottom);
    let body = p.add("body", K::Body);
    let interior = p.add("interior", K::Interior);
    let rim = p.add("rim", K::Rim);
    let handle = p.add("handle", K::Handle);
    let foot = p.add("foot", K::Bottom);
    let teacup = d.chance("teacup", 0.7);
    let t = d.range("wall_mm", 2.8, 4.2);
    let (h, rt, rb) = if teacup {
        let rt = d.range("top_radius_mm", 38.0, 50.0);
        (
            d.range("height_mm", 50.0, 78.0),
            rt,
            rt * d.range("bottom_ratio", 0.45, 0.7),
        )
    } else {
        let rt = d.range("top_radius_mm", 32.0, 44.0);
        (
            d.range("height_mm", 85.0, 140.0),
            rt,
            rt * d.range("bottom_ratio", 0.72, 0.92),
        )
    };
    let foot_h = if teacup {
        d.range("foot_mm", 4.0, 8.0)
    } else {
        0.0
    };
    let mut outline = body_outline(
        rb,
        rt,
        h - foot_h - t * 0.5,
        if teacup {
            d.range("bulge", 0.0, 0.12)
        } else {
            0.0
        },
        5.0,
    );
    for q in &mut outline {
        q.y += foot_h;
    }
    outline[0].y = foot_h;
    let mut attach = Vec::new();
    let (mut zb, mut zt) = (0.0, h);
    if teacup {
        zt = foot_h + (h - foot_h) * d.range("handle_top", 0.75, 0.92);
        zb = foot_h + (h - foot_h) * d.range("handle_bottom", 0.25, 0.55);
        let reach = d.range("handle_reach_mm", 12.0, 24.0);
        let rh = d.range("handle_radius_mm", 3.0, 4.5);
        attach.push(side_handle(d, &outline, t, zt, zb, reach, rh, handle));
        let fr = rb * d.range("foot_ratio", 0.75, 0.95);
        attach.push(cylinder(
            v3(0.0, 0.0, 0.0),
            v3(0.0, 0.0, foot_h + 3.0),
            fr,
            1.5,
            foot,
        ));
    }
    let root = open_vessel(
        &outline,
        t,
        attach,
        2.5,
        Vessel {
            body,
            interior,
            rim,
        },
    );
    if teacup {
        handled_vessel_latent(&mut p, body, handle, zb, zt, h);
    } else {
        // A tumbler is held around its middle.
        p.term(
            body,
            Grasp,
            Term::Middle {
                from: Vec3::ZERO,
                to: v3(0.0, 0.0, h),
                amount: 0.3,
            },
        );
    }
    let voxel = (t / 3.3).clamp(0.8, 1.2);
    p.finish_with(root, mesh_options(voxel, 6000), move |q, part| {
        if (part == body || part == foot) && q.z < 0.8 {
            bottom
        } else {
            part
        }
    })
}

pub fn teapot(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let bottom = p.add("bottom", K::Bottom);
    let body = p.add("body", K::Body);
    let lid = p.add("lid", K::Lid);
    let knob = p.add("knob", K::Knob);
    let spout = p.add("spout", K::Spout);
    let handle = p.add("handle", K::Handle);

    let r = d.range("radius_mm", 55.0, 85.0);
    let h = r * d.range("height_ratio", 1.0, 1.8);
    let roundness = d.range("roundness", 0.45, 1.0);
    let rb = r * d.range("bottom_ratio", 0.55, 0.8);
    let rt = r * d.range("opening_ratio", 0.4, 0.6);
    // Profile: from the flat bottom up a rounded belly to the opening.
    let mut outline = vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(rb - 4.0, 0.0),
        Vec2::new(rb, 3.0),
    ];
    let n = 16;
    let belly = d.range("belly_height", 0.35, 0.55);
    for i in 1..=n {
        let t = i as f32 / n as f32;
        let z = 3.0 + (h - 3.0) * t;
        let s = if t < belly {
            (std::f32::consts::FRAC_PI_2 * t / belly).sin()
        } else {
            (std::f32::consts::FRAC_PI_2 * (t - belly) / (1.0 - belly)).cos()
        };
        let bulge = s.clamp(0.0, 1.0).powf(roundness);
        let base = if t < belly { rb } else { rt };
        outline.push(Vec2::new(base + (r - base) * bulge, z));
    }
    let body_node = lathe(close_on_axis(outline.clone()), body);
    let lid_t = d.range("lid_mm", 5.0, 9.0);
    let lid_node = union(vec![
        cylinder(
            v3(0.0, 0.0, h - 2.0),
            v3(0.0, 0.0, h + lid_t * 0.6),
            rt + 3.0,
            2.0,
            lid,
        ),
        ellipsoid(
            v3(0.0, 0.0, h),
            v3(
                rt * 0.95,
                rt * 0.95,
                lid_t + rt * d.range("lid_dome", 0.15, 0.45),
            ),
            lid,
        ),
    ]);
    let knob_z = h + lid_t + rt * 0.3;
    let knob_r = d.range("knob_radius_mm", 7.0, 13.0);
    let knob_node = smooth(
        3.0,
        vec![
            cylinder(
                v3(0.0, 0.0, h),
                v3(0.0, 0.0, knob_z),
                knob_r * 0.45,
                1.0,
                knob,
            ),
            ellipsoid(
                v3(0.0, 0.0, knob_z),
                v3(knob_r, knob_r, knob_r * d.range("knob_flat", 0.6, 1.0)),
                knob,
            ),
        ],
    );
    // Spout: from low on the -x side, curving up and out.
    let zs = h * d.range("spout_base", 0.2, 0.45);
    let base = Vec3::new(-radius_at(&outline, zs) + 6.0, 0.0, zs);
    let out = d.range("spout_reach_mm", 35.0, 75.0);
    let tip = Vec3::new(-r - out, 0.0, h * d.range("spout_tip", 0.75, 1.05));
    let ctrl = Vec3::new(
        -r - out * d.range("spout_bend", 0.2, 0.7),
        0.0,
        zs + (tip.z - zs) * 0.2,
    );
    let pts = bezier(base, ctrl, tip, 12);
    let spout_node = tube(
        pts.clone(),
        taper(
            pts.len(),
            d.range("spout_base_mm", 11.0, 17.0),
            d.range("spout_tip_mm", 4.5, 7.0),
        ),
        spout,
    );
    let top_handle = d.chance("top_handle", 0.25);
    let (handle_node, ha, hb);
    if top_handle {
        let span = rt + d.range("handle_span_mm", 8.0, 25.0);
        let rise = d.range("handle_rise_mm", 45.0, 80.0);
        let a = Vec3::new(span, 0.0, h - 5.0);
        let b = Vec3::new(-span, 0.0, h - 5.0);
        let pts = bezier3(
            a,
            a + Vec3::new(0.0, 0.0, rise * 1.3),
            b + Vec3::new(0.0, 0.0, rise * 1.3),
            b,
            20,
        );
        handle_node = tube(pts, vec![d.range("handle_radius_mm", 5.0, 8.0); 21], handle);
        ha = Vec3::new(0.0, 0.0, h);
        hb = Vec3::new(0.0, 0.0, h + rise);
    } else {
        let zt = h * d.range("handle_top", 0.75, 0.97);
        let zb = h * d.range("handle_bottom", 0.1, 0.35);
        let reach = d.range("handle_reach_mm", 35.0, 60.0);
        let rh = d.range("handle_radius_mm", 5.5, 9.0);
        handle_node = side_handle(d, &outline, 8.0, zt, zb, reach, rh, handle);
        ha = Vec3::new(0.0, 0.0, zb);
        hb = Vec3::new(0.0, 0.0, zt);
    }
    let root = union(vec![
        smooth(5.0, vec![body_node, spout_node, handle_node]),
        smooth(2.0, vec![lid_node, knob_node]),
    ]);
    p.base(handle, Grasp, 0.8);
    p.term(
        handle,
        Grasp,
        Term::Ramp {
            from: ha,
            to: hb,
            amount: 0.12,
        },
    );
    p.term(
        body,
        Grasp,
        Term::Middle {
            from: Vec3::ZERO,
            to: v3(0.0, 0.0, h),
            amount: 0.1,
        },
    );
    p.term(
        spout,
        Grasp,
        Term::Ramp {
            from: base,
            to: tip,
            amount: -0.07,
        },
    );
    let voxel = (r / 45.0).clamp(1.2, 1.8);
    p.finish_with(root, mesh_options(voxel, 7000), move |q, part| {
        if part == body && q.z < 0.8 {
            bottom
        } else {
            part
        }
    })
}

pub fn pan(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let bottom = p.add("bottom", K::Bottom);
    let body = p.add("body", K::Body);
    let interior = p.add("interior", K::Interior);
    let rim = p.add("rim", K::Rim);
    let handle = p.add("handle", K::Handle);
    let helper = p.add("helper_handle", K::Handle);

    let rb = d.range("bottom_radius_mm", 80.0, 130.0);
    let rt = rb * d.range("flare", 1.05, 1.25);
    let h = d.range("wall_height_mm", 30.0, 70.0);
    let t = d.range("wall_mm", 3.5, 5.0);
    let outline = body_outline(rb, rt, h, 0.0, d.range("corner_mm", 6.0, 20.0));
    let len = d.range("handle_length_mm", 140.0, 230.0);
    let tilt = d.range("handle_tilt_deg", 3.0, 22.0).to_radians();
    let hw = d.range("handle_width_mm", 20.0, 32.0);
    let hth = d.range("handle_thickness_mm", 12.0, 20.0);
    // The handle starts inside the wall at its height (a flared wall is narrower below the rim).
    let hz = h * d.range("handle_height", 0.6, 0.95);
    let attach = Vec3::new(radius_at(&outline, hz) - t * 0.5 - 2.0, 0.0, hz);
    let dir = Vec3::new(tilt.cos(), 0.0, tilt.sin());
    let mut handle_node = rbox(
        Vec3::ZERO,
        v3(len * 0.5, hw * 0.5, hth * 0.5),
        hth * 0.45,
        handle,
    )
    .transform(Quat::from_rotation_y(-tilt), attach + dir * (len * 0.5));
    if d.chance("hanging_hole", 0.5) {
        let c = attach + dir * (len - 22.0);
        handle_node = handle_node.subtract(
            cylinder(
                c - Vec3::Z * 30.0,
                c + Vec3::Z * 30.0,
                d.range("hole_mm", 5.0, 8.0),
                0.0,
                handle,
            ),
            1.0,
        );
    }
    let mut attach_nodes = vec![handle_node];
    let has_helper = d.chance("helper_handle", 0.3);
    if has_helper {
        let z = h * 0.8;
        let reach = d.range("helper_reach_mm", 25.0, 40.0);
        let half = d.range("helper_half_width_mm", 22.0, 35.0);
        let pts: Vec<Vec3> = (0..=16)
            .map(|i| {
                let a = std::f32::consts::PI * (i as f32 / 16.0 - 0.5);
                Vec3::new(-(rt - t - 1.0) - reach * a.cos(), half * a.sin(), z)
            })
            .collect();
        attach_nodes.push(tube(
            pts,
            vec![d.range("helper_radius_mm", 5.0, 7.0); 17],
            helper,
        ));
    }
    let root = open_vessel(
        &outline,
        t,
        attach_nodes,
        4.0,
        Vessel {
            body,
            interior,
            rim,
        },
    );
    // A pan is picked up by its handle, most along its middle to its end.
    p.base(handle, Grasp, 0.8);
    p.term(
        handle,
        Grasp,
        Term::Middle {
            from: attach,
            to: attach + dir * len,
            amount: 0.1,
        },
    );
    p.term(
        handle,
        Grasp,
        Term::Ramp {
            from: attach,
            to: attach + dir * len,
            amount: 0.06,
        },
    );
    p.base(helper, Grasp, 0.6);
    p.base(body, Grasp, 0.18);
    let voxel = (t / 2.8).clamp(1.2, 1.6);
    p.finish_with(root, mesh_options(voxel, 7000), move |q, part| {
        if part == body && q.z < 0.8 {
            bottom
        } else {
            part
        }
    })
}

pub fn bottle(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let bottom = p.add("bottom", K::Bottom);
    let body = p.add("body", K::Body);
    let shoulder = p.add("shoulder", K::Body);
    let neck = p.add("neck", K::Neck);
    let cap = p.add("cap", K::Cap);
    let style = d.pick("style", 3); // water, wine, soda
    let r = d.range("radius_mm", 28.0, 45.0);
    let (body_h, shoulder_h, neck_l) = match style {
        0 => (
            d.range("body_mm", 120.0, 200.0),
            d.range("shoulder_mm", 25.0, 45.0),
            d.range("neck_mm", 10.0, 25.0),
        ),
        1 => (
            d.range("body_mm", 150.0, 210.0),
            d.range("shoulder_mm", 30.0, 60.0),
            d.range("neck_mm", 60.0, 95.0),
        ),
        _ => (
            d.range("body_mm", 110.0, 170.0),
            d.range("shoulder_mm", 40.0, 70.0),
            d.range("neck_mm", 15.0, 30.0),
        ),
    };
    let rn = d.range("neck_radius_mm", 11.0, 15.5).min(r * 0.55);
    let waist = if style == 2 {
        d.range("waist", 0.05, 0.14)
    } else {
        0.0
    };
    let mut outline = vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(r - 6.0, 0.0),
        Vec2::new(r - 1.8, 1.5),
        Vec2::new(r, 6.0),
    ];
    for i in 1..=10 {
        let t = i as f32 / 10.0;
        let z = 6.0 + (body_h - 6.0) * t;
        let w = 1.0 - waist * (std::f32::consts::PI * (t * 1.6).min(1.0)).sin();
        outline.push(Vec2::new(r * w, z));
    }
    for i in 1..=10 {
        let t = i as f32 / 10.0;
        let s = 0.5 - 0.5 * (std::f32::consts::PI * t).cos();
        outline.push(Vec2::new(r + (rn - r) * s, body_h + shoulder_h * t));
    }
    let z_neck = body_h + shoulder_h;
    let z_top = z_neck + neck_l;
    outline.push(Vec2::new(rn, z_top));
    let bottle_node = lathe(close_on_axis(outline), body);
    let cap_h = d.range("cap_mm", 12.0, 24.0);
    let cap_node = cylinder(
        v3(0.0, 0.0, z_top - cap_h * 0.5),
        v3(0.0, 0.0, z_top + cap_h * 0.5),
        rn + d.range("cap_lip_mm", 1.0, 3.0),
        1.5,
        cap,
    );
    let root = union(vec![bottle_node, cap_node]);
    // Picked up around the middle of the body, or by the neck.
    p.term(
        body,
        Grasp,
        Term::Middle {
            from: Vec3::ZERO,
            to: v3(0.0, 0.0, body_h),
            amount: 0.3,
        },
    );
    p.base(shoulder, Grasp, 0.42);
    if style == 1 {
        p.base(neck, Grasp, 0.68);
    }
    let voxel = (rn / 6.5).clamp(1.2, 2.0);
    p.finish_with(root, mesh_options(voxel, 5000), move |q, part| {
        if part != body {
            part
        } else if q.z < 0.8 {
            bottom
        } else if q.z < body_h {
            body
        } else if q.z < z_neck {
            shoulder
        } else {
            neck
        }
    })
}

pub fn trophy(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let bottom = p.add("bottom", K::Bottom);
    let stand = p.add("stand", K::Stand);
    let stem = p.add("stem", K::Neck);
    let body = p.add("body", K::Body);
    let interior = p.add("interior", K::Interior);
    let rim = p.add("rim", K::Rim);
    let handle = p.add("handle", K::Handle);
    let base_h = d.range("base_mm", 15.0, 35.0);
    let base_w = d.range("base_width_mm", 60.0, 110.0);
    let square = d.chance("square_base", 0.5);
    let mut nodes = Vec::new();
    if square {
        nodes.push(rbox(
            v3(0.0, 0.0, base_h * 0.5),
            v3(base_w * 0.5, base_w * 0.5, base_h * 0.5),
            2.0,
            stand,
        ));
    } else {
        nodes.push(cylinder(
            Vec3::ZERO,
            v3(0.0, 0.0, base_h),
            base_w * 0.5,
            2.5,
            stand,
        ));
    }
    let step_h = d.range("step_mm", 0.0, 15.0);
    let mut z0 = base_h;
    if step_h > 4.0 {
        z0 += step_h;
        nodes.push(cylinder(
            v3(0.0, 0.0, base_h - 1.0),
            v3(0.0, 0.0, base_h + step_h),
            base_w * 0.32,
            2.0,
            stand,
        ));
    }
    let stem_h = d.range("stem_mm", 30.0, 80.0);
    let stem_r = d.range("stem_radius_mm", 6.0, 11.0);
    let stem_node = smooth(
        4.0,
        vec![
            cone(
                v3(0.0, 0.0, z0 - 2.0),
                v3(0.0, 0.0, z0 + stem_h + 4.0),
                stem_r * 1.6,
                stem_r,
                stem,
            ),
            sphere(
                v3(0.0, 0.0, z0 + stem_h * d.range("knot", 0.35, 0.65)),
                stem_r * d.range("knot_size", 1.3, 2.0),
                stem,
            ),
        ],
    );
    let z1 = z0 + stem_h;
    let rt = d.range("bowl_radius_mm", 40.0, 70.0);
    let bowl_h = d.range("bowl_mm", 50.0, 95.0);
    let wall = d.range("wall_mm", 3.0, 4.5);
    let mut outline = vec![Vec2::new(0.0, 0.0)];
    let shape = d.range("bowl_shape", 0.6, 1.0);
    for i in 1..=32 {
        let t = i as f32 / 32.0;
        let s = (t * std::f32::consts::FRAC_PI_2).sin().powf(shape);
        outline.push(Vec2::new(rt * s, bowl_h * t * t * 0.5 + bowl_h * 0.5 * t));
        if i == 1 {
            outline[1].x = outline[1].x.max(stem_r);
        }
    }
    for q in &mut outline {
        q.y += z1;
    }
    let zt = z1 + bowl_h * d.range("handle_top", 0.75, 0.95);
    let zb = z1 + bowl_h * d.range("handle_bottom", 0.15, 0.45);
    let reach = d.range("handle_reach_mm", 18.0, 40.0);
    let rh = d.range("handle_radius_mm", 4.5, 7.0);
    let one = side_handle(d, &outline, wall, zt, zb, reach, rh, handle);
    let bowl = open_vessel(
        &outline,
        wall,
        vec![stem_node, mirror_x(one)],
        3.0,
        Vessel {
            body,
            interior,
            rim,
        },
    );
    nodes.push(bowl);
    let root = union(nodes);
    p.base(handle, Grasp, 0.82);
    p.term(
        handle,
        Grasp,
        Term::Ramp {
            from: v3(0.0, 0.0, zb),
            to: v3(0.0, 0.0, zt),
            amount: 0.1,
        },
    );
    p.base(stem, Grasp, 0.68);
    p.base(body, Grasp, 0.35);
    let voxel = (wall / 3.0).clamp(1.0, 1.5);
    p.finish_with(root, mesh_options(voxel, 7000), move |q, part| {
        if part == stand && q.z < 0.8 {
            bottom
        } else {
            part
        }
    })
}
