//! Fixtures: desk lamp (stands on z = 0) and door handle (the door is the plane z = 0, the
//! handle sticks out towards +z, the lever along +x).

use super::common::*;
use crate::blueprint::{Blueprint, Draw, Parts};
use crate::latent::{Modality::Grasp, PartKind as K, Term};
use crate::sdf::build::*;
use glam::{Quat, Vec3};

pub fn desk_lamp(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let bottom = p.add("bottom", K::Bottom);
    let stand = p.add("base", K::Stand);
    let switch = p.add("switch", K::Button);
    let arm = p.add("arm", K::Arm);
    let joint = p.add("joint", K::Arm);
    let shade = p.add("shade", K::Shade);
    let inside = p.add("shade_inside", K::Interior);
    let rim = p.add("shade_rim", K::Rim);
    let bulb = p.add("bulb", K::Bulb);
    let bh = d.range("base_mm", 14.0, 26.0);
    let round_base = d.chance("round_base", 0.6);
    let br = d.range("base_radius_mm", 55.0, 90.0);
    let base = if round_base {
        cylinder(Vec3::ZERO, v3(0.0, 0.0, bh), br, 5.0, stand)
    } else {
        rbox(
            v3(0.0, 0.0, bh * 0.5),
            v3(br, br * d.range("base_aspect", 0.7, 1.0), bh * 0.5),
            5.0,
            stand,
        )
    };
    let sw = cylinder(
        v3(br * 0.45, -br * 0.3, bh - 3.0),
        v3(br * 0.45, -br * 0.3, bh + 5.0),
        7.0,
        2.0,
        switch,
    );
    let ar = d.range("arm_radius_mm", 5.0, 8.0);
    let p0 = v3(-br * 0.45, 0.0, bh);
    let l1 = d.range("lower_arm_mm", 150.0, 260.0);
    let l2 = d.range("upper_arm_mm", 130.0, 230.0);
    let a1 = d.range("lower_angle_deg", -10.0, 35.0).to_radians();
    let a2 = d.range("upper_angle_deg", 60.0, 115.0).to_radians();
    let p1 = p0 + v3(a1.sin(), 0.0, a1.cos()) * l1;
    let p2 = p1 + v3(a2.sin(), 0.0, a2.cos()) * l2;
    let style = d.pick("arm_style", 3); // articulated, gooseneck, stem
    let arm_node = match style {
        0 => {
            let jr = ar * d.range("joint_ratio", 1.4, 1.9);
            smooth(
                3.0,
                vec![
                    capsule(p0, p1, ar, arm),
                    capsule(p1, p2, ar, arm),
                    cylinder(p0 - v3(0.0, jr, 0.0), p0 + v3(0.0, jr, 0.0), jr, 2.0, joint),
                    cylinder(p1 - v3(0.0, jr, 0.0), p1 + v3(0.0, jr, 0.0), jr, 2.0, joint),
                ],
            )
        }
        1 => {
            let pts = bezier(p0, p1 + v3(0.0, 0.0, l2 * 0.2), p2, 16);
            smooth(
                3.0,
                vec![tube(pts, vec![ar; 17], arm), sphere(p0, ar * 1.6, joint)],
            )
        }
        _ => {
            let top = p0 + v3(0.0, 0.0, l1);
            let pts = bezier(top, top + v3(0.0, 0.0, l2 * 0.35), p2, 10);
            smooth(
                3.0,
                vec![
                    capsule(p0, top, ar * 1.2, arm),
                    tube(pts, vec![ar; 11], arm),
                    sphere(p0, ar * 2.0, joint),
                ],
            )
        }
    };
    let tilt = d.range("shade_tilt_deg", 0.0, 45.0).to_radians();
    let dir = v3(tilt.sin(), 0.0, -tilt.cos());
    let sl = d.range("shade_length_mm", 70.0, 140.0);
    let r_top = d.range("shade_top_radius_mm", 14.0, 24.0);
    let r_open = d.range("shade_open_radius_mm", 45.0, 80.0);
    let bulge = if d.chance("dome_shade", 0.4) {
        d.range("dome", 0.15, 0.3)
    } else {
        0.0
    };
    let wall = d.range("shade_wall_mm", 3.5, 4.5);
    let outline = body_outline(r_top, r_open, sl, bulge, 6.0);
    let shade_node = open_vessel(
        &outline,
        wall,
        vec![],
        1.0,
        Vessel {
            body: shade,
            interior: inside,
            rim,
        },
    );
    let rot = Quat::from_rotation_arc(Vec3::Z, dir);
    let at = p2 - dir * 4.0;
    let shade_node = shade_node.transform(rot, at);
    let bc = at + dir * (sl * 0.45);
    let bulb_node = smooth(
        3.0,
        vec![
            sphere(bc, (r_top * 0.9).min(r_open * 0.4), bulb),
            // The socket holds the bulb from the top of the shade.
            cylinder(at - dir * 2.0, bc, r_top * 0.5, 1.0, bulb),
        ],
    );
    let root = union(vec![
        smooth(6.0, vec![base, sw]),
        smooth(4.0, vec![arm_node, shade_node]),
        bulb_node,
    ]);
    // Picked up by the arm, most along its middle; the shade now and then; never the bulb.
    p.term(
        arm,
        Grasp,
        Term::Middle {
            from: p0,
            to: p2,
            amount: 0.1,
        },
    );
    p.base(joint, Grasp, 0.68);
    p.base(stand, Grasp, 0.35);
    p.base(switch, Grasp, 0.15);
    let voxel = (wall / 3.0).clamp(1.2, 1.5);
    p.finish_with(root, mesh_options(voxel, 7000), move |q, part| {
        if part == stand && q.z < 0.8 {
            bottom
        } else {
            part
        }
    })
}

