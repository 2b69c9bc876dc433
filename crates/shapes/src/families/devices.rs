//! Devices people press: cell phone, game controller, laptop, alarm clock, watch, microwave.
//! Flat devices lie on z = 0 with their top face up; the microwave and alarm clock stand with
//! their front facing -y.

use super::common::*;
use crate::blueprint::{Blueprint, Draw, Parts};
use crate::latent::{Modality::Grasp, Modality::Press, PartKind as K, Term};
use crate::sdf::{Node, build::*};
use glam::{Quat, Vec2, Vec3};

/// A rounded-rectangle slab `w` x `h` (xy) from z = `z0` to `z0 + t`, edges rounded by `round`.
fn slab(w: f32, h: f32, corner: f32, z0: f32, t: f32, round: f32, part: u16) -> Node {
    extrude_rect(w, h, corner, t * 0.5, round.min(t * 0.49), part).translate(v3(
        0.0,
        0.0,
        z0 + t * 0.5,
    ))
}

pub fn phone(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let housing = p.add("housing", K::Housing);
    let screen = p.add("touchscreen", K::Touchscreen);
    let power = p.add("power_button", K::Button);
    let vol_up = p.add("volume_up", K::Button);
    let vol_down = p.add("volume_down", K::Button);
    let home = p.add("home_button", K::Button);
    let camera = p.add("camera", K::Housing);
    let l = d.range("length_mm", 128.0, 165.0);
    let w = l * d.range("aspect", 0.44, 0.52);
    let t = d.range("thickness_mm", 7.5, 10.5);
    let corner = d.range("corner_mm", 5.0, 11.0);
    let has_home = d.chance("home_button", 0.3);
    let bezel = d.range("bezel_mm", 1.8, 4.5);
    let chin = if has_home {
        d.range("chin_mm", 11.0, 16.0)
    } else {
        bezel
    };
    let body = slab(
        l,
        w,
        corner,
        0.0,
        t,
        d.range("edge_round_mm", 1.5, 3.0),
        housing,
    );
    let sl = l - bezel - chin;
    let sx = (chin - bezel) * 0.5; // screen centre shifts away from the chin (chin at -x)
    let screen_cut = extrude_rect(
        sl,
        w - 2.0 * bezel,
        (corner - bezel).max(1.0),
        2.0,
        0.0,
        screen,
    )
    .translate(v3(sx, 0.0, t + 2.0 - 0.8));
    let mut root = body.subtract(screen_cut, 0.4);
    let mut adds = Vec::new();
    if has_home {
        root = root.subtract(
            cylinder(
                v3(-l * 0.5 + chin * 0.5, 0.0, t - 0.6),
                v3(-l * 0.5 + chin * 0.5, 0.0, t + 3.0),
                chin * 0.32,
                0.0,
                home,
            ),
            0.3,
        );
    }
    let bw = d.range("button_depth_mm", 2.6, 3.4);
    let px = l * d.range("power_pos", 0.08, 0.3);
    let plen = d.range("power_length_mm", 9.0, 15.0);
    adds.push(rbox(
        v3(px, w * 0.5, t * 0.5),
        v3(plen * 0.5, 1.3, bw * 0.5),
        0.6,
        power,
    ));
    let same_side = d.chance("volume_same_side", 0.3);
    let vy = if same_side { w * 0.5 } else { -w * 0.5 };
    let vx = if same_side {
        px - plen - 20.0
    } else {
        l * d.range("volume_pos", 0.1, 0.3)
    };
    let vlen = d.range("volume_length_mm", 8.0, 13.0);
    adds.push(rbox(
        v3(vx + vlen * 0.6 + 1.5, vy, t * 0.5),
        v3(vlen * 0.5, 1.3, bw * 0.5),
        0.6,
        vol_up,
    ));
    adds.push(rbox(
        v3(vx - vlen * 0.6 - 1.5, vy, t * 0.5),
        v3(vlen * 0.5, 1.3, bw * 0.5),
        0.6,
        vol_down,
    ));
    if d.chance("camera_bump", 0.6) {
        let cw = d.range("camera_mm", 12.0, 30.0);
        adds.push(rbox(
            v3(l * 0.5 - cw * 0.5 - 6.0, w * 0.5 - cw * 0.5 - 6.0, 0.2),
            v3(cw * 0.5, cw * 0.5, 1.4),
            cw * 0.3,
            camera,
        ));
    }
    let mut all = vec![root];
    all.extend(adds);
    let root = union(all);
    // Touch screens are pressed most in their lower middle (thumb reach); the power button above
    // the volume buttons; a home button most of all.
    p.term(
        screen,
        Press,
        Term::Bump {
            center: v3(sx - sl * 0.12, 0.0, t),
            radius: sl * 0.35,
            amount: 0.1,
        },
    );
    p.base(power, Press, 0.9);
    p.base(vol_up, Press, 0.82);
    p.base(vol_down, Press, 0.79);
    p.base(home, Press, 0.95);
    p.finish(root, mesh_options(0.55, 6000))
}

