//! Errors in the file's own terms: vertex and polygon numbers as OBJ
//! counts them (from 1) and as OFF does (from 0), with the line each is
//! written on, in files with comments, blank lines and continued statements.

use setback_solid::{read_bytes_mapped, Element, ElementLine, Format, Solid, SolidError};

/// A unit cube whose vertex 6 (from 0) is lifted by 0.1 off the top.
const OBJ: &str = "\
# a cube, one corner lifted
mtllib none.mtl

v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
# the top
v 0 0 1
v 1 0 1
v 1 1 \\
  1.1
v 0 1 1

g cube
f 1 4 3 2
# the top face, bent by the lifted corner
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
";

#[test]
fn obj_errors_name_the_lines() {
    let (soup, map) = read_bytes_mapped(OBJ.as_bytes(), Format::Obj).unwrap();
    assert_eq!(map.vertex_lines, vec![4, 5, 6, 7, 9, 10, 11, 13]);
    assert_eq!(map.polygon_lines, vec![16, 18, 19, 20, 21, 22]);
    let located = map.locate(Solid::from_soup(&soup).unwrap_err());
    // The top, OBJ face 2 on line 18; its corner farthest from its plane.
    let SolidError::NonPlanarPolygon {
        polygon, vertex, ..
    } = located.error
    else {
        panic!("{located}")
    };
    assert_eq!(polygon, 2);
    let at = |element, line| ElementLine { element, line };
    assert_eq!(located.lines[0], at(Element::Polygon(2), 18));
    let vertex_line = [4, 5, 6, 7, 9, 10, 11, 13][vertex as usize - 1];
    assert_eq!(located.lines[1], at(Element::Vertex(vertex), vertex_line));
    let text = located.to_string();
    assert!(
        text.contains(&format!("polygon 2 is not planar: vertex {vertex} is ")),
        "{text}"
    );
    assert!(
        text.contains(&format!(
            "(polygon 2 is on line 18, vertex {vertex} on line {vertex_line})"
        )),
        "{text}"
    );
    assert!(
        text.ends_with("; OBJ numbers: vertices and faces from 1"),
        "{text}"
    );
}

/// The same cube as OFF, its side face 5 (from 0) left out: the surface is
/// open along the edges it had.
const OFF: &str = "\
OFF
# counts
8 5 0

0 0 0
1 0 0
1 1 0
0 1 0
# top
0 0 1
1 0 1
1 1 1
0 1 1

4 0 3 2 1
4 4 5 6 7
# sides
4 0 1 5 4

4 1 2 6 5
4 2 3 7 6
";

#[test]
fn off_errors_name_the_lines() {
    let (soup, map) = read_bytes_mapped(OFF.as_bytes(), Format::Off).unwrap();
    assert_eq!(map.vertex_lines, vec![5, 6, 7, 8, 10, 11, 12, 13]);
    assert_eq!(map.polygon_lines, vec![15, 16, 18, 20, 21]);
    let located = map.locate(Solid::from_soup(&soup).unwrap_err());
    let SolidError::OpenSurface { a, b, polygon } = located.error else {
        panic!("{located}")
    };
    // OFF counts from 0: the numbers are the soup's, the lines the file's.
    let vertex_line = |v: u32| map.vertex_lines[v as usize];
    let polygon_line = map.polygon_lines[polygon as usize];
    assert_eq!(
        located.lines,
        vec![
            ElementLine {
                element: Element::Vertex(a),
                line: vertex_line(a)
            },
            ElementLine {
                element: Element::Vertex(b),
                line: vertex_line(b)
            },
            ElementLine {
                element: Element::Polygon(polygon),
                line: polygon_line
            },
        ]
    );
    let text = located.to_string();
    assert!(
        text.contains(&format!(
            "(vertex {a} is on line {}, vertex {b} on line {}, polygon {polygon} on line {polygon_line})",
            vertex_line(a),
            vertex_line(b)
        )),
        "{text}"
    );
    assert!(
        text.ends_with("; OFF numbers: vertices and faces from 0"),
        "{text}"
    );
}

#[test]
fn ascii_stl_names_facet_lines_and_binary_stl_none() {
    let cube = setback_solid::shapes::cube(1.0);
    let ascii = cube.to_stl_ascii();
    let (soup, map) = read_bytes_mapped(ascii.as_bytes(), Format::Stl).unwrap();
    assert_eq!(map.polygon_lines.len(), soup.polygons.len());
    for (p, &line) in map.polygon_lines.iter().enumerate() {
        let text = ascii.lines().nth(line - 1).unwrap();
        assert!(text.trim_start().starts_with("facet"), "facet {p}: {text}");
    }
    assert_eq!(map.vertex_lines.len(), soup.vertices.len());
    let (_, map) = read_bytes_mapped(&cube.to_stl_binary(), Format::Stl).unwrap();
    assert!(map.vertex_lines.is_empty() && map.polygon_lines.is_empty());
}
