//! DICOM RT structure sets: pydicom's test file (./scripts/test fetches it
//! from the pydicom wheel on PyPI) read, listed and tiled; keyhole contours
//! split into outer contour and hole.

use std::path::PathBuf;

use tessera::contour::{PolygonStack, Polyline, StackSlice};
use tessera::io::rtstruct::{self, split_keyholes};
use tessera::tiling::{check_surface, tile, Orientation, Sections};

/// pydicom's rtstruct.dcm: under TSR_REAL_DATA_ROOT when set (then it must
/// exist), else None (skipped, with a note).
fn rtstruct_file() -> Option<PathBuf> {
    let Some(root) = std::env::var_os("TSR_REAL_DATA_ROOT") else {
        eprintln!("skipped: TSR_REAL_DATA_ROOT is not set (./scripts/test fetches rtstruct.dcm)");
        return None;
    };
    let p = PathBuf::from(root).join("pydicom/data/test_files/rtstruct.dcm");
    assert!(
        p.exists(),
        "{} missing under TSR_REAL_DATA_ROOT",
        p.display()
    );
    Some(p)
}

#[test]
fn pydicoms_structure_set_lists_and_tiles() {
    let Some(path) = rtstruct_file() else { return };
    let rois = rtstruct::list(&path).unwrap();
    let names: Vec<(&str, usize, usize)> = rois
        .iter()
        .map(|r| (r.name.as_str(), r.contours, r.closed_planar))
        .collect();
    assert_eq!(
        names,
        [
            ("patient", 3, 3),
            ("Isocenter 1", 1, 0),
            ("Isocenter 2", 1, 0)
        ]
    );
    // The "patient" ROI: the rectangle [-200, 200] × [-150, 150] mm on the
    // axial planes z = -200, -190, -180 (two of them starting mid-edge, one
    // repeating its first point at the end).
    let stack = rtstruct::read_roi(&path, "patient").unwrap();
    assert_eq!(stack.axis(), 2);
    let z: Vec<f64> = stack.slices().iter().map(|s| s.position).collect();
    assert_eq!(z, [-200.0, -190.0, -180.0]);
    let sections = Sections::new(&stack, Orientation::FromNesting).unwrap();
    let s = tile(&sections).unwrap();
    let c = check_surface(&s, &sections).unwrap();
    assert!(c.passed(), "{c:?}");
    // A box 400 × 300 × 20 mm: exactly, with flat end caps. The file's own
    // ROIVolume (49200, cm³ by the standard) does not describe these
    // contours (they enclose 2400 cm³): recorded, not compared.
    assert_eq!(c.volume, 400.0 * 300.0 * 20.0);
    assert_eq!(rois[0].volume, Some(49200.0));
    let e = rtstruct::read_roi(&path, "Isocenter 1").unwrap_err();
    assert_eq!(
        e.message,
        "ROI \"Isocenter 1\" has no CLOSED_PLANAR contours"
    );
    let e = rtstruct::read_roi(&path, "Lung").unwrap_err();
    assert!(e.message.ends_with(
        "no ROI is named \"Lung\" (the ROIs: \"patient\", \"Isocenter 1\", \"Isocenter 2\")"
    ));
    let e = rtstruct::list(std::path::Path::new("/nonexistent/rs.dcm")).unwrap_err();
    assert!(
        e.message.starts_with("/nonexistent/rs.dcm"),
        "{}",
        e.message
    );
}

#[test]
fn keyhole_contours_tile_into_a_ring() {
    // A square ring drawn as planning systems do, one keyhole contour per
    // slice (outer square, channel in, the hole, channel out), on 4 slices:
    // split, nested by FromNesting and tiled into a solid of genus 1.
    let keyhole = vec![
        [0.0, 0.0],
        [4.0, 0.0],
        [4.0, 2.0],
        [3.0, 2.0],
        [3.0, 1.0],
        [1.0, 1.0],
        [1.0, 3.0],
        [3.0, 3.0],
        [3.0, 2.0],
        [4.0, 2.0],
        [4.0, 4.0],
        [0.0, 4.0],
    ];
    let slices = (0..4)
        .map(|k| StackSlice {
            position: k as f64,
            contours: split_keyholes(keyhole.clone())
                .into_iter()
                .map(|points| Polyline {
                    closed: true,
                    points,
                })
                .collect(),
        })
        .collect();
    let stack = PolygonStack::new(2, slices).unwrap();
    let sections = Sections::new(&stack, Orientation::FromNesting).unwrap();
    assert_eq!(sections.slices()[0].contours.len(), 2);
    // Unsplit, the keyhole meets itself: refused.
    let whole = PolygonStack::new(
        2,
        vec![StackSlice {
            position: 0.0,
            contours: vec![Polyline {
                closed: true,
                points: keyhole,
            }],
        }],
    )
    .unwrap();
    assert!(Sections::new(&whole, Orientation::FromNesting).is_err());
    let s = tile(&sections).unwrap();
    let c = check_surface(&s, &sections).unwrap();
    assert!(c.passed(), "{c:?}");
    assert_eq!(c.euler_characteristic, 0);
    // (16 − 4) × 3.
    assert_eq!(c.volume, 36.0);
}