pub fn controller(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let housing = p.add("housing", K::Housing);
    let grips = p.add("grips", K::Housing);
    let a = p.add("button_a", K::Button);
    let b = p.add("button_b", K::Button);
    let x = p.add("button_x", K::Button);
    let y = p.add("button_y", K::Button);
    let dpad = p.add("dpad", K::Button);
    let stick_l = p.add("stick_left", K::Stick);
    let stick_r = p.add("stick_right", K::Stick);
    let shoulder_l = p.add("shoulder_left", K::Trigger);
    let shoulder_r = p.add("shoulder_right", K::Trigger);
    let menu = p.add("menu_buttons", K::Button);
    let w = d.range("width_mm", 140.0, 165.0);
    let dpt = d.range("depth_mm", 55.0, 70.0);
    let h = d.range("height_mm", 26.0, 36.0);
    let spread = d.range("grip_spread", 0.25, 0.45);
    let grip_len = d.range("grip_length_mm", 40.0, 60.0);
    let gr = d.range("grip_radius_mm", 16.0, 22.0);
    let central = rbox(
        v3(0.0, 0.0, h * 0.5),
        v3(w * 0.36, dpt * 0.5, h * 0.5),
        h * 0.42,
        housing,
    );
    let grip = |sx: f32| {
        let top = v3(sx * w * 0.3, 0.0, h * 0.55);
        let end = top + v3(sx * grip_len * spread, -grip_len, -h * 0.15);
        cone(top, end, gr * 1.1, gr * 0.85, grips)
    };
    let body = smooth(14.0, vec![central, grip(1.0), grip(-1.0)]);
    let ps_layout = d.chance("sticks_low", 0.5);
    let cx = w * d.range("cluster_x", 0.22, 0.28);
    let cy = dpt * 0.12;
    let (lstick, dpad_c, rstick) = if ps_layout {
        (
            v3(-w * 0.11, -dpt * 0.22, 0.0),
            v3(-cx, cy, 0.0),
            v3(w * 0.11, -dpt * 0.22, 0.0),
        )
    } else {
        (
            v3(-cx, cy, 0.0),
            v3(-w * 0.1, -dpt * 0.2, 0.0),
            v3(w * 0.1, -dpt * 0.2, 0.0),
        )
    };
    let face_c = v3(cx, cy, 0.0);
    let top = |q: Vec3| surface_z(&body, q.x, q.y, h + 30.0);
    let br = d.range("button_radius_mm", 4.5, 6.0);
    let s = br * d.range("button_spacing", 1.8, 2.3);
    let mut nodes = vec![body.clone()];
    for (part, off) in [
        (y, v3(0.0, s, 0.0)),
        (b, v3(s, 0.0, 0.0)),
        (a, v3(0.0, -s, 0.0)),
        (x, v3(-s, 0.0, 0.0)),
    ] {
        let c = face_c + off;
        let z = top(c);
        nodes.push(cylinder(
            v3(c.x, c.y, z - 5.0),
            v3(c.x, c.y, z + 2.5),
            br,
            1.2,
            part,
        ));
    }
    let arm = d.range("dpad_arm_mm", 10.0, 13.0);
    let zd = top(dpad_c);
    nodes.push(union(vec![
        rbox(
            v3(dpad_c.x, dpad_c.y, zd - 1.0),
            v3(arm, 3.8, 3.5),
            1.2,
            dpad,
        ),
        rbox(
            v3(dpad_c.x, dpad_c.y, zd - 1.0),
            v3(3.8, arm, 3.5),
            1.2,
            dpad,
        ),
    ]));
    let cap = d.range("stick_cap_mm", 9.0, 12.0);
    for (c, part) in [(lstick, stick_l), (rstick, stick_r)] {
        let z = top(c);
        nodes.push(smooth(
            2.0,
            vec![
                cylinder(v3(c.x, c.y, z - 4.0), v3(c.x, c.y, z + 6.0), 6.0, 1.0, part),
                cylinder(
                    v3(c.x, c.y, z + 6.0),
                    v3(c.x, c.y, z + 10.0),
                    cap,
                    1.8,
                    part,
                ),
            ],
        ));
    }
    for (sx, part) in [(-1.0f32, shoulder_l), (1.0, shoulder_r)] {
        let c = v3(sx * w * 0.26, dpt * 0.5, h * 0.72);
        nodes.push(rbox(c, v3(14.0, 6.0, 5.0), 3.0, part));
    }
    for sx in [-1.0f32, 1.0] {
        let c = v3(sx * w * 0.07, dpt * 0.05, 0.0);
        let z = top(c);
        nodes.push(rbox(v3(c.x, c.y, z), v3(3.5, 2.2, 1.8), 0.8, menu));
    }
    let root = union(nodes);
    // Some buttons are pressed more than others (paper section 5.2): A most, then B, X, Y.
    p.base(a, Press, 0.95);
    p.base(b, Press, 0.9);
    p.base(x, Press, 0.86);
    p.base(y, Press, 0.82);
    p.base(dpad, Press, 0.84);
    p.base(stick_l, Press, 0.8);
    p.base(stick_r, Press, 0.74);
    p.base(menu, Press, 0.5);
    p.finish(root, mesh_options(0.7, 8000))
}

