//! Fits above the degree cap: a 12-sided S-patch (the three-beam vertex,
//! exact degree 30) within degree 25; and exact pieces below the cap.

use setback_blend::{catalog, SetbackVertexBlend};
use setback_step::approx::{measure, Fitter};
use setback_step::{StepModel, StepOptions};

fn blend(name: &str) -> SetbackVertexBlend {
    SetbackVertexBlend::new(&catalog::example(name).unwrap().config).unwrap()
}

#[test]
fn a_degree_30_piece_fits_within_degree_25() {
    let b = blend("threebeam");
    let pieces = b.patch().tensor_pieces().unwrap();
    assert_eq!(pieces[0].patch.degrees(), (30, 30));
    let fitter = Fitter::new(25);
    for piece in &pieces {
        let fit = fitter.fit(&piece.patch);
        let d = measure(&fit, &piece.patch);
        assert_eq!(fit.degrees(), (25, 25));
        // Measured: 2.7e-10 and 2.8e-8 rad at most on a patch of size about 10.
        assert!(d.position < 1e-9 && d.normal < 1e-7, "{d:?}");
        // The boundaries of the fit interpolate the exact corners.
        let e = &piece.patch;
        for (a, b) in [
            (fit.boundary_v0(), e.boundary_v0()),
            (fit.boundary_v1(), e.boundary_v1()),
            (fit.boundary_u0(), e.boundary_u0()),
            (fit.boundary_u1(), e.boundary_u1()),
        ] {
            assert!((a.point(0.0) - b.point(0.0)).length() < 1e-14);
            assert!((a.point(1.0) - b.point(1.0)).length() < 1e-14);
        }
    }
}

#[test]
fn fitted_seams_are_shared_and_reported() {
    let b = blend("threebeam");
    let model = StepModel::vertex_blend(&b, &StepOptions::default()).unwrap();
    let fitted = model.vertices[0].fitted.unwrap();
    assert_eq!(fitted.0, setback_step::model::FIT_DEGREE);
    assert!(fitted.1.position < 1e-7 * model.size);
    // 12 pieces and 6 edge blend pieces; every seam between pieces is one edge.
    assert_eq!(model.shell.faces.len(), 18);
    assert!(model.g1_bound() > 0.0);
    // A cap too tight to fit within the tolerance is refused.
    let tight = StepOptions {
        max_degree: 4,
        tolerance: 1e-7,
    };
    assert!(matches!(
        StepModel::vertex_blend(&b, &tight),
        Err(setback_step::StepError::FitTooCoarse {
            vertex: 0,
            degree: 30,
            cap: 4,
            ..
        })
    ));
    // Below the cap nothing is fitted.
    let exact = StepModel::vertex_blend(&blend("pyramid5"), &StepOptions::default()).unwrap();
    assert_eq!(exact.vertices[0].fitted, None);
    assert_eq!(exact.g1_bound(), 0.0);
}
