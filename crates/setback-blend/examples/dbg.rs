use setback_blend::{catalog, SetbackVertexBlend};
fn main() {
    let b = SetbackVertexBlend::new(&catalog::example("concave150-one").unwrap().config).unwrap();
    let k = 0;
    let (a, bb) = (&b.edge_frames[0], &b.edge_frames[1]);
    println!(
        "angle {} crossing {:?} along {} {}",
        b.face_frames[0].angle.to_degrees(),
        b.face_frames[0].crossing,
        b.face_frames[0].along_before,
        b.face_frames[0].along_after
    );
    let s = 1;
    let c = b.patch.boundary_curve(s);
    for j in 0..=16 {
        let p = c.point(j as f64 / 16.0);
        println!(
            "{j} {:?} ha {:.4} hb {:.4}",
            p,
            p.dot(a.q_after) - a.contact,
            p.dot(bb.q_before) - bb.contact
        );
    }
    let _ = k;
}