pub fn laptop(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let housing = p.add("housing", K::Housing);
    let keys = p.add("keys", K::Key);
    let space = p.add("space_bar", K::Key);
    let touchpad = p.add("touchpad", K::Touchpad);
    let lid = p.add("lid", K::Housing);
    let display = p.add("display", K::Display);
    let hinge = p.add("hinge", K::Housing);
    let w = d.range("width_mm", 290.0, 360.0);
    let dp = w * d.range("depth_ratio", 0.66, 0.72);
    let t = d.range("base_mm", 14.0, 20.0);
    let base = slab(w, dp, 8.0, 0.0, t, 3.0, housing);
    let pitch = d.range("key_pitch_mm", 18.0, 19.5);
    let cols = d.count("key_columns", 12, 14);
    let rows = d.count("key_rows", 4, 5);
    let key = pitch - d.range("key_gap_mm", 3.0, 4.0);
    let kb_y = dp * 0.5 - 18.0 - pitch * rows as f32 * 0.5;
    let key_node = rbox(Vec3::ZERO, v3(key * 0.5, key * 0.5, 1.9), 1.0, keys);
    let grid = repeat(Vec2::splat(pitch), cols, rows, key_node).translate(v3(0.0, kb_y, t + 0.3));
    let space_y = kb_y - pitch * (rows as f32 * 0.5 + 0.5);
    let space_node = rbox(
        v3(0.0, space_y, t + 0.3),
        v3(pitch * 2.8 - (pitch - key) * 0.5, key * 0.5, 1.9),
        1.0,
        space,
    );
    let mods = repeat(
        Vec2::splat(pitch),
        3,
        1,
        rbox(Vec3::ZERO, v3(key * 0.5, key * 0.5, 1.9), 1.0, keys),
    );
    let mod_x = pitch * 4.8;
    let tp_w = d.range("touchpad_width_mm", 85.0, 130.0);
    let tp_h = (space_y - pitch * 0.5 - 12.0 + dp * 0.5 - 12.0).min(d.range(
        "touchpad_height_mm",
        55.0,
        80.0,
    ));
    let tp_y = -dp * 0.5 + 12.0 + tp_h * 0.5;
    let tp_cut =
        extrude_rect(tp_w, tp_h, 5.0, 2.0, 0.0, touchpad).translate(v3(0.0, tp_y, t + 2.0 - 0.9));
    let lid_t = d.range("lid_mm", 5.0, 7.5);
    let lid_d = dp - 4.0;
    let open = d.range("open_deg", 95.0, 135.0).to_radians();
    let bezel = d.range("bezel_mm", 6.0, 14.0);
    let lid_local = slab(w, lid_d, 8.0, 0.0, lid_t, 2.0, lid)
        .translate(v3(0.0, -lid_d * 0.5, 0.0))
        .subtract(
            extrude_rect(
                w - 2.0 * bezel,
                lid_d - 2.0 * bezel - 6.0,
                3.0,
                2.0,
                0.0,
                display,
            )
            .translate(v3(0.0, -lid_d * 0.5 + 3.0, -2.0 + 0.9)),
            0.3,
        );
    let lid_node = lid_local.transform(
        Quat::from_rotation_x(-open),
        v3(0.0, dp * 0.5 - 3.0, t + 0.2),
    );
    let hinge_node = cylinder(
        v3(-w * 0.35, dp * 0.5 - 4.0, t),
        v3(w * 0.35, dp * 0.5 - 4.0, t),
        t * 0.45,
        1.0,
        hinge,
    );
    let root = union(vec![
        base.subtract(tp_cut, 0.4),
        grid,
        space_node,
        mods.clone().translate(v3(-mod_x, space_y, t + 0.3)),
        mods.translate(v3(mod_x, space_y, t + 0.3)),
        lid_node,
        hinge_node,
    ]);
    // Keys most in the middle of the keyboard (home row), the space bar and the touchpad most.
    p.term(
        keys,
        Press,
        Term::Bump {
            center: v3(0.0, kb_y, t),
            radius: pitch * 4.0,
            amount: 0.08,
        },
    );
    p.base(space, Press, 0.86);
    p.base(touchpad, Press, 0.86);
    p.term(
        touchpad,
        Press,
        Term::Bump {
            center: v3(0.0, tp_y, t),
            radius: tp_w * 0.35,
            amount: 0.06,
        },
    );
    p.finish(root, mesh_options_coarse(1.05, 12000, 0.9))
}