pub fn door_handle(d: &mut Draw) -> Blueprint {
    let mut p = Parts::default();
    let plate = p.add("plate", K::Plate);
    let neck = p.add("neck", K::Shaft);
    let lever = p.add("lever", K::Lever);
    let pt = d.range("plate_mm", 7.0, 12.0);
    let long_plate = d.chance("long_plate", 0.45);
    let plate_node = if long_plate {
        let w = d.range("plate_width_mm", 40.0, 56.0);
        let l = d.range("plate_length_mm", 160.0, 240.0);
        let plate_solid = rbox(
            v3(0.0, -l * 0.3, pt * 0.5),
            v3(w * 0.5, l * 0.5, pt * 0.5),
            3.0,
            plate,
        );
        let ky = -l * 0.3 - l * 0.28;
        plate_solid.subtract(
            union(vec![
                cylinder(v3(0.0, ky, -2.0), v3(0.0, ky, pt + 2.0), 4.5, 0.0, plate),
                rbox(
                    v3(0.0, ky - 6.0, pt * 0.5),
                    v3(2.0, 6.0, pt * 0.5 + 2.0),
                    0.0,
                    plate,
                ),
            ]),
            0.8,
        )
    } else {
        cylinder(
            Vec3::ZERO,
            v3(0.0, 0.0, pt),
            d.range("rose_radius_mm", 24.0, 36.0),
            3.0,
            plate,
        )
    };
    let nr = d.range("neck_radius_mm", 8.0, 11.0);
    let nl = d.range("neck_mm", 35.0, 60.0);
    let zn = pt + nl;
    let neck_node = cylinder(
        v3(0.0, 0.0, pt - 1.0),
        v3(0.0, 0.0, zn + nr * 0.3),
        nr,
        2.0,
        neck,
    );
    let ll = d.range("lever_mm", 100.0, 150.0);
    let lr = d.range("lever_radius_mm", 7.5, 11.0);
    let curl = d.range("end_curl_mm", 0.0, 30.0);
    let droop = d.range("droop_mm", -8.0, 12.0);
    let pts = bezier3(
        v3(0.0, 0.0, zn),
        v3(ll * 0.4, 0.0, zn + 4.0),
        v3(ll * 0.9, -droop, zn + 2.0),
        v3(ll, -droop * 1.3, zn - curl),
        14,
    );
    let lever_node = if d.chance("flat_lever", 0.4) {
        // A flat bar: the tube flattened by intersecting a slab around the lever plane.
        let bar = tube(pts.clone(), taper(15, lr * 1.4, lr * 1.2), lever);
        bar.intersect(rbox(
            v3(ll * 0.5, 0.0, zn),
            v3(ll * 0.5 + 30.0, 60.0, lr * 0.7),
            0.0,
            lever,
        ))
    } else {
        tube(
            pts.clone(),
            taper(15, lr, lr * d.range("lever_taper", 0.9, 1.2)),
            lever,
        )
    };
    let root = union(vec![plate_node, smooth(5.0, vec![neck_node, lever_node])]);
    // The lever is held along its length towards the end; the neck and plate rarely.
    p.term(
        lever,
        Grasp,
        Term::Ramp {
            from: v3(0.0, 0.0, zn),
            to: v3(ll, 0.0, zn),
            amount: 0.08,
        },
    );
    p.base(neck, Grasp, 0.4);
    p.finish(root, mesh_options(0.8, 5000))
}
