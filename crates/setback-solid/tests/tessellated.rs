//! A tessellated curved surface is refused saying what it is, not by one
//! bare "edge is flat".

use setback_solid::{round, shapes, RoundError, RoundOptions, Solid};

#[test]
fn a_faceted_cylinder_with_a_nearly_flat_facet_edge_is_called_tessellated() {
    // A 40-sided prism (edges bending 9 degrees) whose one side is split
    // in two by a point pushed out by 2e-6: that edge bends by about 5e-5
    // rad, less than any blend can take.
    let mut profile = shapes::regular_polygon(40, 1.0);
    let mid = (profile[0] + profile[1]) / 2.0;
    profile.insert(1, mid + mid.normalize() * 2e-6);
    let s = Solid::from_soup(&shapes::prism(&profile, 2.0)).unwrap();
    let err = round(&s, &RoundOptions::new(0.01)).unwrap_err();
    let RoundError::TessellatedSurface {
        gentle,
        flat,
        flattest,
        ..
    } = &err
    else {
        panic!("{err}")
    };
    assert!(*gentle >= 40 && *flat == 1, "{err}");
    assert!(*flattest < 1e-4, "{err}");
    let message = err.to_string();
    assert!(
        message.contains("looks like a tessellated curved surface"),
        "{message}"
    );
    assert!(
        message.contains("edges bend by less than 10 degrees"),
        "{message}"
    );
    // Without the split the prism is a polyhedron and rounds.
    let plain = shapes::prism(&shapes::regular_polygon(40, 1.0), 2.0);
    round(&Solid::from_soup(&plain).unwrap(), &RoundOptions::new(0.01)).unwrap();
}