pub fn alarm_clock(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let housing = p.add("housing", K::Housing);
    let display = p.add("face", K::Display);
    let snooze = p.add("snooze_button", K::Button);
    let buttons = p.add("buttons", K::Button);
    let bells = p.add("bells", K::Housing);
    let legs = p.add("legs", K::Stand);
    let bottom = p.add("bottom", K::Bottom);
    let root = if d.chance("twin_bell", 0.5) {
        let r = d.range("radius_mm", 42.0, 65.0);
        let dp = r * d.range("depth_ratio", 0.55, 0.85);
        let leg = d.range("leg_mm", 10.0, 22.0);
        let c = v3(0.0, 0.0, r + leg);
        let body = cylinder(
            c - v3(0.0, dp * 0.5, 0.0),
            c + v3(0.0, dp * 0.5, 0.0),
            r,
            d.range("edge_round_mm", 3.0, 8.0),
            housing,
        );
        let face_cut = cylinder(
            c - v3(0.0, dp * 0.5 + 5.0, 0.0),
            c - v3(0.0, dp * 0.5 - 1.2, 0.0),
            r - d.range("rim_mm", 4.0, 8.0),
            0.0,
            display,
        );
        let mut nodes = vec![body.subtract(face_cut, 0.5)];
        // Hands.
        nodes.push(rbox(
            c - v3(0.0, dp * 0.5 - 1.5, -r * 0.2),
            v3(1.5, 1.2, r * 0.3),
            0.5,
            display,
        ));
        nodes.push(rbox(
            c - v3(-r * 0.15, dp * 0.5 - 1.5, 0.0),
            v3(r * 0.25, 1.2, 1.5),
            0.5,
            display,
        ));
        let leg_r = d.range("leg_radius_mm", 3.5, 6.0);
        let knob_r = d.range("knob_radius_mm", 4.0, 7.0);
        let br = r * d.range("bell_ratio", 0.3, 0.42);
        let ang = d.range("bell_angle_deg", 30.0, 48.0).to_radians();
        for s in [-1.0f32, 1.0] {
            let bc = c + v3(
                s * (r + br * 0.2) * ang.sin(),
                0.0,
                (r + br * 0.2) * ang.cos(),
            );
            nodes.push(sphere(bc, br, bells));
            let foot = c + v3(s * r * 0.75, 0.0, -r * 0.6);
            nodes.push(capsule(foot, v3(s * r * 0.85, 0.0, 3.0), leg_r, legs));
        }
        let sr = d.range("snooze_radius_mm", 6.0, 10.0);
        nodes.push(cylinder(
            c + v3(0.0, 0.0, r - 6.0),
            c + v3(0.0, 0.0, r + 7.0),
            sr,
            1.5,
            snooze,
        ));
        for s in [-1.0f32, 1.0] {
            nodes.push(cylinder(
                c + v3(s * r * 0.35, dp * 0.5 - 3.0, -r * 0.2),
                c + v3(s * r * 0.35, dp * 0.5 + 7.0, -r * 0.2),
                knob_r,
                1.2,
                buttons,
            ));
        }
        smooth(3.0, nodes)
    } else {
        let w = d.range("width_mm", 90.0, 150.0);
        let dp = d.range("depth_mm", 45.0, 70.0);
        let h = d.range("height_mm", 50.0, 85.0);
        let body = rbox(
            v3(0.0, 0.0, h * 0.5 + 4.0),
            v3(w * 0.5, dp * 0.5, h * 0.5),
            d.range("round_mm", 4.0, 15.0),
            housing,
        );
        let face_cut = extrude_rect(w * 0.8, h * 0.6, 4.0, 5.0, 0.0, display).transform(
            Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
            v3(0.0, -dp * 0.5 - 5.0 + 1.5, h * 0.5 + 4.0),
        );
        let mut nodes = vec![body.subtract(face_cut, 0.5)];
        let sw = w * d.range("snooze_share", 0.35, 0.6);
        nodes.push(rbox(
            v3(0.0, -dp * 0.1, h + 4.0),
            v3(sw * 0.5, 8.0, 4.0),
            2.0,
            snooze,
        ));
        let n = d.count("top_buttons", 2, 4);
        nodes.push(
            repeat(
                Vec2::new(16.0, 1.0),
                n,
                1,
                rbox(Vec3::ZERO, v3(5.0, 4.0, 3.0), 1.2, buttons),
            )
            .translate(v3(0.0, dp * 0.32, h + 4.0)),
        );
        for s in [-1.0f32, 1.0] {
            nodes.push(cylinder(
                v3(s * w * 0.38, 0.0, 0.0),
                v3(s * w * 0.38, 0.0, 6.0),
                7.0,
                1.5,
                legs,
            ));
        }
        union(nodes)
    };
    p.base(snooze, Press, 0.95);
    p.base(buttons, Press, 0.74);
    p.base(display, Press, 0.2);
    p.base(bells, Press, 0.1);
    p.finish_with(root, mesh_options(0.7, 6000), move |q, part| {
        if q.z < 0.6 && part != legs {
            bottom
        } else {
            part
        }
    })
}

pub fn watch(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let case = p.add("case", K::Case);
    let smart = d.chance("smart_watch", 0.3);
    let face = p.add("face", if smart { K::Touchscreen } else { K::Display });
    let crown = p.add("crown", K::Button);
    let pushers = p.add("pushers", K::Button);
    let strap = p.add("strap", K::Strap);
    let buckle = p.add("buckle", K::Strap);
    let rc = d.range("case_radius_mm", 17.0, 23.0);
    let tc = d.range("case_mm", 8.0, 13.0);
    let round_case = !smart && d.chance("round_case", 0.7);
    let ws = (rc * d.range("strap_ratio", 0.9, 1.1)).min(2.0 * rc - 4.0);
    let th = d.range("strap_mm", 3.0, 4.2);
    let mut nodes = Vec::new();
    let case_node = if round_case {
        cylinder(
            v3(0.0, 0.0, -tc * 0.5),
            v3(0.0, 0.0, tc * 0.5),
            rc,
            d.range("case_round_mm", 1.5, 3.5),
            case,
        )
    } else {
        rbox(
            Vec3::ZERO,
            v3(rc, rc * 1.15, tc * 0.5),
            d.range("case_round_mm", 2.5, 4.5),
            case,
        )
    };
    let face_cut = if round_case {
        cylinder(
            v3(0.0, 0.0, tc * 0.5 - 1.0),
            v3(0.0, 0.0, tc * 0.5 + 4.0),
            rc - 2.5,
            0.0,
            face,
        )
    } else {
        extrude_rect(2.0 * rc - 5.0, 2.3 * rc - 5.0, 4.0, 2.5, 0.0, face).translate(v3(
            0.0,
            0.0,
            tc * 0.5 + 1.5,
        ))
    };
    nodes.push(case_node.subtract(face_cut, 0.3));
    if !smart && d.chance("hands", 0.6) {
        nodes.push(rbox(
            v3(0.0, rc * 0.25, tc * 0.5 - 1.0),
            v3(0.8, rc * 0.35, 0.6),
            0.3,
            face,
        ));
    }
    // Lugs.
    for sy in [-1.0f32, 1.0] {
        for sx in [-1.0f32, 1.0] {
            nodes.push(rbox(
                v3(sx * (ws * 0.5 + 1.0), sy * (rc * 1.05), -tc * 0.15),
                v3(1.6, 5.0, tc * 0.3),
                0.8,
                case,
            ));
        }
    }
    let cr = d.range("crown_radius_mm", 2.3, 3.2);
    let case_edge = rc;
    nodes.push(cylinder(
        v3(case_edge - 1.0, 0.0, 0.0),
        v3(case_edge + 3.5, 0.0, 0.0),
        cr,
        0.6,
        crown,
    ));
    if d.chance("chronograph", 0.35) || smart {
        for s in [-1.0f32, 1.0] {
            let a = (s * 38.0f32).to_radians();
            let dir = v3(a.cos(), a.sin(), 0.0);
            nodes.push(cylinder(
                dir * (case_edge - 1.0),
                dir * (case_edge + 2.8),
                1.8,
                0.5,
                pushers,
            ));
        }
    }
    let style = d.pick("strap_style", 3); // loop, open loop, flat
    let z_under = -tc * 0.5 + 1.0;
    if style < 2 {
        let rr = d.range("wrist_radius_mm", 27.0, 35.0);
        let strap_center = v3(0.0, 0.0, z_under - rr);
        let ring = lathe(
            rounded_rect(th, ws, th * 0.45)
                .into_iter()
                .map(|q| q + Vec2::new(rr, 0.0))
                .collect(),
            strap,
        )
        .transform(
            Quat::from_rotation_y(std::f32::consts::FRAC_PI_2),
            strap_center,
        );
        let ring = if style == 1 {
            let gap = d.range("gap_deg", 25.0, 45.0).to_radians();
            ring.subtract(
                rbox(
                    strap_center - v3(0.0, 0.0, rr),
                    v3(ws, rr * gap.sin(), rr * 0.5),
                    0.0,
                    strap,
                ),
                0.5,
            )
        } else {
            ring
        };
        nodes.push(ring);
        if style == 0 {
            nodes.push(rbox(
                strap_center - v3(0.0, 0.0, rr),
                v3(ws * 0.5 + 2.0, 6.0, th * 0.5 + 1.5),
                1.0,
                buckle,
            ));
        }
    } else {
        let l1 = d.range("strap_length_mm", 70.0, 110.0);
        let l2 = l1 * d.range("strap_ratio2", 0.75, 1.0);
        nodes.push(rbox(
            v3(0.0, rc + l1 * 0.5 - 6.0, z_under - 0.5),
            v3(ws * 0.5, l1 * 0.5, th * 0.5),
            th * 0.45,
            strap,
        ));
        nodes.push(rbox(
            v3(0.0, -(rc + l2 * 0.5 - 6.0), z_under - 0.5),
            v3(ws * 0.5, l2 * 0.5, th * 0.5),
            th * 0.45,
            strap,
        ));
        let by = -(rc + l2 - 8.0);
        nodes.push(rbox(
            v3(0.0, by, z_under - 0.5),
            v3(ws * 0.5 + 2.5, 5.0, th * 0.5 + 1.2),
            1.2,
            buckle,
        ));
    }
    let root = smooth(1.2, nodes);
    // Grasp: near the middle of the watch, progressively less towards the strap ends (paper
    // section 5.2, figure 4).
    p.base(case, Grasp, 0.7);
    p.base(face, Grasp, 0.62);
    p.base(crown, Grasp, 0.5);
    p.base(pushers, Grasp, 0.5);
    p.base(strap, Grasp, 0.28);
    p.term(
        strap,
        Grasp,
        Term::Bump {
            center: Vec3::ZERO,
            radius: rc * 2.2,
            amount: 0.34,
        },
    );
    p.base(buckle, Grasp, 0.18);
    // Press: the buttons on the side of the watch more than anything else.
    p.base(crown, Press, 0.95);
    p.base(pushers, Press, 0.86);
    if !smart {
        p.base(face, Press, 0.22);
    }
    p.base(buckle, Press, 0.1);
    p.finish(root, mesh_options(0.45, 6000))
}

pub fn microwave(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let housing = p.add("housing", K::Housing);
    let door = p.add("door", K::Door);
    let window = p.add("window", K::Door);
    let display = p.add("display", K::Display);
    let buttons = p.add("buttons", K::Button);
    let start = p.add("start_button", K::Button);
    let dial = p.add("dial", K::Button);
    let handle = p.add("handle", K::Handle);
    let feet = p.add("feet", K::Bottom);
    let w = d.range("width_mm", 440.0, 520.0);
    let dp = d.range("depth_mm", 320.0, 400.0);
    let h = d.range("height_mm", 250.0, 310.0);
    let z0 = 8.0;
    let cab = rbox(
        v3(0.0, 0.0, z0 + h * 0.5),
        v3(w * 0.5, dp * 0.5, h * 0.5),
        d.range("round_mm", 5.0, 14.0),
        housing,
    );
    let panel_w = d.range("panel_mm", 100.0, 140.0);
    let front = -dp * 0.5;
    let door_w = w - panel_w - 25.0;
    let door_cx = -w * 0.5 + 10.0 + door_w * 0.5;
    let door_t = d.range("door_mm", 8.0, 14.0);
    let door_node = rbox(
        v3(door_cx, front - door_t * 0.5 + 2.0, z0 + h * 0.5),
        v3(door_w * 0.5, door_t * 0.5 + 2.0, h * 0.5 - 10.0),
        3.0,
        door,
    );
    let win_inset = d.range("window_inset_mm", 35.0, 55.0);
    let win_cut = rbox(
        v3(door_cx - 10.0, front - door_t - 3.0 + 2.0, z0 + h * 0.5),
        v3(
            door_w * 0.5 - win_inset,
            5.0,
            h * 0.5 - 10.0 - win_inset * 0.8,
        ),
        6.0,
        window,
    );
    let mut nodes = vec![cab, door_node.subtract(win_cut, 1.0)];
    let px = w * 0.5 - 12.0 - panel_w * 0.5;
    let panel_top = z0 + h - 30.0;
    let disp_cut = rbox(
        v3(px, front - 3.0, panel_top - 14.0),
        v3(panel_w * 0.35, 4.5, 11.0),
        2.0,
        display,
    );
    let nx = 3;
    let ny = d.count("button_rows", 3, 5);
    let pitch = Vec2::new(panel_w * 0.27, d.range("button_pitch_mm", 18.0, 24.0));
    let button = rbox(
        Vec3::ZERO,
        v3(pitch.x * 0.36, 4.0, pitch.y * 0.3),
        2.0,
        buttons,
    );
    let grid_z = panel_top - 40.0 - pitch.y * (ny as f32 - 1.0) * 0.5;
    let grid = repeat(pitch, nx, ny, button).transform(
        Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
        v3(px, front - 0.5, grid_z),
    );
    nodes.push(grid);
    let mut zlow = grid_z - pitch.y * ny as f32 * 0.5 - 10.0;
    if d.chance("dial", 0.4) {
        let r = d.range("dial_radius_mm", 16.0, 24.0);
        nodes.push(cylinder(
            v3(px, front + 3.0, zlow - r),
            v3(px, front - 14.0, zlow - r),
            r,
            3.0,
            dial,
        ));
        zlow -= 2.0 * r + 8.0;
    }
    nodes.push(rbox(
        v3(px, front - 0.5, zlow - 10.0),
        v3(panel_w * 0.38, 4.5, 9.0),
        2.5,
        start,
    ));
    let has_handle = d.chance("door_handle", 0.55);
    if has_handle {
        let hx = door_cx + door_w * 0.5 - 20.0;
        let off = d.range("handle_offset_mm", 22.0, 35.0);
        let hr = d.range("handle_radius_mm", 8.0, 12.0);
        let (zb, zt) = (z0 + h * 0.2, z0 + h * 0.8);
        nodes.push(smooth(
            4.0,
            vec![
                capsule(
                    v3(hx, front - door_t - off, zb),
                    v3(hx, front - door_t - off, zt),
                    hr,
                    handle,
                ),
                capsule(
                    v3(hx, front - door_t + 2.0, zb),
                    v3(hx, front - door_t - off, zb),
                    hr * 0.7,
                    handle,
                ),
                capsule(
                    v3(hx, front - door_t + 2.0, zt),
                    v3(hx, front - door_t - off, zt),
                    hr * 0.7,
                    handle,
                ),
            ],
        ));
    }
    for sx in [-1.0f32, 1.0] {
        for sy in [-1.0f32, 1.0] {
            nodes.push(cylinder(
                v3(sx * (w * 0.5 - 30.0), sy * (dp * 0.5 - 30.0), 0.0),
                v3(sx * (w * 0.5 - 30.0), sy * (dp * 0.5 - 30.0), z0 + 4.0),
                10.0,
                2.0,
                feet,
            ));
        }
    }
    let root = union(nodes).subtract(disp_cut, 0.5);
    // Microwave buttons draw less consensus than a controller's (paper section 5.2): all alike.
    p.base(buttons, Press, 0.86);
    p.base(start, Press, if has_handle { 0.9 } else { 0.95 });
    p.base(dial, Press, 0.8);
    p.base(handle, Press, 0.35);
    p.base(display, Press, 0.18);
    p.base(window, Press, 0.08);
    p.finish(root, mesh_options_coarse(1.4, 10000, 0.9))
}
